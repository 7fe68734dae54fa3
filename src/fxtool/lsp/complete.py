"""Completion and signature help from the buffer's text before the cursor and the last analysis's model."""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..ir.intrinsics import NAMES as INTRINSICS
from ..ir.states import ENUM_VALUES, FLAGS, _STATE_TYPES
from ..ir.types import NumericType, StructType
from . import intrinsic_docs
from .hover import SEMANTICS, signature
from .index import enclosing_function
from .text import blank_comments

TYPES = ("void bool int uint half float double float2 float3 float4 float2x2 float3x3 float4x4 float3x4 float4x3 "
         "half2 half3 half4 int2 int3 int4 bool2 bool3 bool4 texture texture2D texture3D textureCUBE sampler "
         "sampler2D sampler3D samplerCUBE string").split()
TOP_KEYWORDS = ("technique pass struct static uniform const extern shared row_major column_major sampler_state "
                "compile VertexShader PixelShader register packoffset").split()
BODY_KEYWORDS = "if else for while do return break continue discard in out inout static const".split()
PASS_STATES = ("VertexShader PixelShader ZEnable ZWriteEnable ZFunc CullMode FillMode AlphaBlendEnable SrcBlend "
               "DestBlend BlendOp AlphaTestEnable AlphaRef AlphaFunc StencilEnable StencilFunc StencilRef StencilPass "
               "StencilFail StencilZFail ColorWriteEnable SrcBlendAlpha DestBlendAlpha BlendOpAlpha "
               "SeparateAlphaBlendEnable FogEnable Lighting SRGBWriteEnable ScissorTestEnable ShadeMode "
               "MultiSampleAntialias PointSpriteEnable").split()
SAMPLER_STATES = ("Texture MinFilter MagFilter MipFilter AddressU AddressV AddressW BorderColor MaxAnisotropy "
                  "MaxMipLevel MipMapLodBias SRGBTexture").split()
ANNOTATIONS = ("UIName UIWidget UIMin UIMax UIStep UIHelp Object Space SasUiLabel SasUiControl SasUiMin SasUiMax "
               "SasUiSteps SasBindAddress ResourceName ResourceType Dimensions Format Script ScriptClass "
               "ScriptOrder ScriptOutput").split()
PROFILES = "vs_1_1 vs_2_0 vs_2_a vs_3_0 ps_2_0 ps_2_a ps_2_b ps_3_0".split()

_MEMBER = re.compile(r"([A-Za-z_]\w*(?:\[[^\]]*\])?(?:\.[A-Za-z_]\w*(?:\[[^\]]*\])?)*)\.(\w*)$")
_SEMANTIC = re.compile(r"(?:\)|[A-Za-z_]\w*\s+[A-Za-z_]\w*(?:\[\w*\])?)\s*:\s*(\w*)$")
_STATE_VALUE = re.compile(r"([A-Za-z_]\w*)\s*(?:\[\s*\d+\s*\])?\s*=\s*([\w|\s]*)$")
_BLOCK_HEAD = re.compile(r"(technique(?:10|11)?|pass|sampler_state|struct)\b[^{};]*$|(\))\s*(?::\s*\w+\s*)?$")


@dataclass
class Item:
    label: str
    kind: str  # "field" | "function" | "variable" | "keyword" | "value" | "property" | "struct" | "snippet"
    detail: str = ""
    doc: str = ""


def block_context(before: str) -> list:
    """The kinds of the blocks open at the end of `before`, outermost first: technique, pass, sampler_state,
    struct, function or other."""
    stack, start = [], 0
    for m in re.finditer(r"[{}]", before):
        if m.group() == "{":
            stack.append((start, m.start()))  # its head, read only if it is still open at the end
        elif stack:
            stack.pop()
        start = m.end()
    out = []
    for a, b in stack:
        h = _BLOCK_HEAD.search(before, a, b)
        out.append((h.group(1) or "function") if h else "other")
    return out


