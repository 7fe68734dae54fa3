"""GLSL generator: turns one technique pass of the typed effect model into a vertex + fragment program and reflection.

Matrix convention (docs/design.md): an HLSL `floatRxC` becomes a GLSL `matRxC` holding the transpose, so GLSL column i
is HLSL row i; then `mul(v, M)` is `M * v`, `mul(M, v)` is `v * M`, `M[i]` and constructors keep their order.

Integers (docs/language.md): SM 2/3 has none, an HLSL `int`/`uint` lives in a float register. The generator emits
them as GLSL `float`/`vecN` holding whole numbers, so division, modulo, values above 2^24 and overflow behave as
D3D9 computes them (and as the NumPy backend does); a conversion to int is `trunc`, an index is `int(...)`.
"""
from __future__ import annotations

import os
import re

from ...diagnostics import FxError, Span, UNKNOWN_SPAN, error
from ...proc.constfold import static_value
from ...ir import nodes as N
from ...ir.intrinsics import TEXTURE_FUNCS as I_TEX
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType, Type
from ...proc.interface import Slot, of_binding
from ...proc.namer import Namer, identifiers
from ...proc.profiles import profile_error
from ...proc.reach import binding_reach, sampler_dim
from ...proc.reflect import fixed_function, shader_choices
from ...proc.select import find_pass, find_technique
from dataclasses import dataclass, field, replace
from . import intrinsics as I
from . import matrices as M
from .targets import TARGETS, Target

# Diagnostic codes of the GLSL backend.
G_TARGET = "G0100"  # unknown target
G_SELECT = "G0101"  # unknown technique or pass
G_UNSUPPORTED = "G0102"  # the target cannot express a construct
G_SEMANTIC = "G0103"  # missing or unusable semantic on a shader input/output
G_STAGE = "G0104"  # construct not allowed in this stage (discard in a vertex shader...)
G_ASM = "G0106"  # shader assembly (asm blocks, vs.1.1 files)
G_FIXED = "G0107"  # a pass with no programmable stage (fixed function only)
# What the GLSL written for a fixed-function stage does (the reflection's fixed_function.<stage>.glsl_stand_in)
STAND_IN = {"vertex": "the vertex shader written passes the POSITION0 attribute through as the clip-space "
                      "position and every pixel-shader input from the attribute of the same semantic: feed "
                      "those attributes with what the fixed function would compute (the outputs listed)",
            "pixel": "the fragment shader written outputs the COLOR0 varying (white without one): the "
                     "texture-stage blending is not reproduced"}

MATRIX_CONVENTION = ("An HLSL floatRxC is a GLSL matRxC (R columns of C rows) holding the transpose: GLSL column i "
                     "is HLSL row i. Upload a matrix as the HLSL rows in order (row 0 first, the HLSL value's "
                     "row-major components) with transpose = GL_FALSE. row_major, column_major and "
                     "#pragma pack_matrix change only D3D register packing and do not change this upload.")
# D3D clip space keeps 0 <= z <= w, GL keeps -w <= z <= w: without the remap GL would draw what D3D clips at
# the near plane and use half its depth range.
DEPTH_FIXUP = "gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]"
DEPTH_CONVENTION = ("The vertex shader's POSITION is in D3D clip space (0 <= z <= w); the emitted vertex shader "
                    "remaps it to GL's (-w <= z <= w) as its last statement, so the same geometry is clipped at "
                    "the near plane and depth keeps its full range with glDepthRange(0, 1).")
VPOS_CONVENTION = ("VPOS is gl_FragCoord.xy - 0.5: the D3D9 integer pixel position, but with GL's bottom-left origin "
                   "(y is not flipped). VFACE is +1 for front faces, -1 for back faces, as gl_FrontFacing decides: "
                   "D3D9 treats clockwise triangles as front-facing (its default CullMode = CCW culls the others), "
                   "so call glFrontFace(GL_CW) to keep VFACE and the CullMode states' D3D meaning.")

# *Lod / *Grad on GLSL 1.10/1.20 (desktop): ARB_shader_texture_lod
LOD_REQUIRE = "#extension GL_ARB_shader_texture_lod : require"
LOD_ENABLE = "#extension GL_ARB_shader_texture_lod : enable"

P_COMMA, P_ASSIGN, P_TERN, P_OR, P_XOR, P_AND, P_BOR, P_BXOR, P_BAND, P_EQ, P_REL, P_SHIFT, P_ADD, P_MUL, \
    P_UNARY, P_POST, P_ATOM = range(1, 18)
BIN_PREC = {"||": P_OR, "&&": P_AND, "|": P_BOR, "^": P_BXOR, "&": P_BAND, "==": P_EQ, "!=": P_EQ, "<": P_REL,
            ">": P_REL, "<=": P_REL, ">=": P_REL, "<<": P_SHIFT, ">>": P_SHIFT, "+": P_ADD, "-": P_ADD, "*": P_MUL,
            "/": P_MUL, "%": P_MUL, ",": P_COMMA}
VEC_CMP = {"<": "lessThan", ">": "greaterThan", "<=": "lessThanEqual", ">=": "greaterThanEqual", "==": "equal",
           "!=": "notEqual"}


def _glsl_key(t: Type) -> str:
    """A parameter type as GLSL overloading sees it (int, uint, half and double are all float there)."""
    if isinstance(t, ArrayType):
        return f"{_glsl_key(t.elem)}[{t.size}]"
    if isinstance(t, NumericType) and t.base in ("int", "uint", "half", "double"):
        return str(t.with_base("float"))
    return str(t)


def fail(code: str, message: str, span: Span = UNKNOWN_SPAN) -> FxError:
    return error(code, message, span or UNKNOWN_SPAN)


@dataclass
class GlslProgram:
    """One pass as GLSL: vertex and fragment source and the reflection dictionary (see README of the backend)."""
    technique: str
    pass_name: str
    target: str
    vertex: str
    fragment: str
    reflection: dict = field(default_factory=dict)


# --------------------------------------------------------------------------- shader interface
def _interface(binding: N.ShaderBinding):
    """The entry's interface; every slot needs a semantic and a scalar or vector type. An array of vectors
    (`float2 uv[5] : TEXCOORD1`) takes one slot per element with consecutive semantics, as in D3D9."""
    iface = of_binding(binding, require=G_SEMANTIC)
    for slots in (iface.inputs, iface.outputs):
        flat = []
        for s in slots:
            t = s.type
            if isinstance(t, ArrayType) and isinstance(t.elem, NumericType) and not t.elem.is_matrix and t.size:
                flat += [replace(s, sem=N.Semantic(s.sem.name, s.sem.index + k), type=t.elem)
                         for k in range(t.size)]
            else:
                flat.append(s)
        slots[:] = flat
    for s in iface.inputs + iface.outputs:
        if not isinstance(s.type, NumericType) or s.type.is_matrix:
            raise fail(G_UNSUPPORTED, f"{s.what}: a '{s.type}' shader input/output is not supported (use vectors)",
                       s.span)
    return iface


# --------------------------------------------------------------------------- static values
def _json_value(v):
    if isinstance(v, tuple):
        return [_json_value(x) for x in v]
    if isinstance(v, float) and (v != v or v in (float("inf"), float("-inf"))):
        return str(v)
    return v


def _state_value(v):
    if isinstance(v, N.Variable):
        return v.name
    if isinstance(v, (str, bool, int, float)) or v is None:
        return v
    if isinstance(v, tuple):
        return [_state_value(x) for x in v]
    return str(getattr(v, "type", "expression"))


