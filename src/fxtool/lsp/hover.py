"""Hover text: types, inferred spaces and value ranges, semantics, annotations, registers, intrinsics, states."""
from __future__ import annotations

from ..ir import nodes as N
from ..ir.types import NumericType, StructField, StructType, TextureType
from ..proc.ranges.interval import INF
from . import intrinsic_docs

# DX9 semantics: what each binds, by where it is used
SEMANTICS = {
    "POSITION": ("vertex input: the position from the vertex stream (usually object space)",
                 "vertex output: the clip-space position the rasterizer divides by w"),
    "NORMAL": ("vertex input: the normal from the vertex stream", "interpolated normal"),
    "TANGENT": ("vertex input: the tangent from the vertex stream", "interpolated tangent"),
    "BINORMAL": ("vertex input: the binormal from the vertex stream", "interpolated binormal"),
    "BLENDWEIGHT": ("vertex input: skinning blend weights", "blend weights"),
    "BLENDINDICES": ("vertex input: skinning bone indices", "bone indices"),
    "COLOR": ("vertex input: a vertex colour; pixel input: an interpolated colour (clamped to [0, 1])",
              "pixel output: render target N's colour; vertex output: an interpolated colour"),
    "TEXCOORD": ("vertex input: texture coordinate set N; pixel input: interpolator N",
                 "vertex output: interpolator N (read by the pixel shader's TEXCOORDN)"),
    "PSIZE": ("point size", "vertex output: point sprite size"),
    "FOG": ("fog", "vertex output: fog factor for fixed-function fog"),
    "DEPTH": ("depth", "pixel output: the depth written instead of the interpolated one"),
    "VPOS": ("pixel input: the pixel's screen position (ps_3_0)", "-"),
    "VFACE": ("pixel input: negative on back faces (ps_3_0)", "-"),
    "TESSFACTOR": ("tessellation factor", "tessellation factor"),
}


def semantic_text(sem, direction: str = "in") -> str:
    """`SEMANTIC`: what it binds (a host semantic such as WORLDVIEWPROJECTION: set by the application)."""
    entry = SEMANTICS.get(sem.name)
    raw = sem.raw or f"{sem.name}{sem.index or ''}"
    if entry is None:
        return f"`{raw}`: a host semantic (SAS): the application binds this value by its semantic"
    what = entry[1] if direction == "out" else entry[0]
    return f"`{raw}`: {what.replace('N', str(sem.index)) if 'N' in what.split(':')[-1] else what}"


def _fmt(v) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, tuple):
        return "{" + ", ".join(_fmt(x) for x in v) + "}"
    if isinstance(v, N.Variable):
        return f"<{v.name}>"
    if isinstance(v, N.ShaderBinding):
        return f"compile {v.profile} {v.function.name}()"
    return str(v)


def _known(rng) -> bool:
    """A range worth showing: some bound is finite, or the length is known (`normalize`: unit length)."""
    return rng is not None and not rng.top and (rng.lo != -INF or rng.hi != INF or rng.unit)


def _kind(v: N.Variable) -> str:
    if v.kind == "global":
        return "uniform" if v.is_uniform else "static global"
    return {"param": "parameter", "local": "local"}.get(v.kind, v.kind)


def variable_hover(v: N.Variable, analysis, node=None) -> str:
    out = [f"```hlsl\n({_kind(v)}) {v.type} {v.name}" + (f" : {v.semantic.raw}" if v.semantic else "") + "\n```"]
    if isinstance(v.type, NumericType) and (v.type.is_vector or v.type.is_scalar):
        space = analysis.space_of(v, node)
        if space and v.type.is_vector:
            out.append(f"space: **{space}**")
        rng = analysis.range_of(node)
        if _known(rng):
            out.append(f"range: {rng}" + (", unit length" if rng.unit else ""))
    if v.semantic is not None:
        out.append("semantic " + semantic_text(v.semantic, v.direction))
    if v.annotations:
        out.append("annotations: " + ", ".join(f"{a.name} = {_fmt(a.value)}" for a in v.annotations))
    if v.kind == "global" and v.is_uniform:
        out.append(f"register: {register_text(v, analysis.d3d9_registers.get(v.name))}; "
                   f"GLSL name: `{analysis.glsl_name(v)}`")
    for st in v.states:
        out.append(f"- {st.name} = {_fmt(st.value)}")
    return "\n\n".join(out[:1] + ["\n".join(out[1:])]) if len(out) > 1 else out[0]