def scope_variables(effect, file: str, line: int, col: int) -> list:
    """Locals and parameters of the function at the position (declared before it), then the globals."""
    out = []
    fn = enclosing_function(effect, file, line, col)
    if fn is not None:
        out += [v for v in fn.locals if not v.synthetic and (v.span.line, v.span.col) < (line, col)]
        out += list(fn.params)
    out += [g for g in getattr(effect, "globals", []) or [] if not g.synthetic]
    return out


def _type_of_chain(chain: str, effect, file, line, col):
    parts = re.sub(r"\[[^\]]*\]", "[]", chain).split(".")
    head = parts[0].rstrip("[]")
    var = next((v for v in scope_variables(effect, file, line, col) if v.name == head), None)
    if var is None:
        return None
    t = var.type
    if parts[0].endswith("[]"):
        t = getattr(t, "element", t)
    for p in parts[1:]:
        name = p.rstrip("[]")
        if not isinstance(t, StructType):
            return None
        f = next((f for f in t.fields if f.name == name), None)
        if f is None:
            return None
        t = f.type
        if p.endswith("[]"):
            t = getattr(t, "element", t)
    return t


def member_items(t) -> list:
    if isinstance(t, StructType):
        return [Item(f.name, "field", str(f.type) + (f" : {f.semantic.raw}" if f.semantic else "")) for f in t.fields]
    if isinstance(t, NumericType):
        if t.is_matrix:
            return [Item(f"_m{r}{c}", "field", t.base) for r in range(t.rows) for c in range(t.cols)] + \
                   [Item(f"_{r + 1}{c + 1}", "field", t.base) for r in range(t.rows) for c in range(t.cols)]
        n = max(t.cols, 1)
        out = []
        for comps in ("xyzw", "rgba"):
            c = comps[:n]
            out += [Item(ch, "field", t.base) for ch in c]
            out += [Item(c[:k], "field", f"{t.base}{k}") for k in range(2, n + 1)]
        return out
    return []


def completions(text: str, line: int, col: int, effect, file: str) -> list:
    """Items for the cursor at (line, col) of `text` (1-based; col is where the next character goes)."""
    lines = text.split("\n")
    cur = lines[line - 1][:col - 1] if line <= len(lines) else ""
    before = blank_comments("\n".join(lines[:line - 1] + [cur]))
    prefix = before.rsplit("\n", 1)[-1]
    m = _MEMBER.search(prefix)
    if m and not re.search(r"\d\.\w*$", prefix[:m.end(1) + 1][-2:] + "."):
        if effect is None:
            return []
        return member_items(_type_of_chain(m.group(1), effect, file, line, col))
    blocks = block_context(before)
    inner = blocks[-1] if blocks else None
    statement = re.split(r"[;{}]", before)[-1]
    if inner in ("pass", "sampler_state"):
        sv = _STATE_VALUE.search(statement)
        if sv:
            return state_value_items(sv.group(1), effect)
        names = PASS_STATES if inner == "pass" else SAMPLER_STATES
        return [Item(n, "property", "state") for n in names]
    if inner == "technique":
        return [Item("pass", "keyword", "pass name { states }")]
    if "<" in statement and ">" not in statement.rsplit("<", 1)[-1]:
        return [Item(a, "property", "annotation") for a in ANNOTATIONS]
    if _SEMANTIC.search(statement) and "?" not in statement:
        return semantic_items()
    items = []
    if effect is not None:
        fn = enclosing_function(effect, file, line, col)
        local = [v for v in fn.locals if not v.synthetic and (v.span.line, v.span.col) < (line, col)] + \
            list(fn.params) if fn is not None else []
        items += [Item(v.name, "variable", str(v.type)) for v in local]
    items += _effect_items(effect)
    items += [Item(k, "keyword") for k in (BODY_KEYWORDS if inner == "function" else TOP_KEYWORDS)]
    return items


_ITEMS: dict = {}  # id(effect) -> (effect, its items): the last few models' names, made once per analysis