# --------------------------------------------------------------------------- the program builder
class GlslGenerator:
    """Builds the GLSL program of one pass: interface, names, sampler units, both stages and the reflection."""

    def __init__(self, effect: N.Effect, technique: N.Technique, pass_: N.Pass, target: Target):
        self.effect = effect
        self.technique = technique
        self.pass_ = pass_
        self.target = target
        self.namer = Namer("glsl", identifiers(effect))
        self.vs = pass_.vertex_shader
        self.ps = pass_.pixel_shader
        for stage, asm in pass_.asm.items():
            raise fail(G_ASM, f"the {stage} shader of pass '{pass_.name}' is shader assembly (asm {{ }}): "
                       "fxtool translates HLSL only", asm.span)
        for stage, ch in pass_.choices.items():
            if getattr(pass_, stage + "_shader") is None:
                raise fail(G_SELECT, f"'{ch.array.name}[...]' selects no {stage} shader for the index value "
                           f"{ch.value!r} (the array has {len(ch.choices)} elements)", ch.span)
        if self.vs is None and self.ps is None:
            raise fail(G_FIXED, f"pass '{pass_.name}' of technique '{technique.name}' has no programmable stage "
                       "(D3D9 fixed function only): no GLSL to write; `fxtool reflect` lists the fixed-function "
                       "states the application draws it with", pass_.span)
        self.vs_iface = _interface(self.vs) if self.vs else None
        self.ps_iface = _interface(self.ps) if self.ps else None
        self.vs_in, self.vs_out = (self.vs_iface.inputs, self.vs_iface.outputs) if self.vs else ([], [])
        self.ps_in, self.ps_out = (self.ps_iface.inputs, self.ps_iface.outputs) if self.ps else ([], [])
        self.reach_vs = binding_reach(effect, self.vs) if self.vs else None
        self.reach_ps = binding_reach(effect, self.ps) if self.ps else None
        used = set()
        for r in (self.reach_vs, self.reach_ps):
            if r:
                used.update(id(g) for g in r.globals)
        self.used_globals = used
        # Non-square uniform matrices on targets without matCxR: id(global) -> (rows, cols, array size or None)
        self.columns = {}
        if not target.non_square:
            for g in effect.globals:
                if id(g) in used and g.is_uniform and not is_preshader(g):
                    shape = column_shape(g.type)
                    if shape is not None:
                        self.columns[id(g)] = shape
        # Sampler units: one per sampler used by the pass, shared by both stages; an explicit register(sN) is
        # unit N, the others take the free units in declaration order.
        self.units = {}
        samplers = [g for g in effect.globals if isinstance(g.type, SamplerType) and id(g) in used]
        for g in samplers:
            if g.register_number("s") is not None:
                self.units[id(g)] = g.register_number("s")
        free = (u for u in range(len(samplers) + len(self.units)) if u not in self.units.values())
        for g in samplers:
            if id(g) not in self.units:
                self.units[id(g)] = next(free)
        self._check_duplicates()
        self._name_colliding_overloads()
        # Varyings: VS outputs the PS reads (POSITION and PSIZE go to built-ins).
        ps_reads = {s.semantic for s in self.ps_in}
        self.varyings = [s for s in self.vs_out if s.name not in ("POSITION", "PSIZE") and
                         (s.semantic in ps_reads if self.ps else s.name == "COLOR")]
        self.notes: list = []

    def _name_colliding_overloads(self):
        """Overloads that differ only where GLSL sees the same type (`f(int)` and `f(float)`: ints are floats)
        get distinct names; the first keeps the HLSL name."""
        seen = {}
        for f in self.effect.functions:
            if f.body is None:
                continue
            key = (f.name, tuple(_glsl_key(p.type) for p in f.params))
            if key not in seen:
                seen[key] = f
                continue
            self.namer.names[id(f)] = self.namer.numbered(f.name, plain=False)

    def _check_duplicates(self):
        for slots, what in ((self.vs_in, "vertex shader input"), (self.vs_out, "vertex shader output"),
                            (self.ps_in, "pixel shader input"), (self.ps_out, "pixel shader output")):
            seen = {}
            for s in slots:
                if s.semantic in seen and "output" in what:
                    raise fail(G_SEMANTIC, f"{what} semantic {s.semantic} is written twice", s.span)
                seen[s.semantic] = s

    def build(self) -> GlslProgram:
        vs_writer = GlslStageWriter(self, "vertex")
        ps_writer = GlslStageWriter(self, "pixel")
        vertex = vs_writer.program()
        fragment = ps_writer.program()
        return GlslProgram(self.technique.name, self.pass_.name, self.target.name, vertex, fragment,
                           self.reflection(vs_writer, ps_writer))

    # ------------------------------------------------------------------ reflection
    def matrix_upload(self, g: N.Variable, t: NumericType) -> dict:
        """How a matrix uniform is uploaded here, and the D3D9 constant registers it takes (for comparison)."""
        count = g.type.size if isinstance(g.type, ArrayType) else 1
        packing = next((p for p in ("row_major", "column_major") if p in g.storage), self.effect.pack_matrix)
        out = {"d3d9_registers": (t.rows if packing == "row_major" else t.cols) * count, "d3d9_packing": packing}
        if id(g) in self.columns:
            out["layout"] = "columns"
            out["type"] = f"vec{t.rows}[{t.cols * count}]"
            out["vectors"] = t.cols * count
            out["upload_as"] = (f"{t.cols * count} vec{t.rows}: for each matrix k, its column j "
                                f"(M[0][j] .. M[{t.rows - 1}][j]) at element {t.cols}*k+j")
        else:
            out["layout"] = "rows"
            out["vectors"] = t.rows * count  # GLSL column i = HLSL row i: one vector location each
        return out

    def reflection(self, vs_writer: "GlslStageWriter", ps_writer: "GlslStageWriter") -> dict:
        t = self.target
        uniforms = []
        for g in self.effect.globals:
            if not g.is_uniform or isinstance(g.type, (SamplerType, TextureType)):
                continue
            base = g.type
            while isinstance(base, ArrayType):
                base = base.elem
            if not isinstance(base, (NumericType, StructType)):
                continue
            used = id(g) in self.used_globals
            computed = is_preshader(g)
            entry = {
                "name": g.name, "glsl_name": self.namer.of(g, g.name),
                "type": vs_writer.type_decl(g.type, g.span, check=False), "hlsl_type": str(g.type),
                "semantic": str(g.semantic) if g.semantic else None,
                "annotations": {a.name: _json_value(a.value) for a in g.annotations},
                "default": _json_value(static_value(g.init)), "used": used, "upload": used and not computed,
                "register": g.register,
            }
            if isinstance(base, NumericType) and base.is_matrix:
                entry.update(self.matrix_upload(g, base))
            if computed:
                reads = sorted({n.var.name for n in N.walk(g.init) if isinstance(n, N.VarRef)
                                and n.var.kind == "global"})
                entry["computed_from"] = reads
                entry["note"] = ("preshader initializer: computed in the shader from " + ", ".join(reads)
                                 + "; not a GLSL uniform, the application does not upload it")
            uniforms.append(entry)
        samplers = []
        for g in self.effect.globals:
            if id(g) in self.units:
                samplers.append({"name": g.name, "glsl_name": self.namer.of(g, g.name),
                                 "type": vs_writer.sampler_type(g), "unit": self.units[id(g)],
                                 "texture": g.texture.name if g.texture is not None else None,
                                 "states": {s.name: _state_value(s.value) for s in g.states
                                            if s.key != "texture"}})
        attributes = [{"semantic": s.semantic, "name": vs_writer.attr_name(s),
                       "type": vs_writer.gtype(vs_writer.attr_type(s), s.span),
                       "hlsl_type": str(s.type), "location": i} for i, s in enumerate(vs_writer.attributes)]
        varyings = [{"semantic": s.semantic, "name": "v_" + s.semantic, "type": vs_writer.gtype(s.type, s.span),
                     "hlsl_type": str(s.type)} for s in self.varyings]
        outputs = []
        for s in ps_writer.outputs:
            if s.name == "COLOR":
                outputs.append({"semantic": s.semantic, "name": ps_writer.color_target(s.index), "location": s.index})
            else:
                outputs.append({"semantic": s.semantic, "name": "gl_FragDepth", "location": None})
        states = {s.name: _state_value(s.value) for s in self.pass_.states
                  if s.key not in ("vertexshader", "pixelshader")}
        fixed = fixed_function(self.pass_)
        return {
            "target": t.name, "version": t.directive, "technique": self.technique.name, "pass": self.pass_.name,
            "vertex_entry": self.vs.function.name if self.vs else None,
            "pixel_entry": self.ps.function.name if self.ps else None,
            "attributes": attributes, "uniforms": uniforms, "varyings": varyings, "outputs": outputs,
            "samplers": samplers, "states": states, "renamed": dict(sorted(self.namer.renamed.items())),
            "matrix_convention": MATRIX_CONVENTION + ("" if t.non_square else " " + NON_SQUARE_CONVENTION),
            "vpos_convention": VPOS_CONVENTION,
            "depth_convention": DEPTH_CONVENTION,
            "attribute_binding": ("layout(location) in the shader" if t.layout_locations else
                                  "bind each attribute name to its location with glBindAttribLocation before linking"),
            "sampler_binding": "set each sampler uniform to its unit",
            "notes": vs_writer.notes + ps_writer.notes,
            **({"shader_choices": shader_choices(self.pass_)} if self.pass_.choices else {}),
            **({"fixed_function": {st: dict(ff, glsl_stand_in=STAND_IN[st]) for st, ff in fixed.items()}}
               if fixed else {}),
        }


def column_shape(t: Type):
    """(rows, cols, array size or None) of a non-square matrix or a one-dimensional array of them."""
    n = None
    if isinstance(t, ArrayType) and isinstance(t.elem, NumericType):
        n, t = t.size, t.elem
    if isinstance(t, NumericType) and t.is_matrix and t.rows != t.cols and t.is_float:
        return t.rows, t.cols, n
    return None


NON_SQUARE_CONVENTION = (
    "Targets without non-square matrices (110, 100es) keep a uniform floatRxC (R != C, or an array of them) as an "
    "array of C vecR per matrix: element C*k + j is column j of matrix k (M[0][j] .. M[R-1][j]), the layout of "
    "D3D9's default column_major packing, so a float4x3 takes 3 vec4 (D3D9 takes 3 constant registers). Upload "
    "each matrix transposed (its columns in order, R floats each) with glUniform{R}fv. Inside the shaders a "
    "non-square value is a padded matN (N = max(R, C)) holding the transpose in its top-left corner; a "
    "non-square member of a uniform struct is such a matN: upload the HLSL rows padded with zeros to N, then N - R "
    "zero rows.")


def has_array(t: Type) -> bool:
    if isinstance(t, ArrayType):
        return True
    return isinstance(t, StructType) and any(has_array(f.type) for f in t.fields)


def is_preshader(g: N.Variable) -> bool:
    """A non-static global whose initializer is not a constant: D3DX evaluated it on the CPU from other uniforms."""
    return g.is_uniform and g.init is not None and static_value(g.init) is None