def register_text(v: N.Variable, allocated) -> str:
    """The D3D9 registers the reflection allocates a uniform in each shader entry that reads it (`fxtool reflect`'s
    `d3d9_registers`, as fxc allocates them), and the register its declaration asks for."""
    def one(r):
        first, count = r["register"], r["count"]
        last = f"-{first[0]}{int(first[1:]) + count - 1}" if count > 1 else ""
        return f"{first}{last} in {r['entry']}"
    if isinstance(v.type, TextureType):
        return "none (a texture is bound through the samplers that name it)"
    text = ", ".join(one(r) for r in allocated or ()) or "none allocated (no shader entry reads it)"
    declared = ", ".join(f"{r.stage + ':' if r.stage else ''}{r.cls}{r.number}" for r in v.registers)
    return text + (f" (declared register({declared}))" if declared else "")


def function_hover(fn: N.Function, analysis) -> str:
    overloads = [f for f in analysis.effect.functions if f.name == fn.name and f.body is not None] or [fn]
    sigs = "\n".join(signature(f) for f in overloads)
    text = f"```hlsl\n{sigs}\n```"
    if fn.return_semantic is not None:
        text += "\n\nreturns " + semantic_text(fn.return_semantic, "out")
    return text


def signature(fn: N.Function) -> str:
    params = ", ".join((f"{p.direction} " if p.direction != "in" else "") + f"{p.type} {p.name}"
                       + (f" : {p.semantic.raw}" if p.semantic else "") for p in fn.params)
    return f"{fn.return_type} {fn.name}({params})" + (f" : {fn.return_semantic.raw}" if fn.return_semantic else "")


def intrinsic_hover(name: str) -> str:
    return "```hlsl\n" + "\n".join(intrinsic_docs.signatures(name)) + "\n```\n\n" + intrinsic_docs.doc(name)


def hover_text(occ, analysis) -> str | None:
    t = occ.target
    if isinstance(t, tuple) and t[0] == "intrinsic":
        return intrinsic_hover(t[1])
    if isinstance(t, N.Variable):
        return variable_hover(t, analysis, occ.node)
    if isinstance(t, N.Function):
        return function_hover(t, analysis)
    if isinstance(t, StructType):
        fields = "\n".join(f"    {f.type} {f.name}" + (f" : {f.semantic.raw}" if f.semantic else "") + ";"
                           for f in t.fields)
        return f"```hlsl\nstruct {t.name}\n{{\n{fields}\n}};\n```"
    if isinstance(t, StructField):
        text = f"```hlsl\n(field) {t.type} {t.name}" + (f" : {t.semantic.raw}" if t.semantic else "") + "\n```"
        space = analysis.space_of(t, occ.node)
        extra = [f"space: **{space}**"] if space and isinstance(t.type, NumericType) and t.type.is_vector else []
        rng = analysis.range_of(occ.node)
        if _known(rng):
            extra.append(f"range: {rng}" + (", unit length" if rng.unit else ""))
        if t.semantic is not None:
            extra.append("semantic " + semantic_text(t.semantic))
        return text + ("\n\n" + "\n".join(extra) if extra else "")
    if isinstance(t, N.Technique):
        return f"```hlsl\ntechnique {t.name}\n```\n\n{len(t.passes)} pass(es): " + ", ".join(p.name for p in t.passes)
    if isinstance(t, N.Pass):
        return f"```hlsl\npass {t.name}\n```\n\n" + "\n".join(f"- {s.name} = {_fmt(s.value)}" for s in t.states)
    if isinstance(t, N.Typedef):
        return f"```hlsl\ntypedef {t.type} {t.name}\n```"
    return None


def state_hover(state: N.StateAssignment) -> str:
    """The state as evaluated: its canonical value and, for an enum or flag state, the D3D value."""
    from ..ir.states import enum_value, flag_text, state_type
    kind = state_type(state.name)
    v = state.value
    shown = v if isinstance(v, str) else _fmt(v)
    extra = []
    if isinstance(v, str) and kind:
        hit = enum_value(state.name, v)
        if hit is not None:
            shown = hit[0]
            extra.append(f"{kind} value {hit[1]}")
    elif isinstance(v, int) and not isinstance(v, bool) and kind:
        names = flag_text(state.name, v)
        extra.append(f"{kind} value {v}" + (f" ({names})" if names else ""))
    elif kind:
        extra.append(f"state of type {kind}")
    return f"```hlsl\n{state.name} = {shown};\n```" + ("\n\n" + "; ".join(extra) if extra else "")


def macro_hover(m) -> str:
    return f"```hlsl\n#define {m.name}{m.params} {m.body}\n```"