def _effect_items(effect) -> list:
    """Intrinsics, types, and the effect's globals, functions (with their signatures) and structs."""
    hit = _ITEMS.get(id(effect))
    if hit is not None and hit[0] is effect:
        return hit[1]
    items = [Item(n, "function", "intrinsic", intrinsic_docs.doc(n)) for n in sorted(INTRINSICS)]
    items += [Item(t, "keyword", "type") for t in TYPES]
    if effect is not None:
        items += [Item(g.name, "variable", str(g.type)) for g in effect.globals if not g.synthetic]
        seen = set()
        for fn in effect.functions:
            if fn.name not in seen:
                seen.add(fn.name)
                items.append(Item(fn.name, "function", signature(fn)))
        items += [Item(s.name, "struct", "struct") for s in effect.structs]
    if len(_ITEMS) >= 4:
        _ITEMS.pop(next(iter(_ITEMS)))
    _ITEMS[id(effect)] = (effect, items)
    return items


def semantic_items() -> list:
    out = []
    for name, (a, b) in SEMANTICS.items():
        numbered = name in ("TEXCOORD", "COLOR", "BLENDWEIGHT", "BLENDINDICES", "NORMAL", "TANGENT", "BINORMAL")
        for i in range(8 if name == "TEXCOORD" else (4 if name == "COLOR" else 1)) if numbered else [None]:
            label = name if i is None else f"{name}{i}"
            out.append(Item(label, "value", "semantic", f"{a}; {b}"))
    out += [Item(s, "value", "host semantic (SAS)") for s in
            ("WORLD", "VIEW", "PROJECTION", "WORLDVIEW", "VIEWPROJECTION", "WORLDVIEWPROJECTION",
             "WORLDINVERSETRANSPOSE", "VIEWINVERSE", "TIME")]
    return out + [Item("register", "keyword", "register(c0)")]


def state_value_items(state: str, effect) -> list:
    low = state.lower()
    if low in ("vertexshader", "pixelshader"):
        stage = "vs" if low == "vertexshader" else "ps"
        out = [Item("compile", "keyword", "compile PROFILE function()")]
        out += [Item(p, "value", "profile") for p in PROFILES if p.startswith(stage)]
        if effect is not None:
            out += [Item(f.name, "function", signature(f)) for f in effect.functions if f.body is not None]
        return out
    if low == "texture" and effect is not None:
        return [Item(f"<{g.name}>", "variable", str(g.type)) for g in effect.globals
                if str(g.type).lower().startswith("texture")]
    kind = _STATE_TYPES.get(low)
    if kind in ENUM_VALUES:
        return [Item(v, "value", kind) for v in ENUM_VALUES[kind]]
    if kind in FLAGS:
        return [Item(v, "value", kind) for v in FLAGS[kind]]
    return [Item("true", "value"), Item("false", "value")]


# ---------------------------------------------------------------------------- signature help
def call_at(text: str, line: int, col: int):
    """(function name, index of the argument at the cursor) of the innermost open call, or None."""
    lines = text.split("\n")
    before = blank_comments("\n".join(lines[:line - 1] + [lines[line - 1][:col - 1] if line <= len(lines) else ""]))
    depth, commas = 0, 0
    for i in range(len(before) - 1, -1, -1):
        c = before[i]
        if c in ")]":
            depth += 1
        elif c in "([":
            if depth == 0:
                if c == "[":
                    return None
                m = re.search(r"([A-Za-z_]\w*)\s*$", before[:i])
                return (m.group(1), commas) if m else None
            depth -= 1
        elif c == "," and depth == 0:
            commas += 1
        elif c in ";{}" and depth == 0:
            return None
    return None


def signatures_for(name: str, effect) -> list:
    """[(label, [parameter labels], doc)] of the overloads of an intrinsic or user function."""
    if name in INTRINSICS:
        out = []
        for sig in intrinsic_docs.signatures(name):
            inside = sig[sig.index("(") + 1:sig.rindex(")")]
            out.append((sig, [p.strip() for p in inside.split(",") if p.strip()], intrinsic_docs.doc(name)))
        return out
    fns = [f for f in getattr(effect, "functions", []) or [] if f.name == name]
    defined = [f for f in fns if f.body is not None] or fns
    out = []
    for f in defined:
        sig = signature(f)
        out.append((sig, [(f"{p.direction} " if p.direction != "in" else "") + f"{p.type} {p.name}"
                          for p in f.params], ""))
    return out