# --------------------------------------------------------------------------- one stage
class GlslStageWriter:
    """Writes one stage (vertex or fragment) as GLSL source: a method per model node kind."""

    def __init__(self, gen: GlslGenerator, stage: str):
        self.gen = gen
        self.t = gen.target
        self.stage = stage
        self.namer = gen.namer
        self.binding = gen.vs if stage == "vertex" else gen.ps
        self.helpers: dict = {}  # key -> source, in first-use order
        self.extensions: list = []
        self.notes: list = []
        self.attributes: list = []  # Slots (vertex stage)
        self.outputs: list = []  # Slots (pixel stage)
        self.indent = 0
        self.lines: list = []
        self.specialized: dict = {}  # id(param) -> expr for the entry's uniform params
        if stage == "vertex" and gen.vs:
            seen = set()
            for s in gen.vs_in:
                if s.semantic not in seen:
                    seen.add(s.semantic)
                    self.attributes.append(s)
        if stage == "pixel" and gen.ps:
            self.outputs = [s for s in gen.ps_out]

    # ------------------------------------------------------------------ utilities
    def note(self, text: str):
        if text not in self.notes:
            self.notes.append(text)

    def unsupported(self, what: str, span: Span) -> FxError:
        return fail(G_UNSUPPORTED, f"{what} cannot be expressed in GLSL {self.t.name}", span)

    def need_ext(self, line: str):
        if line not in self.extensions:
            self.extensions.append(line)

    def helper(self, key: str, text: str):
        if key not in self.helpers:
            self.helpers[key] = text

    def emit(self, line: str = ""):
        self.lines.append(("    " * self.indent + line) if line else "")

    # ------------------------------------------------------------------ non-square matrices on 110 / 100es
    def emulated(self, t) -> bool:
        """A non-square matrix type on a target without matCxR (back/glsl/matrices.py)."""
        return isinstance(t, NumericType) and t.is_matrix and t.rows != t.cols and not self.t.non_square

    def use(self, helper) -> str:
        name, text = helper
        self.helper(text, text)  # keyed by the text: the overloads of one name are separate helpers
        return name

    def column_texts(self, e: N.Expr):
        """The column vectors of a uniform matrix kept in the column form (the variable, or an element of the
        array), or None for any other expression."""
        var = index = None
        if isinstance(e, N.VarRef):
            var = e.var
        elif isinstance(e, N.Index) and isinstance(e.base, N.VarRef):
            var, index = e.base.var, e.index
        shape = self.gen.columns.get(id(var)) if var is not None else None
        if shape is None or (index is None) != (shape[2] is None):
            return None
        _, c, _ = shape
        name = self.namer.of(var, var.name)
        if index is None:
            return [f"{name}[{j}]" for j in range(c)]
        k = static_value(index)
        if isinstance(k, (int, float)) and not isinstance(k, bool):
            return [f"{name}[{c * int(k) + j}]" for j in range(c)]
        if N.has_effects(index):
            raise self.unsupported("an index with side effects into a non-square uniform matrix array", e.span)
        idx = self.index_text(index)
        return [f"{name}[{c} * {idx} + {j}]" for j in range(c)]

    def column_view(self, e: N.Expr):
        """column_texts of a uniform in the column form, or of its truncation ((float3x3)bones[i]): the
        columns kept, each cut to the rows kept."""
        if isinstance(e, N.Convert) and e.kind == "truncate" and e.type.is_matrix:
            cols = self.column_texts(e.expr)
            if cols is None:
                return None
            return [M.head(c, e.type.rows, e.expr.type.rows) for c in cols[:e.type.cols]]
        return self.column_texts(e)

    def matrix_rows(self, e: N.Expr, r: int = 0, c: int = 0) -> list:
        """The first r HLSL rows of a matrix expression, each cut to c components (default: all)."""
        t = e.type
        r, c = r or t.rows, c or t.cols
        cols = self.column_texts(e)
        if cols is not None:
            return [f"{cols[0]}.{M.SWZ[i]}" if c == 1 else
                    f"vec{c}({', '.join(f'{cols[j]}.{M.SWZ[i]}' for j in range(c))})" for i in range(r)]
        if r > 1 and N.has_effects(e):
            raise self.unsupported("a matrix expression with side effects taken apart row by row", e.span)
        m = self.expr(e, P_POST)
        width = M.side(t.rows, t.cols) if self.emulated(t) else t.cols
        return [M.head(f"{m}[{i}]", c, width) for i in range(r)]

    def build_matrix(self, t: NumericType, pieces: list, span: Span) -> str:
        """A matrix of type t from (text, components, node) pieces in HLSL row-major order."""
        if not self.emulated(t):
            return f"{self.gtype(t, span)}({', '.join(p[0] for p in pieces)})"
        rows, cur, fill = [], [], 0
        for text, size, node in pieces:
            off = 0
            while off < size:
                take = min(size - off, t.cols - fill)
                if take == size:
                    cur.append(text)
                else:  # the piece spans rows: its components are read one swizzle per row
                    if node is not None and N.has_effects(node):
                        raise self.unsupported("a constructor argument with side effects that spans matrix rows",
                                               span)
                    cur.append(f"{text}.{M.SWZ[off:off + take]}")
                off += take
                fill += take
                if fill == t.cols:
                    rows.append(cur[0] if len(cur) == 1 and take == t.cols else f"vec{t.cols}({', '.join(cur)})")
                    cur, fill = [], 0
        return M.from_rows(rows, t.rows, t.cols)

    def pieces(self, args) -> list:
        """Constructor arguments as (text, components, node), matrices row by row."""
        out = []
        for a in args:
            at = a.type
            if isinstance(at, NumericType) and at.is_matrix:
                out += [(row, at.cols, None) for row in self.matrix_rows(a)]
            else:
                out.append((self.expr(a, P_POST), at.size if isinstance(at, NumericType) else 1, a))
        return out

    # ------------------------------------------------------------------ types
    def gtype(self, t: Type, span: Span, check: bool = True) -> str:
        if isinstance(t, NumericType):
            base = t.base
            if t.is_matrix:
                if base not in ("float", "half", "double") and check:
                    raise self.unsupported(f"the {base} matrix type '{t}'", span)
                if t.rows != t.cols and not self.t.non_square:
                    return f"mat{M.side(t.rows, t.cols)}"  # padded (back/glsl/matrices.py)
                return f"mat{t.rows}" if t.rows == t.cols else f"mat{t.rows}x{t.cols}"
            if base in ("half", "double", "int", "uint"):
                base = "float"  # SM 2/3 integers are floats (module docstring)
            prefix = {"float": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}[base]
            return base if t.is_scalar else f"{prefix}{t.cols}"
        if isinstance(t, StructType):
            return self.namer.of(t, t.name)
        if isinstance(t, SamplerType):
            if t.dim == "1D" and not self.t.texture_1d:
                return "sampler2D"  # GLSL ES has no 1D textures: a 1D texture is bound as an N x 1 2D texture
            return {"1D": "sampler1D", "2D": "sampler2D", "3D": "sampler3D", "CUBE": "samplerCube"}[t.dim]
        if isinstance(t, ArrayType):
            return self.gtype(t.elem, span, check)
        raise self.unsupported(f"the type '{t}'", span)

    def itype(self, t: NumericType) -> str:
        """The GLSL integer type of an int/uint value, for the bitwise operators of the targets that have them."""
        base = "uint" if t.base == "uint" else "int"
        return base if t.is_scalar else f"{base[0]}vec{t.cols}"

    def truncate(self, text: str, t: NumericType) -> str:
        """float -> int as D3D9 converts: truncation toward zero, the result still a float."""
        if self.t.modern:
            return f"trunc({text})"
        self.use_helper("fx_trunc", self.gtype(t, UNKNOWN_SPAN))
        return f"fx_trunc({text})"

    def converted(self, text: str, frm: NumericType, to: NumericType, span: Span) -> str:
        """`text` (of type `frm`) converted to the base of `to` (same shape)."""
        if to.base in ("int", "uint") and frm.base in ("float", "half", "double"):
            return self.truncate(text, to)
        gto = self.gtype(to, span)
        return text if self.gtype(frm, span) == gto else f"{gto}({text})"

    def type_decl(self, t: Type, span: Span, check: bool = True) -> str:
        """GLSL type with array suffix as used in reflection (`mat4x3[26]`)."""
        dims = ""
        while isinstance(t, ArrayType):
            dims += f"[{t.size}]"
            t = t.elem
        return self.gtype(t, span, check) + dims

    def decl(self, t: Type, name: str, span: Span) -> str:
        dims = ""
        while isinstance(t, ArrayType):
            if t.size == 0:
                raise self.unsupported("an unsized array", span)
            dims += f"[{t.size}]"
            t = t.elem
        return f"{self.gtype(t, span)} {name}{dims}"

    def sampler_type(self, g: N.Variable) -> str:
        functions = [f for r in (self.gen.reach_vs, self.gen.reach_ps) if r for f in r.functions]
        dim = sampler_dim(g, functions)  # a generic sampler takes the dimension of its lookups
        return self.gtype(SamplerType("sampler" + dim), g.span)

    # ------------------------------------------------------------------ program
    def program(self) -> str:
        if self.binding is None:
            body = self.default_stage()
        else:
            body = self.stage_body()
        head = [self.t.directive]
        head += self.extensions
        if self.t.es:
            if self.stage == "pixel" and self.t.version < 300:
                # samplers default to lowp in ES 1.00 fragment shaders, and Mesa then returns texels at
                # reduced precision: highp where the stage has it, as D3D9 samples float textures
                head += ["#ifdef GL_FRAGMENT_PRECISION_HIGH", "precision highp float;", "precision highp sampler2D;",
                         "precision highp samplerCube;", "#else", "precision mediump float;", "#endif"]
            else:
                head += ["precision highp float;", "precision highp int;"]
            if self.t.version >= 300 and any("sampler3D" in ln for ln in body):
                head.append("precision highp sampler3D;")
        entry = self.binding.function.name if self.binding else "(fixed function)"
        profile = self.binding.profile if self.binding else "none"
        head.insert(1 + len(self.extensions), f"// fxtool: {os.path.basename(self.gen.effect.filename)}, technique "
                    f"{self.gen.technique.name}, pass {self.gen.pass_.name}, {self.stage} shader {entry} ({profile})")
        out = head + [""]
        if self.helpers:
            out += list(self.helpers.values()) + [""]
        out += body
        return "\n".join(out).rstrip() + "\n"

    def stage_body(self) -> list:
        gen = self.gen
        r = gen.reach_vs if self.stage == "vertex" else gen.reach_ps
        fn = self.binding.function
        iface = self.gen.vs_iface if self.stage == "vertex" else self.gen.ps_iface
        self.specialized = {id(p): arg if arg is not None else p.init for p, arg in iface.uniforms}
        decls: list = []
        # Structs in dependency order.
        for s in r.structs:
            fields = "".join(f"    {self.decl(f.type, self.namer.of(f, f.name), f.span or s.span)};\n"
                             for f in s.fields)
            decls.append(f"struct {self.gtype(s, s.span)} {{\n{fields}}};")
        # Globals: uniforms, samplers, statics, preshader values.
        init_in_main = []
        for g in r.globals:
            if isinstance(g.type, TextureType) or g.type.hlsl == "string":
                continue
            name = self.namer.of(g, g.name)
            if isinstance(g.type, SamplerType):
                decls.append(f"uniform {self.sampler_type(g)} {name};  // unit {gen.units[id(g)]}")
                continue
            if id(g) in gen.columns:
                rows, cols, n = gen.columns[id(g)]
                decls.append(f"uniform vec{rows} {name}[{cols * (n or 1)}];  // {g.type}: {cols} columns per matrix")
                continue
            if g.is_uniform and not is_preshader(g):
                text = f"uniform {self.decl(g.type, name, g.span)}"
                if g.init is not None and self.t.uniform_initializers and not isinstance(g.type, StructType):
                    text += " = " + self.init_text(g.init, g.type, g.span)
                decls.append(text + ";")
                continue
            # static globals and preshader values: a constant initializer stays, anything else runs in main()
            is_const = static_value(g.init) is not None
            if g.init is not None and is_const and (self.t.array_constructors or not isinstance(g.type, ArrayType)):
                qual = "const " if g.is_const or ("static" in g.storage and g.is_const) else ""
                decls.append(f"{qual}{self.decl(g.type, name, g.span)} = {self.init_text(g.init, g.type, g.span)};")
            else:
                what = "preshader value, computed in main()" if g.is_uniform else "static global"
                decls.append(f"{self.decl(g.type, name, g.span)};  // {what}")
                if g.init is not None:
                    init_in_main.append((g, name))
        # Interface declarations.
        decls += self.interface_decls()
        # Functions, callees first; the entry is specialized (uniform params become constants).
        funcs: list = []
        for f in r.functions:
            funcs += self.function(f, is_entry=f is fn)
        main = self.main_wrapper(init_in_main)
        return decls + [""] + funcs + main

    # ------------------------------------------------------------------ interface
    def attr_name(self, s: Slot) -> str:
        return "a_" + s.semantic

    def attr_type(self, s: Slot) -> NumericType:
        return s.type.with_base("float")  # D3D9 vertex data arrives as floats

    def color_target(self, index: int) -> str:
        if self.t.layout_locations:
            return f"o_COLOR{index}"
        return "gl_FragColor" if index == 0 and len([s for s in self.outputs if s.name == "COLOR"]) == 1 \
            else f"gl_FragData[{index}]"

    def varying_qual(self, direction: str, s: Slot) -> str:
        interp = ""
        if s.type.base == "bool" and not self.t.modern:
            raise self.unsupported(f"the bool varying {s.semantic}", s.span)
        if s.type.base in ("int", "uint", "bool") and self.t.modern:
            interp = "flat "  # D3D9 interpolates the float, but a constant must arrive unchanged
        if self.t.modern:
            return interp + direction
        return "varying"

    def interface_decls(self) -> list:
        out = []
        if self.stage == "vertex":
            for i, s in enumerate(self.attributes):
                ty = self.gtype(self.attr_type(s), s.span)
                if self.t.layout_locations:
                    out.append(f"layout(location = {i}) in {ty} {self.attr_name(s)};")
                else:
                    out.append(f"attribute {ty} {self.attr_name(s)};  // location {i}")
            for s in self.gen.varyings:
                out.append(f"{self.varying_qual('out', s)} {self.gtype(s.type, s.span)} v_{s.semantic};")
        else:
            for s in self.gen.varyings:
                out.append(f"{self.varying_qual('in', s)} {self.gtype(s.type, s.span)} v_{s.semantic};")
            for s in self.outputs:
                if s.name == "COLOR":
                    if s.index > 0 and not self.t.mrt:
                        raise self.unsupported(f"the pixel shader output {s.semantic} (multiple render targets)",
                                               s.span)
                    if s.index > 3:
                        raise fail(G_SEMANTIC, f"{s.semantic}: DX9 has COLOR0..COLOR3 only", s.span)
                    if self.t.layout_locations:
                        out.append(f"layout(location = {s.index}) out vec4 o_COLOR{s.index};")
                elif s.name == "DEPTH":
                    if not self.t.frag_depth:
                        raise self.unsupported("the pixel shader output DEPTH (gl_FragDepth)", s.span)
                else:
                    raise fail(G_SEMANTIC, f"pixel shader output semantic {s.semantic} is not COLORn or DEPTH",
                               s.span)
        return out

    def input_value(self, s: Slot) -> str:
        """GLSL expression for an entry input slot."""
        if self.stage == "vertex":
            src = self.attr_name(s)
            return self.fit(src, self.attr_type(s), s.type)
        if s.name == "VPOS":
            return self.fit("(gl_FragCoord.xy - 0.5)", NumericType("float", 0, 2), s.type)
        if s.name == "VFACE":
            return self.fit("(gl_FrontFacing ? 1.0 : -1.0)", NumericType("float"), s.type)
        if s.name == "POSITION":
            self.note("a pixel shader POSITION input reads gl_FragCoord")
            return self.fit("gl_FragCoord", NumericType("float", 0, 4), s.type)
        for v in self.gen.varyings:
            if v.semantic == s.semantic:
                return self.fit("v_" + s.semantic, v.type, s.type)
        self.note(f"pixel shader input {s.semantic} is not written by the vertex shader: it reads (0, 0, 0, 1)")
        return self.fit("vec4(0.0, 0.0, 0.0, 1.0)", NumericType("float", 0, 4), s.type)

    def fit(self, text: str, frm: NumericType, to: NumericType) -> str:
        """Convert a vector value to another length/base: truncate, or pad with D3D's (0, 0, 0, 1)."""
        if frm.size > to.size:
            swz = "xyzw"[:to.size] if to.size > 1 or not to.is_scalar else "x"
            text = f"{text}.{swz}" if re.fullmatch(r"[\w.\[\]]+|\(.*\)|\w+\(.*\)", text) else f"({text}).{swz}"
        elif frm.size < to.size:
            pad = ["0.0", "0.0", "0.0", "1.0"][frm.size:to.size]
            text = f"vec{to.size}({text}, {', '.join(pad)})"
        if to.base in ("int", "uint"):
            return self.truncate(text, to)
        if to.base == "bool":
            text = f"{self.gtype(to, UNKNOWN_SPAN)}({text})"
        return text

    def build_input(self, t: Type, sem, slots: list) -> str:
        """Constructor of an entry parameter from its input slots (consumed in order)."""
        if isinstance(t, StructType):
            args = [self.build_input(f.type, f.semantic, slots) for f in t.fields]
            return f"{self.gtype(t, t.span)}({', '.join(args)})"
        if isinstance(t, ArrayType):
            if not self.t.array_constructors:
                raise self.unsupported("an array shader input (no array constructors)", slots[0].span)
            args = [self.input_value(slots.pop(0)) for _ in range(t.size)]
            return f"{self.type_decl(t, slots[0].span if slots else UNKNOWN_SPAN)}({', '.join(args)})"
        return self.input_value(slots.pop(0))

    def assign_input(self, t: Type, access: str, slots: list) -> list:
        """Statements that fill `access` (an entry parameter's local) from its input slots, leaf by leaf."""
        if isinstance(t, StructType):
            out = []
            for f in t.fields:
                out += self.assign_input(f.type, f"{access}.{self.namer.of(f, f.name)}", slots)
            return out
        if isinstance(t, ArrayType):
            out = []
            for k in range(t.size):
                out += self.assign_input(t.elem, f"{access}[{k}]", slots)
            return out
        return [f"{access} = {self.input_value(slots.pop(0))};"]

    def store_output(self, s: Slot, value: str) -> list:
        if self.stage == "vertex":
            if s.name == "POSITION":
                return [f"gl_Position = {self.fit(value, s.type.with_base('float'), NumericType('float', 0, 4))};"]
            if s.name == "PSIZE":
                return [f"gl_PointSize = {self.fit(value, s.type, NumericType('float'))};"]
            if any(v.semantic == s.semantic for v in self.gen.varyings):
                return [f"v_{s.semantic} = {value};"]
            return []  # the pixel shader never reads it
        if s.name == "COLOR":
            return [f"{self.color_target(s.index)} = {self.fit(value, s.type, NumericType('float', 0, 4))};"]
        return [f"gl_FragDepth = {self.fit(value, s.type, NumericType('float'))};"]

    def scatter_output(self, t: Type, sem, access: str, slots: list) -> list:
        if isinstance(t, StructType):
            out = []
            for f in t.fields:
                out += self.scatter_output(f.type, f.semantic, f"{access}.{self.namer.of(f, f.name)}", slots)
            return out
        if isinstance(t, ArrayType):
            out = []
            for k in range(t.size):
                out += self.store_output(slots.pop(0), f"{access}[{k}]")
            return out
        return self.store_output(slots.pop(0), access)

    def main_wrapper(self, init_in_main) -> list:
        fn = self.binding.function
        lines = ["void main()", "{"]
        self.lines = []
        self.indent = 1
        for g, name in init_in_main:
            self.assign_init(name, g.init, g.type, g.span)
        lines += self.lines
        iface = self.gen.vs_iface if self.stage == "vertex" else self.gen.ps_iface
        args, post = [], []
        in_slots, out_slots = list(iface.inputs), list(iface.outputs)
        for i, p in enumerate(fn.params):
            if "uniform" in p.storage:
                continue
            if p.direction == "in" and not self.t.array_constructors and has_array(p.type):
                # no array constructors (110, 100es): a local filled element by element
                tmp = f"fx_arg{i}"
                lines.append(f"    {self.decl(p.type, tmp, p.span)};")
                lines += ["    " + x for x in self.assign_input(p.type, tmp, in_slots)]
                args.append(tmp)
            elif p.direction == "in":
                args.append(self.build_input(p.type, p.semantic, in_slots))
            else:
                tmp = f"fx_arg{i}"
                init = (" = " + self.build_input(p.type, p.semantic, in_slots)) if p.direction == "inout" else ""
                lines.append(f"    {self.decl(p.type, tmp, p.span)}{init};")
                args.append(tmp)
                post += self.scatter_output(p.type, p.semantic, tmp, out_slots)
        call = f"{self.namer.of(fn, fn.name)}({', '.join(args)})"
        if fn.return_type.hlsl != "void":
            lines.append(f"    {self.decl(fn.return_type, 'fx_result', fn.span)} = {call};")
            post += self.scatter_output(fn.return_type, fn.return_semantic, "fx_result", out_slots)
        else:
            lines.append(f"    {call};")
        lines += ["    " + x for x in post]
        if self.stage == "vertex" and any(x.startswith("gl_Position =") for x in post):
            lines.append("    " + DEPTH_FIXUP)
        lines.append("}")
        return lines

    def default_stage(self) -> list:
        """A pass with `= NULL` for this stage: D3D9's fixed function, reduced to a pass-through."""
        if self.stage == "pixel":
            self.note("PixelShader = NULL: the fragment shader outputs the COLOR0 varying (or white)")
            col = next((v for v in self.gen.varyings if v.semantic == "COLOR0"), None)
            decls = []
            if col:
                decls.append(f"{self.varying_qual('in', col)} {self.gtype(col.type, col.span)} v_COLOR0;")
            target = "o_COLOR0" if self.t.layout_locations else "gl_FragColor"
            if self.t.layout_locations:
                decls.append("layout(location = 0) out vec4 o_COLOR0;")
            value = self.fit("v_COLOR0", col.type, NumericType("float", 0, 4)) if col else "vec4(1.0)"
            return decls + ["", "void main()", "{", f"    {target} = {value};", "}"]
        self.note("VertexShader = NULL: the vertex shader passes POSITION0 (already in clip space) and every "
                  "pixel shader input through from attributes of the same semantic")
        pos = Slot(N.Semantic("POSITION", 0, "POSITION0"), NumericType("float", 0, 4), UNKNOWN_SPAN)
        self.attributes = [pos] + [s for s in self.gen.ps_in if s.name not in ("VPOS", "VFACE", "POSITION")]
        self.gen.varyings = [s for s in self.attributes[1:]]
        decls = self.interface_decls()
        body = ["void main()", "{", "    gl_Position = a_POSITION0;", "    " + DEPTH_FIXUP]
        body += [f"    v_{s.semantic} = a_{s.semantic};" for s in self.gen.varyings]
        return decls + [""] + body + ["}"]

    # ------------------------------------------------------------------ functions and statements
    def function(self, fn: N.Function, is_entry: bool) -> list:
        if fn.body is None:
            real = next((f for f in self.gen.effect.overloads(fn.name) if f.body is not None and
                         [str(p.type) for p in f.params] == [str(p.type) for p in fn.params]), None)
            if real is None:
                raise fail(G_SELECT, f"function '{fn.name}' is declared but never defined", fn.span)
            fn = real
        self.lines = []
        self.indent = 0
        params = []
        consts = []
        for p in fn.params:
            value = self.specialized.get(id(p)) if is_entry and "uniform" in p.storage else None
            if isinstance(value, N.VarRef) and isinstance(p.type, ArrayType) and value.var.kind == "global":
                # an array argument that is a global: read the global itself (targets without array
                # assignment cannot copy it, and nothing can write a uniform parameter)
                self.namer.names[id(p)] = self.namer.of(value.var, value.var.name)
                if id(value.var) in self.gen.columns:
                    self.gen.columns[id(p)] = self.gen.columns[id(value.var)]
                continue
            pname = self.namer.of(p, p.name)
            if is_entry and "uniform" in p.storage:
                if value is None:
                    raise fail(G_SEMANTIC, f"uniform parameter '{p.name}' has no compile argument", p.span)
                q = "const " if static_value(value) is not None else ""
                consts.append(f"{q}{self.decl(p.type, pname, p.span)} = {self.expr(value)};")
                continue
            if isinstance(p.type, StructType) or isinstance(p.type, ArrayType) or isinstance(p.type, NumericType) \
                    or isinstance(p.type, SamplerType):
                qual = {"in": "", "out": "out ", "inout": "inout "}[p.direction]
                if qual and isinstance(p.type, ArrayType) and not self.t.array_out_params:
                    raise self.unsupported(f"the array {p.direction} parameter '{p.name}'", p.span)
                params.append(qual + self.decl(p.type, pname, p.span))
            else:
                raise self.unsupported(f"a parameter of type '{p.type}'", p.span)
        ret = "void" if fn.return_type.hlsl == "void" else self.gtype(fn.return_type, fn.span)
        if isinstance(fn.return_type, ArrayType):
            raise self.unsupported("an array return type", fn.span)
        self.emit(f"{ret} {self.namer.of(fn, fn.name)}({', '.join(params)})")
        self.emit("{")
        self.indent += 1
        if is_entry and consts:
            self.emit("// compile-time arguments of the pass")
            for c in consts:
                self.emit(c)
        for s in fn.body.stmts:
            self.stmt(s)
        self.indent -= 1
        self.emit("}")
        self.emit()
        return self.lines

    def stmt(self, s: N.Stmt):
        m = getattr(self, "stmt_" + type(s).__name__)
        m(s)

    def stmt_Block(self, s: N.Block):
        self.emit("{")
        self.indent += 1
        for x in s.stmts:
            self.stmt(x)
        self.indent -= 1
        self.emit("}")

    def sub(self, s: N.Stmt):
        """A statement as the body of if/for/while: always braced."""
        if isinstance(s, N.Block):
            self.stmt_Block(s)
        else:
            self.emit("{")
            self.indent += 1
            self.stmt(s)
            self.indent -= 1
            self.emit("}")

    def stmt_DeclStmt(self, s: N.DeclStmt):
        for v in s.vars:
            name = self.namer.of(v, v.name)
            if v.init is None:
                self.emit(self.decl(v.type, name, v.span) + ";")
            elif isinstance(v.type, ArrayType) and not self.t.array_constructors:
                self.emit(self.decl(v.type, name, v.span) + ";")
                self.assign_init(name, v.init, v.type, v.span)
            else:
                self.emit(f"{self.decl(v.type, name, v.span)} = {self.init_text(v.init, v.type, v.span)};")

    def assign_init(self, name: str, init: N.Expr, t: Type, span: Span):
        if isinstance(t, ArrayType) and not self.t.array_constructors:
            if isinstance(init, N.VarRef):  # a copy (a written uniform's, W0004): element by element
                for i in range(t.size):
                    index = N.Literal(NumericType("int"), span, i)
                    self.assign_init(f"{name}[{i}]", N.Index(t.elem, span, init, index), t.elem, span)
                return
            if not isinstance(init, N.InitList):
                raise self.unsupported("an array assignment", span)
            for path, text in self.flat_init(t, iter(init.elems), name, span):
                self.emit(f"{path} = {text};")
        else:
            self.emit(f"{name} = {self.init_text(init, t, span)};")

    def flat_init(self, t: Type, it, path: str, span: Span):
        if isinstance(t, ArrayType):
            for i in range(t.size):
                yield from self.flat_init(t.elem, it, f"{path}[{i}]", span)
        else:
            yield path, self.group(t, it, span)

    def init_text(self, init: N.Expr, t: Type, span: Span) -> str:
        if isinstance(init, N.InitList):
            return self.group(t, iter(init.elems), span)
        return self.expr(init)

    def group(self, t: Type, it, span: Span) -> str:
        """Regroup flattened initializer leaves into GLSL constructors of type `t`."""
        if isinstance(t, ArrayType):
            if not self.t.array_constructors:
                raise self.unsupported("an array constructor", span)
            elems = [self.group(t.elem, it, span) for _ in range(t.size)]
            return f"{self.type_decl(t, span).replace('[', '[', 1)}({', '.join(elems)})"
        if isinstance(t, StructType):
            return f"{self.gtype(t, span)}({', '.join(self.group(f.type, it, span) for f in t.fields)})"
        if isinstance(t, NumericType):
            parts = [self.expr(next(it)) for _ in range(t.components)]
            if t.is_scalar:
                return parts[0]
            if self.emulated(t):
                return self.build_matrix(t, [(p, 1, None) for p in parts], span)
            return f"{self.gtype(t, span)}({', '.join(parts)})"
        raise self.unsupported(f"an initializer of type '{t}'", span)

    def stmt_ExprStmt(self, s: N.ExprStmt):
        e = s.expr
        if isinstance(e, N.IntrinsicCall) and e.name == "clip":
            self.clip(e)
            return
        if isinstance(e, N.IntrinsicCall) and e.name == "sincos":
            x = self.expr(e.args[0], P_POST)
            self.emit(f"{self.expr(e.args[1], P_ASSIGN + 1)} = sin({x});")
            self.emit(f"{self.expr(e.args[2], P_ASSIGN + 1)} = cos({x});")
            return
        self.emit(self.expr(e) + ";")

    def clip(self, e: N.IntrinsicCall):
        if self.stage != "pixel":
            raise fail(G_STAGE, "clip() is only valid in a pixel shader", e.span)
        a = e.args[0]
        if a.type.is_scalar:
            self.emit(f"if ({self.expr(a, P_REL + 1)} < 0.0) discard;")
        else:
            self.emit(f"if (any(lessThan({self.expr(a)}, {self.gtype(a.type, a.span)}(0.0)))) discard;")

    def stmt_If(self, s: N.If):
        self.emit(f"if ({self.expr(s.cond)})")
        self.sub(s.then)
        o = s.otherwise
        while o is not None:
            if isinstance(o, N.If):
                self.emit(f"else if ({self.expr(o.cond)})")
                self.sub(o.then)
                o = o.otherwise
            else:
                self.emit("else")
                self.sub(o)
                o = None

    def stmt_For(self, s: N.For):
        init = ""
        if isinstance(s.init, N.DeclStmt):
            parts = []
            for v in s.init.vars:
                name = self.namer.of(v, v.name)
                parts.append(name + (f" = {self.init_text(v.init, v.type, v.span)}" if v.init is not None else ""))
            init = f"{self.gtype(s.init.vars[0].type, s.span)} {', '.join(parts)}" if parts else ""
        elif isinstance(s.init, N.ExprStmt):
            init = self.expr(s.init.expr)
        cond = self.expr(s.cond) if s.cond is not None else ""
        step = self.expr(s.step) if s.step is not None else ""
        self.emit(f"for ({init}; {cond}; {step})".replace("; )", ";)"))
        self.sub(s.body)

    def stmt_While(self, s: N.While):
        self.emit(f"while ({self.expr(s.cond)})")
        self.sub(s.body)

    def stmt_DoWhile(self, s: N.DoWhile):
        self.emit("do")
        self.sub(s.body)
        self.emit(f"while ({self.expr(s.cond)});")

    def stmt_Break(self, s):
        self.emit("break;")

    def stmt_Continue(self, s):
        self.emit("continue;")

    def stmt_Return(self, s: N.Return):
        self.emit(f"return {self.expr(s.value)};" if s.value is not None else "return;")

    def stmt_Discard(self, s):
        if self.stage != "pixel":
            raise fail(G_STAGE, "discard is only valid in a pixel shader", s.span)
        self.emit("discard;")

    # ------------------------------------------------------------------ expressions
    def expr(self, e: N.Expr, prec: int = P_ASSIGN) -> str:
        text, p = getattr(self, "expr_" + type(e).__name__)(e)
        return f"({text})" if p < prec else text

    def expr_Literal(self, e: N.Literal):
        t = e.type
        v = e.value
        if isinstance(t, NumericType) and t.base == "bool" or isinstance(v, bool):
            return ("true" if v else "false"), P_ATOM
        return float_lit(float(v))

    def expr_VarRef(self, e: N.VarRef):
        if id(e.var) in self.gen.columns:
            cols = self.column_texts(e)
            if cols is None:
                raise self.unsupported(f"the non-square uniform matrix array '{e.var.name}' used as a whole "
                                       "(index it)", e.span)
            t = e.type
            return f"{self.use(M.load(t.rows, t.cols))}({', '.join(cols)})", P_POST
        return self.namer.of(e.var, e.var.name), P_ATOM

    def expr_Swizzle(self, e: N.Swizzle):
        bt = e.base.type
        if isinstance(bt, NumericType) and bt.is_scalar:
            base = self.expr(e.base)
            if len(e.indices) == 1:
                return self.expr_passthrough(e.base)
            return f"{self.gtype(e.type, e.span)}({base})", P_POST
        return f"{self.expr(e.base, P_POST)}.{''.join('xyzw'[i] for i in e.indices)}", P_POST

    def expr_MatrixSwizzle(self, e: N.MatrixSwizzle):
        cols = self.column_texts(e.base)
        if cols is not None:
            parts = [f"{cols[c]}.{M.SWZ[r]}" for r, c in e.elements]
        else:
            base = self.expr(e.base, P_POST)
            parts = [f"{base}[{r}][{c}]" for r, c in e.elements]
        if len(parts) == 1:
            return parts[0], P_POST
        return f"{self.gtype(e.type, e.span)}({', '.join(parts)})", P_POST

    def expr_Member(self, e: N.Member):
        return f"{self.expr(e.base, P_POST)}.{self.namer.of(e.field, e.field.name)}", P_POST

    def index_text(self, index: N.Expr) -> str:
        """An index as a GLSL int (SM 2/3 ints are floats in the GLSL this backend writes)."""
        if isinstance(index, N.Literal) and isinstance(index.value, (int, float)):
            return str(int(index.value))
        return f"int({self.expr(index)})"

    def expr_Index(self, e: N.Index):
        bt = e.base.type
        if self.gen.columns:
            cols = self.column_texts(e)
            if cols is not None:  # an element of a uniform matrix array in the column form, as a value
                return f"{self.use(M.load(e.type.rows, e.type.cols))}({', '.join(cols)})", P_POST
            cols = self.column_texts(e.base) if isinstance(bt, NumericType) and bt.is_matrix else None
            if cols is not None:  # row i of it: component i of every column
                k = static_value(e.index)
                if isinstance(k, (int, float)) and not isinstance(k, bool):
                    parts = [f"{c}.{M.SWZ[int(k)]}" for c in cols]
                else:
                    if N.has_effects(e.index):
                        raise self.unsupported("an index with side effects into a non-square uniform matrix",
                                               e.span)
                    parts = [f"{c}[{self.index_text(e.index)}]" for c in cols]
                return f"vec{len(cols)}({', '.join(parts)})", P_POST
        text = f"{self.expr(e.base, P_POST)}[{self.index_text(e.index)}]"
        if self.emulated(bt):  # row i of a padded matrix: its first C components
            return M.head(text, bt.cols, M.side(bt.rows, bt.cols)), P_POST
        return text, P_POST

    def expr_Unary(self, e: N.Unary):
        t = e.operand.type
        if e.op == "+":
            return self.expr(e.operand, P_UNARY), P_UNARY
        if e.op == "!" and isinstance(t, NumericType) and not t.is_scalar:
            return f"not({self.expr(e.operand)})", P_POST
        if e.op == "~":
            if not self.t.modern:
                raise self.unsupported("the bitwise operator '~'", e.span)
            return f"{self.gtype(e.type, e.span)}(~{self.itype(t)}({self.expr(e.operand)}))", P_POST
        return f"{e.op}{self.expr(e.operand, P_UNARY)}", P_UNARY

    def operand(self, x: N.Expr, prec: int) -> str:
        """A binary operand; scalar splats stay scalars (GLSL mixes scalars and vectors/matrices in + - * /)."""
        if isinstance(x, N.Convert) and x.kind == "splat" and isinstance(x.expr.type, NumericType) \
                and x.expr.type.base == x.type.base:
            return self.expr(x.expr, prec)
        return self.expr(x, prec)

    def expr_Binary(self, e: N.Binary):
        op = e.op
        if op == ",":  # always parenthesized: in an argument list a bare comma would split the argument
            return f"({self.expr(e.left, P_ASSIGN)}, {self.expr(e.right, P_ASSIGN)})", P_ATOM
        lt = e.left.type
        vec = isinstance(lt, NumericType) and not lt.is_scalar
        if op in VEC_CMP and vec:
            if lt.is_matrix:
                raise self.unsupported("a comparison of matrices", e.span)
            return f"{VEC_CMP[op]}({self.expr(e.left)}, {self.expr(e.right)})", P_POST
        if op in ("&&", "||") and vec:
            n = lt.cols
            a, b = self.expr(e.left, P_POST), self.expr(e.right, P_POST)
            comps = [f"{a}.{c} {op} {b}.{c}" for c in "xyzw"[:n]]
            return f"bvec{n}({', '.join(comps)})", P_POST
        if op in ("&", "|", "^", "<<", ">>"):
            return self.bitwise(op, e.left, e.right, e.type, e.span), P_POST
        if op == "%":
            return self.modulo(e.left, e.right, e.type, e.span), P_POST
        if op == "/" and isinstance(lt, NumericType) and lt.base in ("int", "uint") and not lt.is_matrix:
            return self.int_division(e.left, e.right, e.type, e.span), P_POST
        if op == "*" and isinstance(lt, NumericType) and lt.is_matrix:
            for a, b in ((e.left, e.right), (e.right, e.left)):
                if isinstance(b, N.Convert) and b.kind == "splat":
                    return f"{self.expr(a, P_MUL)} * {self.expr(b.expr, P_MUL + 1)}", P_MUL
            return f"matrixCompMult({self.expr(e.left)}, {self.expr(e.right)})", P_POST
        p = BIN_PREC[op]
        if op in ("==", "!=", "<", ">", "<=", ">=", "&&", "||"):
            return f"{self.expr(e.left, p)} {op} {self.expr(e.right, p + 1)}", p
        return f"{self.operand(e.left, p)} {op} {self.operand(e.right, p + 1)}", p

    def int_division(self, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        """Integer `/` as SM 2/3 runs it (ints are floats there): the float quotient truncated toward zero."""
        return self.truncate(f"{self.operand(left, P_MUL)} / {self.operand(right, P_MUL + 1)}", t)

    def bitwise(self, op: str, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        """A bitwise operator (SM 4 integers; the targets before GLSL 1.30 / ES 3.00 have none): computed on the
        GLSL integers of the whole-number floats."""
        if not self.t.modern:
            raise self.unsupported(f"the bitwise operator '{op}'", span)
        a = f"{self.itype(left.type)}({self.expr(left)})"
        b = f"{self.itype(right.type)}({self.expr(right)})"
        if op in ("<<", ">>") and left.type.base != right.type.base:
            b = f"{self.itype(right.type.with_base(left.type.base))}({b})"
        return f"{self.gtype(t, span)}({a} {op} {b})"

    def modulo(self, left: N.Expr, right: N.Expr, t: NumericType, span: Span) -> str:
        if t.is_matrix:
            raise self.unsupported("'%' on matrices", span)
        gt = self.gtype(t, span)
        if t.is_float:
            self.use_helper("fx_fmod", gt)
            return f"fx_fmod({self.expr(left)}, {self.expr(right)})"
        ft = self.gtype(t.with_base("float"), span)
        self.use_helper("fx_fmod", ft)
        return f"{gt}(fx_fmod({ft}({self.expr(left)}), {ft}({self.expr(right)})))"

    def expr_Ternary(self, e: N.Ternary):
        ct = e.cond.type
        if isinstance(ct, NumericType) and not ct.is_scalar:
            n = ct.cols
            t = e.type
            if self.t.modern and isinstance(t, NumericType) and t.is_float:
                return f"mix({self.expr(e.otherwise)}, {self.expr(e.then)}, {self.expr(e.cond)})", P_POST
            c, a, b = (self.expr(x, P_POST) for x in (e.cond, e.then, e.otherwise))
            comps = [f"{c}.{k} ? {a}.{k} : {b}.{k}" for k in "xyzw"[:n]]
            return f"{self.gtype(t, e.span)}({', '.join(comps)})", P_POST
        return (f"{self.expr(e.cond, P_OR)} ? {self.expr(e.then, P_ASSIGN)} : {self.expr(e.otherwise, P_TERN)}",
                P_TERN)

    def expr_Assign(self, e: N.Assign):
        tt = e.target.type
        target = self.expr(e.target, P_UNARY)
        op = e.op
        if isinstance(e.target, N.MatrixSwizzle) and len(e.target.elements) > 1:
            raise self.unsupported("an assignment to a multi-element matrix swizzle", e.span)
        if op == "%=":
            return f"{target} = {self.modulo(e.target, e.value, tt, e.span)}", P_ASSIGN
        if op == "/=" and isinstance(tt, NumericType) and tt.base in ("int", "uint") and not tt.is_matrix \
                and isinstance(e.value.type, NumericType) and e.value.type.base == tt.base:
            return f"{target} = {self.int_division(e.target, e.value, tt, e.span)}", P_ASSIGN
        if op == "*=" and isinstance(tt, NumericType) and tt.is_matrix:
            v = e.value
            if isinstance(v, N.Convert) and v.kind == "splat":
                return f"{target} *= {self.expr(v.expr, P_ASSIGN)}", P_ASSIGN
            return f"{target} = matrixCompMult({target}, {self.expr(v)})", P_ASSIGN
        if op in ("&=", "|=", "^=", "<<=", ">>="):
            if N.has_effects(e.target):
                raise self.unsupported(f"'{op}' on a target with side effects", e.span)
            return f"{target} = {self.bitwise(op[:-1], e.target, e.value, tt, e.span)}", P_ASSIGN
        vt = e.value.type
        if op != "=" and isinstance(tt, NumericType) and isinstance(vt, NumericType) and vt.base != tt.base:
            # `i += 0.5` computes in float and converts back (HLSL); GLSL has no mixed-type compound assignment
            if N.has_effects(e.target):
                raise self.unsupported(f"'{op}' with a converted value on a target with side effects", e.span)
            wide = tt.with_base(vt.base)
            inner = f"{self.converted(self.expr(e.target), tt, wide, e.span)} {op[:-1]} {self.expr(e.value, P_MUL + 1)}"
            return f"{target} = {self.converted(inner, wide, tt, e.span)}", P_ASSIGN
        value = self.operand(e.value, P_ASSIGN) if op != "=" else self.expr(e.value, P_ASSIGN)
        return f"{target} {op} {value}", P_ASSIGN

    def expr_IncDec(self, e: N.IncDec):
        t = self.expr(e.target, P_POST)
        return (f"{e.op}{t}", P_UNARY) if e.prefix else (f"{t}{e.op}", P_POST)

    def expr_Call(self, e: N.Call):
        fn = e.function
        if fn.body is None:
            fn = next((f for f in self.gen.effect.overloads(fn.name) if f.body is not None and
                       [str(p.type) for p in f.params] == [str(p.type) for p in fn.params]), fn)
        return f"{self.namer.of(fn, fn.name)}({', '.join(self.expr(a) for a in e.args)})", P_POST

    def expr_Construct(self, e: N.Construct):
        if self.emulated(e.type):
            return self.build_matrix(e.type, self.pieces(e.args), e.span), P_POST
        parts = []
        for a in e.args:
            at = a.type
            if isinstance(at, NumericType) and at.is_matrix:
                parts += self.matrix_rows(a)  # GLSL column i = HLSL row i
            else:
                parts.append(self.expr(a))
        return f"{self.gtype(e.type, e.span)}({', '.join(parts)})", P_POST

    def expr_InitList(self, e: N.InitList):
        return self.group(e.type, iter(e.elems), e.span), P_POST

    def expr_Convert(self, e: N.Convert):
        frm, to = e.expr.type, e.type
        if isinstance(to, StructType):  # (S)0: every field from the scalar
            return self.struct_from_scalar(to, e.expr, e.span), P_POST
        if not (isinstance(frm, NumericType) and isinstance(to, NumericType)):
            raise self.unsupported(f"a conversion from '{frm}' to '{to}'", e.span)
        gto = self.gtype(to, e.span)
        if e.kind == "base":
            if self.gtype(frm, e.span) == gto and not (to.base in ("int", "uint") and frm.is_float):
                return self.expr_passthrough(e.expr)
            return self.converted(self.expr(e.expr), frm, to, e.span), P_POST
        if e.kind == "splat":
            x = self.expr(e.expr)
            if self.emulated(to):  # every column of the padded matrix, padding included
                n = M.side(to.rows, to.cols)
                return f"{gto}({', '.join([f'vec{n}({x})'] * n)})", P_POST
            if to.is_matrix:
                col = f"vec{to.cols}({x})"
                return f"{gto}({', '.join([col] * to.rows)})", P_POST
            return f"{gto}({x})", P_POST
        if e.kind == "truncate" and frm.is_matrix and (self.emulated(frm) or self.emulated(to)
                                                        or self.column_texts(e.expr) is not None):
            if to.is_matrix:
                rows = self.matrix_rows(e.expr, to.rows, to.cols)
                return (M.from_rows(rows, to.rows, to.cols) if self.emulated(to) else f"{gto}({', '.join(rows)})",
                        P_POST)
            if to.cols > frm.cols:
                raise self.unsupported(f"a truncation of '{frm}' to '{to}' across rows", e.span)
            return self.matrix_rows(e.expr, 1, to.size)[0], P_POST
        if e.kind == "truncate":
            if to.is_scalar:
                if frm.is_matrix:
                    return f"{self.expr(e.expr, P_POST)}[0][0]", P_POST
                return f"{self.expr(e.expr, P_POST)}.x", P_POST
            if to.is_vector:
                return f"{self.expr(e.expr, P_POST)}.{'xyzw'[:to.cols]}", P_POST
            if self.t.non_square:
                return f"{gto}({self.expr(e.expr)})", P_POST
            m = self.expr(e.expr, P_POST)
            cols = [f"{m}[{i}].{'xyzw'[:to.cols]}" for i in range(to.rows)]
            return f"{gto}({', '.join(cols)})", P_POST
        # "cast": same component count, different shape (float4 <-> float2x2): row-major order both ways
        if self.emulated(to) or self.emulated(frm) or self.column_texts(e.expr) is not None:
            if to.is_matrix:
                return self.build_matrix(to, self.pieces([e.expr]), e.span), P_POST
            return f"{gto}({', '.join(self.matrix_rows(e.expr))})", P_POST
        if frm.is_matrix:
            m = self.expr(e.expr, P_POST)
            return f"{gto}({', '.join(f'{m}[{i}]' for i in range(frm.rows))})", P_POST
        return f"{gto}({self.expr(e.expr)})", P_POST

    def expr_passthrough(self, e: N.Expr):
        return getattr(self, "expr_" + type(e).__name__)(e)

    def struct_from_scalar(self, t: Type, x: N.Expr, span: Span) -> str:
        xs = self.expr(x)
        src = x.type

        def build(ft):
            if isinstance(ft, StructType):
                return f"{self.gtype(ft, span)}({', '.join(build(f.type) for f in ft.fields)})"
            if isinstance(ft, ArrayType):
                if not self.t.array_constructors:
                    raise self.unsupported("an array constructor", span)
                return f"{self.type_decl(ft, span)}({', '.join(build(ft.elem) for _ in range(ft.size))})"
            if isinstance(ft, NumericType):
                s = self.converted(xs, src, NumericType(ft.base), span)
                if ft.is_scalar:
                    return s
                if ft.is_matrix:
                    return f"{self.gtype(ft, span)}({', '.join([f'vec{ft.cols}({s})'] * ft.rows)})"
                return f"{self.gtype(ft, span)}({s})"
            raise self.unsupported(f"a cast to a struct with a '{ft}' field", span)
        return build(t)

    # ------------------------------------------------------------------ intrinsics
    def use_helper(self, name: str, gt: str):
        trunc = "trunc" if self.t.modern else "fx_trunc"
        if trunc == "fx_trunc" and name in ("fx_fmod", "fx_modf"):
            self.use_helper("fx_trunc", gt)
        self.helper(f"{name}:{gt}", I.HELPERS[name].format(T=gt, TRUNC=trunc))

    def expr_IntrinsicCall(self, e: N.IntrinsicCall):
        name = e.name
        args = e.args
        if name in I.RENAMED:
            return f"{I.RENAMED[name]}({', '.join(self.expr(a) for a in args)})", P_POST
        if name in I.DERIVATIVES:
            if self.stage != "pixel":
                raise fail(G_STAGE, f"{name}() is only valid in a pixel shader", e.span)
            if self.t.es and self.t.version < 300:
                self.need_ext("#extension GL_OES_standard_derivatives : enable")
            call = f"{I.DERIVATIVES[name]}({', '.join(self.expr(a) for a in args)})"
            if name.startswith("ddy"):
                # D3D window y grows downward, GL's upward: the same screen-space difference has the other sign
                return f"-{call}", P_UNARY
            return call, P_POST
        if name in I.INT_CAPABLE:
            t = e.type
            if t.base in ("int", "uint") and not self.t.modern:
                ft = self.gtype(t.with_base("float"), e.span)
                inner = ", ".join(f"{ft}({self.expr(a)})" for a in args)
                return f"{self.gtype(t, e.span)}({I.INT_CAPABLE[name]}({inner}))", P_POST
            return f"{I.INT_CAPABLE[name]}({', '.join(self.expr(a) for a in args)})", P_POST
        if name in I_TEX:
            return self.texture(e), P_POST
        m = getattr(self, "intrinsic_" + name, None)
        if m is None:
            raise self.unsupported(f"the intrinsic '{name}'", e.span)
        return m(e)

    def a(self, e: N.IntrinsicCall, i: int, prec: int = 0) -> str:
        return self.expr(e.args[i], prec)

    def intrinsic_saturate(self, e):
        return f"clamp({self.a(e, 0)}, 0.0, 1.0)", P_POST

    def intrinsic_fmod(self, e):
        return self.modulo(e.args[0], e.args[1], e.type, e.span), P_POST

    def intrinsic_round(self, e):
        self.use_helper("fx_round", self.gtype(e.type, e.span))
        return f"fx_round({self.a(e, 0)})", P_POST

    def intrinsic_trunc(self, e):
        return self.truncate(self.a(e, 0), e.type), P_POST

    def intrinsic_rcp(self, e):
        return f"1.0 / {self.a(e, 0, P_MUL + 1)}", P_MUL

    def intrinsic_mad(self, e):
        return f"{self.a(e, 0, P_MUL)} * {self.a(e, 1, P_MUL + 1)} + {self.a(e, 2, P_ADD + 1)}", P_ADD

    intrinsic_fma = intrinsic_mad

    def intrinsic_ldexp(self, e):
        return f"{self.a(e, 0, P_MUL)} * exp2({self.a(e, 1)})", P_MUL

    def intrinsic_log10(self, e):
        return f"log2({self.a(e, 0)}) * 0.30102999566398120", P_MUL

    def _hyper(self, e, fn):
        if self.t.hyperbolic:
            return f"{fn}({self.a(e, 0)})", P_POST
        self.use_helper("fx_" + fn, self.gtype(e.type, e.span))
        return f"fx_{fn}({self.a(e, 0)})", P_POST

    def intrinsic_sinh(self, e):
        return self._hyper(e, "sinh")

    def intrinsic_cosh(self, e):
        return self._hyper(e, "cosh")

    def intrinsic_tanh(self, e):
        return self._hyper(e, "tanh")

    def intrinsic_isnan(self, e):
        t = e.args[0].type
        if self.t.modern:
            return f"isnan({self.a(e, 0)})", P_POST
        x = self.a(e, 0, P_POST)  # NaN is the only value unequal to itself
        return (f"!({x} == {x})", P_UNARY) if t.is_scalar else (f"notEqual({x}, {x})", P_POST)

    def intrinsic_isinf(self, e):
        t = e.args[0].type
        if self.t.modern:
            return f"isinf({self.a(e, 0)})", P_POST
        x = self.a(e, 0)
        if t.is_scalar:
            return f"abs({x}) > {I.FLT_MAX}", P_REL
        return f"greaterThan(abs({x}), {self.gtype(t, e.span)}({I.FLT_MAX}))", P_POST

    def intrinsic_isfinite(self, e):
        t = e.args[0].type
        x = self.a(e, 0)  # NaN compares false, so |x| <= FLT_MAX is false for NaN and infinities
        if t.is_scalar:
            return f"abs({x}) <= {I.FLT_MAX}", P_REL
        return f"lessThanEqual(abs({x}), {self.gtype(t, e.span)}({I.FLT_MAX}))", P_POST

    def _as_bool(self, x: N.Expr) -> str:
        t = x.type
        if t.base == "bool":
            return self.expr(x)
        zero = "0.0" if t.is_float else "0"
        if t.is_scalar:
            return f"({self.expr(x, P_EQ)} != {zero})"
        if t.is_matrix:
            raise self.unsupported("all()/any() of a matrix", x.span)
        return f"notEqual({self.expr(x)}, {self.gtype(t, x.span)}({zero}))"

    def intrinsic_all(self, e):
        x = e.args[0]
        return (self._as_bool(x), P_POST) if x.type.is_scalar else (f"all({self._as_bool(x)})", P_POST)

    def intrinsic_any(self, e):
        x = e.args[0]
        return (self._as_bool(x), P_POST) if x.type.is_scalar else (f"any({self._as_bool(x)})", P_POST)

    def intrinsic_dot(self, e):
        t = e.args[0].type
        if t.base in ("int", "uint"):
            ft = self.gtype(t.with_base("float"), e.span)
            return f"{self.gtype(e.type, e.span)}(dot({ft}({self.a(e, 0)}), {ft}({self.a(e, 1)})))", P_POST
        return f"dot({self.a(e, 0)}, {self.a(e, 1)})", P_POST

    def intrinsic_mul(self, e):
        a, b = e.args
        at, bt = a.type, b.type
        if at.is_scalar or bt.is_scalar:
            return f"{self.expr(a, P_MUL)} * {self.expr(b, P_MUL + 1)}", P_MUL
        if at.is_vector and bt.is_vector:
            return self.intrinsic_dot(e)
        if at.base not in ("float", "half", "double"):
            raise self.unsupported(f"mul() of '{at}' and '{bt}' (integer matrices)", e.span)
        if self.emulated(at) or self.emulated(bt) or (
                self.gen.columns and self.column_view(b if at.is_vector else a) is not None):
            return self.mul_non_square(a, b), P_POST
        # GLSL holds the transpose (module docstring), so the operands swap: v*M is M^T v, M*v is v M^T,
        # and (AB)^T = B^T A^T
        return f"{self.expr(b, P_MUL)} * {self.expr(a, P_MUL + 1)}", P_MUL

    def mul_non_square(self, a: N.Expr, b: N.Expr) -> str:
        """mul() with a non-square operand on 110/100es: a helper per shape; a uniform in the column form
        passes its columns (mul(v, M) is then one dot product per column, as a D3D9 vs_1_1 skinning shader)."""
        at, bt = a.type, b.type
        if at.is_vector or bt.is_vector:
            m, v = (b, a) if at.is_vector else (a, b)
            cols = self.column_view(m)
            helper = (M.mul_vector_matrix if at.is_vector else M.mul_matrix_vector)(m.type.rows, m.type.cols,
                                                                                  cols is not None)
            margs = cols if cols is not None else [self.expr(m)]
            args = [self.expr(v)] + margs if at.is_vector else margs + [self.expr(v)]
            return f"{self.use(helper)}({', '.join(args)})"
        return f"{self.use(M.mul_matrix_matrix(at.rows, at.cols, bt.cols))}({self.expr(a)}, {self.expr(b)})"

    def intrinsic_transpose(self, e):
        t = e.args[0].type
        if self.t.transpose:
            return f"transpose({self.a(e, 0)})", P_POST
        if self.emulated(t):
            cols = self.column_texts(e.args[0])
            if cols is not None:  # the columns are the rows of the transpose
                return M.from_rows(cols, t.cols, t.rows), P_POST
            return f"{self.use(M.transpose(t.rows, t.cols))}({self.a(e, 0)})", P_POST
        if t.rows != t.cols:
            raise self.unsupported(f"transpose of '{t}'", e.span)
        self.helper(f"fx_transpose:{t.rows}", I.transpose_helper(t.rows))
        return f"fx_transpose({self.a(e, 0)})", P_POST

    def intrinsic_determinant(self, e):
        t = e.args[0].type
        if self.t.determinant:
            return f"determinant({self.a(e, 0)})", P_POST
        self.helper(f"fx_determinant:{t.rows}", {2: I.DET2, 3: I.DET3, 4: I.DET4}[t.rows])
        return f"fx_determinant({self.a(e, 0)})", P_POST

    def intrinsic_lit(self, e):
        self.helper("fx_lit", I.HELPERS["fx_lit"].format())
        return f"fx_lit({', '.join(self.expr(a) for a in e.args)})", P_POST

    def intrinsic_dst(self, e):
        a, b = self.a(e, 0, P_POST), self.a(e, 1, P_POST)
        return f"vec4(1.0, {a}.y * {b}.y, {a}.z, {b}.w)", P_POST

    def intrinsic_sincos(self, e):
        x = self.a(e, 0)
        return (f"{self.a(e, 1, P_ASSIGN + 1)} = sin({x}), {self.a(e, 2, P_ASSIGN + 1)} = cos({x})", P_COMMA)

    def intrinsic_modf(self, e):
        if self.t.modern:
            return f"modf({self.a(e, 0)}, {self.a(e, 1)})", P_POST
        self.use_helper("fx_modf", self.gtype(e.type, e.span))
        return f"fx_modf({self.a(e, 0)}, {self.a(e, 1)})", P_POST

    def intrinsic_frexp(self, e):
        self.use_helper("fx_frexp", self.gtype(e.type, e.span))
        return f"fx_frexp({self.a(e, 0)}, {self.a(e, 1)})", P_POST

    def intrinsic_D3DCOLORtoUBYTE4(self, e):
        # D3D9 colours are BGRA in memory: swap to RGBA and scale as fxc does (255.001953 survives truncation).
        return self.truncate(f"{self.a(e, 0, P_POST)}.zyxw * 255.001953", e.type), P_POST

    def intrinsic_clip(self, e):
        raise fail(G_STAGE, "clip() must be used as a statement", e.span)

    def intrinsic_sign(self, e):
        t = e.args[0].type
        x = self.a(e, 0)
        if t.base in ("int", "uint") and not self.t.modern:
            x = f"{self.gtype(t.with_base('float'), e.span)}({x})"
        elif t.base == "bool":
            x = f"{self.gtype(t.with_base('float'), e.span)}({x})"
        return f"{self.gtype(e.type, e.span)}(sign({x}))", P_POST

    def _bits(self, e, target_base):
        t = e.args[0].type
        if t.base == target_base or (t.base in ("half", "double") and target_base == "float"):
            return self.a(e, 0), P_POST
        if not self.t.modern:
            raise self.unsupported(f"the intrinsic '{e.name}'", e.span)
        if target_base == "float":
            if t.base not in ("int", "uint"):
                return f"{self.gtype(e.type, e.span)}({self.a(e, 0)})", P_POST
            fn = "uintBitsToFloat" if t.base == "uint" else "intBitsToFloat"
            return f"{fn}({self.itype(t)}({self.a(e, 0)}))", P_POST
        if t.is_float:
            fn = "floatBitsToInt" if target_base == "int" else "floatBitsToUint"
            return f"{self.gtype(e.type, e.span)}({fn}({self.a(e, 0)}))", P_POST
        # int <-> uint: the same bits, read as the other type
        return f"{self.gtype(e.type, e.span)}({self.itype(e.type)}({self.itype(t)}({self.a(e, 0)})))", P_POST

    def intrinsic_asfloat(self, e):
        return self._bits(e, "float")

    def intrinsic_asint(self, e):
        return self._bits(e, "int")

    def intrinsic_asuint(self, e):
        return self._bits(e, "uint")

    def intrinsic_noise(self, e):
        raise self.unsupported("the intrinsic 'noise' (GLSL noise() returns 0 on every driver)", e.span)

    # ------------------------------------------------------------------ textures
    def texture(self, e: N.IntrinsicCall) -> str:
        name = e.name
        dim, _, _ = I_TEX[name]
        kind = name[3 + len(dim):] if name.startswith("tex" + dim) else ""
        s = e.args[0]
        st = s.type
        if isinstance(st, SamplerType) and st.kind != "sampler":
            dim = st.dim
        sampler = self.expr(s)
        coord = e.args[1]
        c = self.expr(coord, P_POST)
        n = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3}[dim]
        if len(e.args) == 4 and kind == "":
            kind = "grad"
        if dim == "1D" and not self.t.texture_1d:
            self.note("GLSL ES has no 1D textures: bind each 1D texture as an N x 1 2D texture (v = 0.5)")
            if kind == "grad":
                raise self.unsupported(f"{name}: 1D texture gradients", e.span)
            dim, n = "2D", 2
            if kind in ("", "bias", "lod"):
                x = c if coord.type.size == 1 else f"{c}.x"
                rest = f"{c}.w" if kind else ""
                c = f"vec4({x}, 0.5, 0.0, {rest})" if kind else f"vec2({x}, 0.5)"
                coord = N.Literal(NumericType("float", 0, 4 if kind else 2), coord.span, 0)
            else:  # proj: (x / w, 0.5)
                c = f"vec4({c}.x, 0.5 * {c}.w, 0.0, {c}.w)"
        if dim == "3D" and not self.t.texture_3d:
            raise self.unsupported(f"{name}: 3D textures", e.span)
        swz = "xyzw"[:n]
        xy = c if coord.type.size == n else f"{c}.{swz}"
        frag = self.stage == "pixel"
        if kind == "bias" and not frag:
            raise fail(G_STAGE, f"{name}() is only valid in a pixel shader", e.span)
        if kind == "" and not frag:
            self.note(f"{name}() in a vertex shader samples mip level 0 in GLSL")
        if self.t.modern:
            if kind == "":
                return f"texture({sampler}, {xy})"
            if kind == "lod":
                return f"textureLod({sampler}, {c}.{swz}, {c}.w)"
            if kind == "bias":
                return f"texture({sampler}, {c}.{swz}, {c}.w)"
            if kind == "proj":
                return f"texture({sampler}, {c}.xyz)" if dim == "CUBE" else f"textureProj({sampler}, {c})"
            return f"textureGrad({sampler}, {xy}, {self.a(e, 2)}, {self.a(e, 3)})"
        fn = {"1D": "texture1D", "2D": "texture2D", "3D": "texture3D", "CUBE": "textureCube"}[dim]
        if kind == "":
            return f"{fn}({sampler}, {xy})"
        if kind == "bias":
            return f"{fn}({sampler}, {c}.{swz}, {c}.w)"
        if kind == "proj":
            return f"{fn}({sampler}, {c}.xyz)" if dim == "CUBE" else f"{fn}Proj({sampler}, {c})"
        if frag:  # lod and grad in a fragment shader need ARB_shader_texture_lod (desktop only)
            if self.t.es:
                raise self.unsupported(f"{name}() in a fragment shader (needs GL_EXT_shader_texture_lod)", e.span)
            self.need_ext(LOD_REQUIRE)
            if kind == "lod":
                return f"{fn}Lod({sampler}, {c}.{swz}, {c}.w)"
            return f"{fn}GradARB({sampler}, {xy}, {self.a(e, 2)}, {self.a(e, 3)})"
        if kind == "lod":
            if not self.t.es and LOD_REQUIRE not in self.extensions:
                # GLSL 1.10/1.20 list *Lod for vertex shaders, but glslang wants the extension named; `enable`
                # keeps drivers that build it in from failing
                self.need_ext(LOD_ENABLE)
            return f"{fn}Lod({sampler}, {c}.{swz}, {c}.w)"
        if not self.t.es:  # *GradARB is the extension's own, in vertex shaders as in fragment shaders
            self.extensions = [x for x in self.extensions if x != LOD_ENABLE]
            self.need_ext(LOD_REQUIRE)
            return f"{fn}GradARB({sampler}, {xy}, {self.a(e, 2)}, {self.a(e, 3)})"
        raise self.unsupported(f"{name}() in a vertex shader (GL_EXT_shader_texture_lod is for fragment shaders)",
                               e.span)


def float_lit(v: float):
    if v != v:
        return "(0.0 / 0.0)", P_ATOM
    if v in (float("inf"), float("-inf")):
        return ("(1.0 / 0.0)" if v > 0 else "(-1.0 / 0.0)"), P_ATOM
    s = repr(v)
    if "e" in s:
        mant, exp = s.split("e")
        if "." not in mant:
            mant += ".0"
        s = f"{mant}e{exp}"
    elif "." not in s:
        s += ".0"
    return (s, P_ATOM) if v >= 0 and not s.startswith("-") else (s, P_UNARY)


# --------------------------------------------------------------------------- API
def target_of(name: str) -> Target:
    t = TARGETS.get(str(name))
    if t is None:
        raise fail(G_TARGET, f"unknown GLSL target '{name}' (expected one of {', '.join(TARGETS)})")
    return t


def emit_pass(effect: N.Effect, technique_name: str, pass_name: str, target: str = "330") -> GlslProgram:
    t = target_of(target)
    tech = find_technique(effect, technique_name, G_SELECT)
    return GlslGenerator(effect, tech, find_pass(effect, tech, pass_name, G_SELECT), t).build()


def emit_stages(effect: N.Effect, vs=None, ps=None, target: str = "330", vs_profile: str = "vs_3_0",
                ps_profile: str = "ps_3_0") -> GlslProgram:
    """A plain shader file's entries as one program (`vs`, `ps`: entry names; the missing stage is the
    pass-through one): the pass a technique would have written. Technique name "", pass name "vs.ps"."""
    bindings = {}
    for stage, name, profile in (("vertex", vs, vs_profile), ("pixel", ps, ps_profile)):
        if name is None:
            continue
        fn = effect.function(name)
        if fn is None or fn.body is None:
            names = ", ".join(sorted({f.name for f in effect.functions if f.body is not None})) or "none"
            raise fail(G_SELECT, f"no function '{name}' (functions: {names})", Span(effect.filename, 1, 1))
        err = profile_error(fn, profile)  # a plain file's profile is the caller's (--vs-profile, --ps-profile)
        if err is not None:
            raise err
        bindings[stage] = N.ShaderBinding(stage, profile, fn, [], fn.span)
    if not bindings:
        raise fail(G_SELECT, "no entry given (--vs ENTRY and/or --ps ENTRY)", Span(effect.filename, 1, 1))
    span = next(iter(bindings.values())).span
    p = N.Pass(".".join(x for x in (vs, ps) if x), [], [], span, bindings.get("vertex"), bindings.get("pixel"))
    tech = N.Technique("", [], [p], span)
    return GlslGenerator(effect, tech, p, target_of(target)).build()


def emit_effect(effect: N.Effect, target: str = "330", technique=None, pass_=None, errors=None) -> list:
    """Programs of the selected passes. A pass the target cannot express raises FxError, or, when `errors`
    is a list, adds its diagnostics there and is left out (so one pass does not cost the others)."""
    t = target_of(target)
    techs = effect.techniques
    if technique is not None:
        techs = [find_technique(effect, technique, G_SELECT)]
    out = []
    for tech in techs:
        if pass_ is None:
            passes = tech.passes
        elif technique is not None:
            passes = [find_pass(effect, tech, pass_, G_SELECT)]
        else:  # a pass name across every technique
            passes = [p for p in tech.passes if p.name == pass_]
        for p in passes:
            try:
                out.append(GlslGenerator(effect, tech, p, t).build())
            except FxError as e:
                if errors is None:
                    raise
                seen = {(d.code, d.message, d.span) for d in errors}
                errors.extend(d for d in e.diagnostics if (d.code, d.message, d.span) not in seen)
    if not out and errors:
        raise FxError(errors)
    if not out:
        raise fail(G_SELECT, "no pass selected" + (f" (no pass '{pass_}' in any technique)" if pass_ else ""),
                   Span(effect.filename, 1, 1))
    return out
