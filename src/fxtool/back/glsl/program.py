"""GLSL program assembly: GlslGenerator and the reflection, the stage interface and `main`, layout, entry points.

One technique pass becomes a vertex + fragment program: the stage interface (attributes, varyings, outputs,
the `main` wrapper), each stage's module layout, the reflection, and the backend's entry points (emit_*).

Matrix convention (docs/design.md): an HLSL `floatRxC` becomes a GLSL `matRxC` holding the transpose, so GLSL column i
is HLSL row i; then `mul(v, M)` is `M * v`, `mul(M, v)` is `v * M`, `M[i]` and constructors keep their order.

Integers (docs/language.md): SM 2/3 has none, an HLSL `int`/`uint` lives in a float register. The generator emits
them as GLSL `float`/`vecN` holding whole numbers, so division, modulo, values above 2^24 and overflow behave as
D3D9 computes them (and as the NumPy backend does); a conversion to int is `trunc`, an index is `int(...)`.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ...diagnostics import FxError, Span, UNKNOWN_SPAN, error
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType
from ...proc.constfold import constant_locals, static_value
from ...proc.interface import Slot, d3d9_registers, of_binding
from ...proc.namer import Namer, identifiers
from ...proc.profiles import profile_error
from ...proc.reach import binding_reach
from ...proc.select import find_pass, find_technique
from .calls import CallsMixin, name_colliding_overloads
from ...codes import G_SELECT, G_SEMANTIC, G_TARGET, G_UNSUPPORTED
from .decls import (DeclsMixin, has_array, is_preshader, matrix_upload, sampler_units, split_sampler_arrays,
                    uniform_columns)
from .effect import (check_pass, choices_and_fixed_function, fixed_uniforms, json_value, pass_states,
                     sampler_states)
from .exprs import ExprsMixin
from .intrinsics import IntrinsicsMixin
from .stmts import StmtsMixin
from .targets import TARGETS, Target

MATRIX_CONVENTION = ("An HLSL floatRxC is a GLSL matRxC (R columns of C rows) holding the transpose: GLSL column i "
                     "is HLSL row i. Upload a matrix as the HLSL rows in order (row 0 first, the HLSL value's "
                     "row-major components) with transpose = GL_FALSE. row_major, column_major and "
                     "#pragma pack_matrix change only D3D register packing and do not change this upload.")
NON_SQUARE_CONVENTION = (
    "Targets without non-square matrices (110, 100es) keep a uniform floatRxC (R != C, or an array of them) as an "
    "array of C vecR per matrix: element C*k + j is column j of matrix k (M[0][j] .. M[R-1][j]), the layout of "
    "D3D9's default column_major packing, so a float4x3 takes 3 vec4 (D3D9 takes 3 constant registers). Upload "
    "each matrix transposed (its columns in order, R floats each) with glUniform{R}fv. Inside the shaders a "
    "non-square value is a padded matN (N = max(R, C)) holding the transpose in its top-left corner; a "
    "non-square member of a uniform struct is such a matN: upload the HLSL rows padded with zeros to N, then N - R "
    "zero rows.")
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
def stage_interface(binding: N.ShaderBinding, pack_matrix: str = "column_major"):
    """The entry's interface; every slot needs a semantic and a scalar or vector type. An array of vectors
    (`float2 uv[5] : TEXCOORD1`) takes one slot per element with consecutive semantics, as in D3D9, and so does
    each register of a matrix input or vertex output (`float4x4 m : BLENDWEIGHT`: BLENDWEIGHT0..3)."""
    iface = of_binding(binding, require=G_SEMANTIC)
    iface.inputs[:] = d3d9_registers(iface.inputs, pack_matrix, matrices=True)
    iface.outputs[:] = d3d9_registers(iface.outputs, pack_matrix, matrices=binding.stage == "vertex")
    pixel_outputs = {id(s) for s in iface.outputs} if binding.stage == "pixel" else set()
    for s in iface.inputs + iface.outputs:
        if isinstance(s.type, NumericType) and not s.type.is_matrix:
            continue
        base = getattr(s.type, "elem", s.type)
        if id(s) in pixel_outputs and isinstance(base, NumericType) and base.is_matrix:
            # the HLSL reference documents pixel shader outputs as COLOR[n] (a float4 per render target) and DEPTH
            raise error(G_UNSUPPORTED, f"{s.what}: a '{s.type}' pixel shader output: D3D9's are a float4 COLOR[n] "
                        "per render target and a float DEPTH (write one COLORn per row)", s.span)
        raise error(G_UNSUPPORTED, f"{s.what}: a '{s.type}' shader input/output is not supported (use vectors)",
                    s.span)
    return iface


def matrix_register(s: Slot) -> dict:
    """What the reflection says of an attribute that is one register of a matrix input (nothing otherwise)."""
    if s.part is None:
        return {}
    held = "row" if s.part.packing == "row_major" else "column"
    element = {} if s.part.element is None else {"element": s.part.element}
    return {"matrix": {"input": s.path, **element, "hlsl_type": str(s.part.matrix), "packing": s.part.packing,
                       "register": s.part.index, "holds": f"{held} {s.part.index} of the HLSL matrix"
                       + ("" if s.part.element is None else f" {s.path}[{s.part.element}]")}}


# --------------------------------------------------------------------------- the program builder
class GlslGenerator:
    """Builds the GLSL program of one pass: interface, names, sampler units, both stages and the reflection.
    `fixed_uniforms` (name -> value): values folded into `effect` that the application no longer uploads, listed
    as such in the reflection."""

    def __init__(self, effect: N.Effect, technique: N.Technique, pass_: N.Pass, target: Target,
                 fixed_uniforms: dict | None = None):
        self.effect = effect
        self.technique = technique
        self.pass_ = pass_
        self.target = target
        self.fixed_uniforms = fixed_uniforms or {}
        self.namer = Namer("glsl", identifiers(effect))
        self.vs = pass_.vertex_shader
        self.ps = pass_.pixel_shader
        check_pass(technique, pass_)
        self.vs_iface = stage_interface(self.vs, effect.pack_matrix) if self.vs else None
        self.ps_iface = stage_interface(self.ps, effect.pack_matrix) if self.ps else None
        self.vs_in, self.vs_out = (self.vs_iface.inputs, self.vs_iface.outputs) if self.vs else ([], [])
        self.ps_in, self.ps_out = (self.ps_iface.inputs, self.ps_iface.outputs) if self.ps else ([], [])
        self.reach_vs = binding_reach(effect, self.vs) if self.vs else None
        self.reach_ps = binding_reach(effect, self.ps) if self.ps else None
        used = set()
        for r in (self.reach_vs, self.reach_ps):
            if r:
                used.update(id(g) for g in r.globals)
        self.used_globals = used
        self.known = constant_locals(effect.functions)  # int locals fxc folds into their uses
        # Non-square uniform matrices on targets without matCxR: id(global) -> (rows, cols, array size or None)
        self.columns = uniform_columns(effect, used, target)
        functions = [f for r in (self.reach_vs, self.reach_ps) if r for f in r.functions]
        self.units = sampler_units(effect, used, functions)
        self.split_samplers = split_sampler_arrays(effect, self.units, functions, self.namer)
        self._check_duplicates()
        name_colliding_overloads(effect, self.namer)
        # Varyings: VS outputs the PS reads (POSITION and PSIZE go to built-ins).
        ps_reads = {s.semantic for s in self.ps_in}
        self.varyings = [s for s in self.vs_out if s.name not in ("POSITION", "PSIZE") and
                         (s.semantic in ps_reads if self.ps else s.name == "COLOR")]
        self.notes: list = []

    def _check_duplicates(self):
        for slots, what in ((self.vs_in, "vertex shader input"), (self.vs_out, "vertex shader output"),
                            (self.ps_in, "pixel shader input"), (self.ps_out, "pixel shader output")):
            seen = {}
            for s in slots:
                if s.semantic in seen and "output" in what:
                    raise error(G_SEMANTIC, f"{what} semantic {s.semantic} is written twice", s.span)
                seen[s.semantic] = s

    def build(self) -> GlslProgram:
        vs_writer = GlslStageWriter(self, "vertex")
        ps_writer = GlslStageWriter(self, "pixel")
        vertex = vs_writer.program()
        fragment = ps_writer.program()
        return GlslProgram(self.technique.name, self.pass_.name, self.target.name, vertex, fragment,
                           self.reflection(vs_writer, ps_writer))

    # ------------------------------------------------------------------ reflection
    def struct_fields(self, t: StructType, writer: "GlslStageWriter") -> list:
        """A struct uniform's fields as the application sets them (`glsl_name` after the uniform's name and a
        dot): HLSL and GLSL types, nested structs' own fields."""
        out = []
        for f in t.fields:
            base = f.type
            while isinstance(base, ArrayType):
                base = base.elem
            field = {"name": f.name, "glsl_name": self.namer.of(f, f.name), "hlsl_type": str(f.type),
                     "type": writer.type_decl(f.type, f.span or t.span, check=False)}
            if isinstance(base, StructType):
                field["fields"] = self.struct_fields(base, writer)
            out.append(field)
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
                "annotations": {a.name: json_value(a.value) for a in g.annotations},
                "default": json_value(_shaped(g.type, static_value(g.init))), "used": used,
                "upload": used and not computed,
                "register": g.register,
            }
            if isinstance(base, NumericType) and base.is_matrix:
                entry.update(matrix_upload(g, base, self.columns, self.effect.pack_matrix))
            if isinstance(base, StructType):
                entry["fields"] = self.struct_fields(base, vs_writer)
            if computed:
                reads = sorted({n.var.name for n in N.walk(g.init) if isinstance(n, N.VarRef)
                                and n.var.kind == "global"})
                entry["computed_from"] = reads
                entry["note"] = ("preshader initializer: computed in the shader from " + ", ".join(reads)
                                 + "; not a GLSL uniform, the application does not upload it")
            uniforms.append(entry)
        samplers = []
        for g in self.effect.globals:
            if id(g) not in self.units:
                continue
            glsl_name = self.namer.of(g, g.name)
            # a sampler array: one entry per element bound, `samB[1]` (HLSL and GLSL), as D3D9's `name[k]`
            split = self.split_samplers.get(id(g))  # or a uniform per element (split_sampler_arrays)
            names = [(g.name, glsl_name)] if isinstance(g.type, SamplerType) else \
                [(f"{g.name}[{k}]", split[k] if split else f"{glsl_name}[{k}]") for k in range(len(self.units[id(g)]))]
            for k, ((name, element_glsl_name), unit) in enumerate(zip(names, self.units[id(g)])):
                samplers.append({"name": name, "glsl_name": element_glsl_name,
                                 "type": vs_writer.sampler_type(g, k if split else None), "unit": unit,
                                 "texture": g.texture.name if g.texture is not None else None,
                                 "states": sampler_states(g)})
        attributes = [{"semantic": s.semantic, "name": vs_writer.attr_name(s),
                       "type": vs_writer.gtype(vs_writer.attr_type(s), s.span),
                       "hlsl_type": str(s.type), "location": i, **matrix_register(s)}
                      for i, s in enumerate(vs_writer.attributes)]
        varyings = [{"semantic": s.semantic, "name": "v_" + s.semantic, "type": vs_writer.gtype(s.type, s.span),
                     "hlsl_type": str(s.type)} for s in self.varyings]
        outputs = []
        for s in ps_writer.outputs:
            if s.name == "COLOR":
                outputs.append({"semantic": s.semantic, "name": ps_writer.color_target(s.index), "location": s.index})
            else:
                outputs.append({"semantic": s.semantic, "name": "gl_FragDepth", "location": None})
        return {
            "target": t.name, "version": t.directive, "technique": self.technique.name, "pass": self.pass_.name,
            "vertex_entry": self.vs.function.name if self.vs else None,
            "pixel_entry": self.ps.function.name if self.ps else None,
            "attributes": attributes, "uniforms": uniforms, "varyings": varyings, "outputs": outputs,
            "samplers": samplers, "states": pass_states(self.pass_),
            "renamed": dict(sorted(self.namer.renamed.items())),
            "matrix_convention": MATRIX_CONVENTION + ("" if t.non_square else " " + NON_SQUARE_CONVENTION),
            "vpos_convention": VPOS_CONVENTION,
            "depth_convention": DEPTH_CONVENTION,
            "attribute_binding": ("layout(location) in the shader" if t.layout_locations else
                                  "bind each attribute name to its location with glBindAttribLocation before linking"),
            "sampler_binding": "set each sampler uniform to its unit",
            "notes": vs_writer.notes + ps_writer.notes,
            **choices_and_fixed_function(self.pass_),
            **({"fixed_uniforms": self.fixed_uniforms} if self.fixed_uniforms else {}),
        }


# --------------------------------------------------------------------------- one stage
class GlslStageWriter(DeclsMixin, StmtsMixin, ExprsMixin, CallsMixin, IntrinsicsMixin):
    """Writes one stage (vertex or fragment) as GLSL source: a method per model node kind (`stmt_<Node>`,
    `expr_<Node>`, `intrinsic_<name>`, from the mixin of each construct), the stage interface here."""

    def __init__(self, gen: GlslGenerator, stage: str):
        self.gen = gen
        self.target = gen.target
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
        self.bound_args: dict = {}  # id(param) -> expr read in its place (the entry's sampler params)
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
        return error(G_UNSUPPORTED, f"{what} cannot be expressed in GLSL {self.target.name}", span)

    def need_ext(self, line: str):
        if line not in self.extensions:
            self.extensions.append(line)

    def helper(self, key: str, text: str):
        if key not in self.helpers:
            self.helpers[key] = text

    def emit(self, line: str = ""):
        self.lines.append(("    " * self.indent + line) if line else "")

    # ------------------------------------------------------------------ module layout
    def program(self) -> str:
        if self.binding is None:
            body = self.default_stage()
        else:
            body = self.stage_body()
        head = [self.target.directive]
        head += self.extensions
        if self.target.es:
            if self.stage == "pixel" and self.target.version < 300:
                # samplers default to lowp in ES 1.00 fragment shaders, and Mesa then returns texels at
                # reduced precision: highp where the stage has it, as D3D9 samples float textures
                head += ["#ifdef GL_FRAGMENT_PRECISION_HIGH", "precision highp float;", "precision highp sampler2D;",
                         "precision highp samplerCube;", "#else", "precision mediump float;", "#endif"]
            else:
                head += ["precision highp float;", "precision highp int;"]
            if self.target.version >= 300 and any("sampler3D" in ln for ln in body):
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
        decls, init_in_main = self.declarations(r)
        # Interface declarations.
        decls += self.interface_decls()
        # Functions, callees first; the entry is specialized (uniform params become constants).
        # The entry goes last: a function called only by a compile argument (`ps(scale())`) is reached after it.
        funcs: list = []
        for f in [f for f in r.functions if f is not fn] + [fn]:
            funcs += self.function(f, is_entry=f is fn)
        main = self.main_wrapper(init_in_main)
        return decls + [""] + funcs + main

    # ------------------------------------------------------------------ interface
    def attr_name(self, s: Slot) -> str:
        return "a_" + s.semantic

    def attr_type(self, s: Slot) -> NumericType:
        return s.type.with_base("float")  # D3D9 vertex data arrives as floats

    def color_target(self, index: int) -> str:
        if self.target.layout_locations:
            return f"o_COLOR{index}"
        return "gl_FragColor" if index == 0 and len([s for s in self.outputs if s.name == "COLOR"]) == 1 \
            else f"gl_FragData[{index}]"

    def varying_qual(self, direction: str, s: Slot) -> str:
        interp = ""
        if s.type.base == "bool" and not self.target.modern:
            raise self.unsupported(f"the bool varying {s.semantic}", s.span)
        if s.type.base in ("int", "uint", "bool") and self.target.modern:
            interp = "flat "  # D3D9 interpolates the float, but a constant must arrive unchanged
        if self.target.modern:
            return interp + direction
        return "varying"

    def interface_decls(self) -> list:
        out = []
        if self.stage == "vertex":
            for i, s in enumerate(self.attributes):
                ty = self.gtype(self.attr_type(s), s.span)
                if self.target.layout_locations:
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
                    if s.index > 0 and not self.target.mrt:
                        raise self.unsupported(f"the pixel shader output {s.semantic} (multiple render targets)",
                                               s.span)
                    if s.index > 3:
                        raise error(G_SEMANTIC, f"{s.semantic}: DX9 has COLOR0..COLOR3 only", s.span)
                    if self.target.layout_locations:
                        out.append(f"layout(location = {s.index}) out vec4 o_COLOR{s.index};")
                elif s.name == "DEPTH":
                    if not self.target.frag_depth:
                        raise self.unsupported("the pixel shader output DEPTH (gl_FragDepth)", s.span)
                else:
                    raise error(G_SEMANTIC, f"pixel shader output semantic {s.semantic} is not COLORn or DEPTH",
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

    def main_wrapper(self, init_in_main) -> list:
        fn = self.binding.function
        lines = ["void main()", "{"]
        self.lines = []
        self.indent = 1
        for g, name, init in init_in_main:
            self.assign_init(name, init, g.type, g.span)
        lines += self.lines
        iface = self.gen.vs_iface if self.stage == "vertex" else self.gen.ps_iface
        args, post = [], []
        in_slots, out_slots = list(iface.inputs), list(iface.outputs)
        for i, p in enumerate(fn.params):
            if "uniform" in p.storage:
                continue
            if p.direction == "in" and not self.target.array_constructors and has_array(p.type):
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
            target = "o_COLOR0" if self.target.layout_locations else "gl_FragColor"
            if self.target.layout_locations:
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


# --------------------------------------------------------------------------- API
def target_of(name: str) -> Target:
    t = TARGETS.get(str(name))
    if t is None:
        raise error(G_TARGET, f"unknown GLSL target '{name}' (expected one of {', '.join(TARGETS)})")
    return t


def emit_pass(effect: N.Effect, technique_name: str, pass_name: str, target: str = "330", fixed=None,
              unspecialised=None) -> GlslProgram:
    """The program of one pass. `fixed` (name -> value): the uniforms folded into `effect` (proc.select.set_values,
    proc.specialize.specialize); the reflection lists those the pass reads as `fixed_uniforms`, read in
    `unspecialised`, the effect before folding (back/glsl/effect.py, fixed_uniforms)."""
    t = target_of(target)
    tech = find_technique(effect, technique_name, G_SELECT)
    p = find_pass(effect, tech, pass_name, G_SELECT)
    return GlslGenerator(effect, tech, p, t, fixed_uniforms(effect, tech, p, fixed, unspecialised)).build()


def emit_stages(effect: N.Effect, vs=None, ps=None, target: str = "330", vs_profile: str = "vs_3_0",
                ps_profile: str = "ps_3_0", fixed=None) -> GlslProgram:
    """A plain shader file's entries as one program (`vs`, `ps`: entry names; the missing stage is the
    pass-through one): the pass a technique would have written. Technique name "", pass name "vs.ps".
    `fixed` (name -> value): the uniforms folded into `effect`, every one listed as `fixed_uniforms`."""
    bindings = {}
    for stage, name, profile in (("vertex", vs, vs_profile), ("pixel", ps, ps_profile)):
        if name is None:
            continue
        fn = effect.function(name)
        if fn is None or fn.body is None:
            names = ", ".join(sorted({f.name for f in effect.functions if f.body is not None})) or "none"
            raise error(G_SELECT, f"no function '{name}' (functions: {names})", Span(effect.filename, 1, 1))
        err = profile_error(fn, profile)  # a plain file's profile is the caller's (--vs-profile, --ps-profile)
        if err is not None:
            raise err
        bindings[stage] = N.ShaderBinding(stage, profile, fn, [], fn.span)
    if not bindings:
        raise error(G_SELECT, "no entry given (--vs ENTRY and/or --ps ENTRY)", Span(effect.filename, 1, 1))
    span = next(iter(bindings.values())).span
    p = N.Pass(".".join(x for x in (vs, ps) if x), [], [], span, bindings.get("vertex"), bindings.get("pixel"))
    tech = N.Technique("", [], [p], span)
    return GlslGenerator(effect, tech, p, target_of(target), dict(fixed) if fixed else None).build()


def emit_effect(effect: N.Effect, target: str = "330", technique=None, pass_=None, errors=None, fixed=None,
                unspecialised=None) -> list:
    """Programs of the selected passes. A pass the target cannot express raises FxError, or, when `errors`
    is a list, adds its diagnostics there and is left out (so one pass does not cost the others). `fixed`,
    `unspecialised`: as emit_pass's, for each pass."""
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
                out.append(GlslGenerator(effect, tech, p, t, fixed_uniforms(effect, tech, p, fixed,
                                                                           unspecialised)).build())
            except FxError as e:
                if errors is None:
                    raise
                seen = {(d.code, d.message, d.span) for d in errors}
                errors.extend(d for d in e.diagnostics if (d.code, d.message, d.span) not in seen)
    if not out and errors:
        raise FxError(errors)
    if not out:
        raise error(G_SELECT, "no pass selected" + (f" (no pass '{pass_}' in any technique)" if pass_ else ""),
                   Span(effect.filename, 1, 1))
    return out


def _shaped(t, value):
    """A uniform's folded default as the application sets it: a struct's as {field: value} (a list of them for an
    array; a matrix field as its rows), what run/mesa.upload_uniforms takes; other types' as folded (flat)."""
    base = t
    while isinstance(base, ArrayType):
        base = base.elem
    if not isinstance(value, tuple) or not isinstance(base, StructType):
        return value
    it = iter(value)

    def build(t):
        if isinstance(t, ArrayType):
            return [build(t.elem) for _ in range(max(t.size, 1))]
        if isinstance(t, StructType):
            return {f.name: build(f.type) for f in t.fields}
        vals = [next(it) for _ in range(t.components)]
        if t.is_matrix:
            return [vals[r * t.cols:(r + 1) * t.cols] for r in range(t.rows)]
        return vals[0] if t.is_scalar else vals
    try:
        return build(t)
    except StopIteration:  # fewer components than the type has: not a default to upload
        return None
