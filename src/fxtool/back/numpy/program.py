"""Assembly of the generated NumPy module of one entry point: its layout, the entry wrapper and its bindings.

NumpyGenerator names the module scope, writes every function and the globals, binds the entry's inputs,
uniforms and outputs, and lays out the module around them (`_run` and the `shader` wrapper). Straight-line
HLSL becomes plain NumPy expressions on batch arrays. Control flow that depends on varying values runs under
lane masks (both sides of an `if`; `return`/`discard`/`break` retire lanes; loops run while any lane is
active); control flow on uniform values stays plain Python.
"""
from __future__ import annotations

import re

from ...diagnostics import error
from ...ir.nodes import VarRef
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType
from ...proc.constfold import const_value, constant_locals
from ...proc.interface import array_elements, d3d9_registers, interface
from ...proc.namer import Namer
from ...proc.reach import reach
from ...proc.reads import input_read, read_paths
from ...proc.select import find_entry
from .arguments import key_variants
from .calls import CallWriter
from ...codes import E_ENTRY, E_UNSUPPORTED
from .decls import ModuleDecls, comp_shape, rank
from .exprs import ExprWriter
from .intrinsics import IntrinsicWriter
from .stmts import Frame, StmtWriter
from .varying import VaryingAnalysis, add_computed_globals, discarding_functions, global_writes

# The module's entry point: runs `_run` over the batch in blocks of lanes (runtime.run_blocked).
SHADER_WRAPPER = [
    "def shader(inputs, uniforms=None, textures=None, n=None, quads=False, block=None):",
    "    \"\"\"Run the entry point over a batch: inputs by semantic, uniforms by name, "
    "textures by sampler.",
    "    quads=True: every 4 lanes are a 2x2 pixel quad (x, y), (x+1, y), (x, y+1), (x+1, y+1), which",
    "    gives ddx/ddy/fwidth their screen-space meaning; otherwise they are 0. The lanes run in blocks",
    "    of `block` lanes (default runtime.BLOCK_LANES) so that temporaries stay in cache.\"\"\"",
    "    with np.errstate(all='ignore'):",
    "        return _rt.run_blocked(_run, inputs or {}, uniforms or {}, textures or {}, n, quads,",
    "                               NAN_CHECKS, block)", ""]


class NumpyGenerator(ModuleDecls):
    """Builds the Python module of one entry point: names, uniforms and globals, every function, the entry call."""

    def __init__(self, effect, entry_fn, stage, args, dtype, nan_checks, binding_args=None):
        self.sampler_states: dict = {}  # sampler name -> states in place of the effect's (generate_source)
        self.effect = effect
        self.entry = entry_fn
        self.stage = stage
        self.args = tuple(args)
        self.interface = interface(entry_fn, stage, binding_args or (), require=E_ENTRY)
        self.dtype = dtype
        self.nan_checks = nan_checks
        # a pass's compile arguments are roots too: the globals they read (and those their initializers read)
        # and the functions they call are bound where the entry is, in declaration order
        self.reach = reach(effect, [entry_fn], binding_args or ())
        self.known = constant_locals(self.reach.functions)  # int locals fxc folds into their uses
        self.constant_lines = []  # module-level constants (`const`)
        self.constants = {}  # code -> name
        self.namer = Namer("numpy")  # globals, functions, structs; each function writer has a child scope
        self.sites = {}  # (file, line) -> id
        self.site_list = [None]
        self.discarders = discarding_functions(self.reach.functions)
        self.written_globals = global_writes(self.reach.functions)
        self.varying_globals = set().union(*self.written_globals.values())  # grows as functions are analysed
        add_computed_globals(self.reach.globals, self.varying_globals)
        self.bound_only = self.bound_only_globals(binding_args or ())
        self.sampler_aliases = {}  # id(sampler global) -> the names of the entry's parameters a pass binds it to
        for p, bound in self.interface.uniforms:
            if isinstance(p.type, SamplerType) and isinstance(bound, VarRef) and bound.var.kind == "global":
                self.sampler_aliases.setdefault(id(bound.var), []).append(p.name)
        self.input_names, self.ambiguous_inputs = input_keys(self.interface.inputs)
        self._reads = None  # proc.reads.read_paths of the functions reached, made when an input is bound

    def bound_only_globals(self, binding_args) -> set:
        """ids of the globals only a pass's compile arguments read, each of them as the whole argument (`f(g)`):
        without a value they are an error only where the parameter they bind is not given by its own name."""
        def whole_uniform(a) -> bool:
            return isinstance(a, VarRef) and a.var.kind == "global" and a.var.is_uniform
        direct = [a for a in binding_args if whole_uniform(a)]
        if not direct:
            return set()
        # a static global passed whole reads what its initializer reads (`static float2 offset = 0.5 / size;`)
        others = [a for a in binding_args if not whole_uniform(a)]
        read_elsewhere = {id(g) for g in reach(self.effect, [self.entry], others).globals}
        return {id(a.var) for a in direct if id(a.var) not in read_elsewhere}

    # ------------------------------------------------------------------ names
    def global_name(self, obj, base):
        return self.namer.of(obj, base)

    def const(self, code):
        """A module-level constant array (hoisted so it is built once)."""
        if code not in self.constants:
            name = f"_K{len(self.constants)}"
            self.constants[code] = name
            self.constant_lines.append(f"{name} = {code}")
        return self.constants[code]

    def site(self, span):
        """The id of a source line in NAN_SITES (NaN-check mode)."""
        key = (span.file, span.line)
        if key not in self.sites:
            self.sites[key] = len(self.site_list)
            text = ""
            src = self.effect.files.get(span.file) if isinstance(self.effect.files, dict) else None
            if src is not None:
                lines = src.split("\n")
                if 0 < span.line <= len(lines):
                    text = lines[span.line - 1].strip()
            self.site_list.append((span.file, span.line, text))
        return self.sites[key]

    # ------------------------------------------------------------------ module
    def generate(self) -> str:
        ind = "    "
        self.name_module_scope()
        body = self.function_lines(ind)  # first: a global's initializer may call any function
        globals_writer = NumpyFunctionWriter(self, None, False)
        body += self.global_lines(globals_writer, ind)
        body += self.entry_uniform_lines(globals_writer, ind)
        body += self.entry_call(ind)
        out = self.module_header() + self.struct_class_lines() + self.constant_lines
        out += ["", f"NAN_SITES = {self.site_list!r}  # id -> (file, line, source text)"]
        checks = []  # argument checks, only where the entry has something to check
        if self.ambiguous_inputs:
            out.append(f"AMBIGUOUS_INPUTS = {self.ambiguous_inputs!r}  # key -> the inputs it names")
            checks.append(f"{ind}_rt.check_inputs(_I, AMBIGUOUS_INPUTS)")
        samplers = self.sampler_names()
        if samplers:
            out.append(f"SAMPLER_NAMES = {samplers!r}  # names that belong in textures, not uniforms")
            checks.append(f"{ind}_rt.check_uniforms(_U, SAMPLER_NAMES)")
        out += ["", "", "def _run(_I, _U, _T, _n, _st):"] + checks
        out += body
        out += ["", ""] + SHADER_WRAPPER
        return "\n".join(out)

    def name_module_scope(self):
        """Names of globals and functions first: they are visible in every function."""
        for g in self.reach.globals:
            self.global_name(g, g.name)
        for f in self.reach.functions:
            self.global_name(f, f.name)
        for p in self.entry.params:
            if "uniform" in p.storage:
                self.global_name(p, p.name)
        for st in self.reach.structs:
            self.struct_name(st)

    def sampler_names(self) -> dict:
        """Name -> 'sampler' / 'texture' for the samplers and textures the entry reaches and its sampler
        parameters."""
        out = {}
        for g in self.reach.globals:
            if isinstance(g.type, SamplerType):
                out[g.name] = "sampler"
                if g.texture is not None:
                    out.setdefault(g.texture.name, "texture")
            elif isinstance(g.type, TextureType):
                out[g.name] = "texture"
            elif isinstance(g.type, ArrayType) and isinstance(g.type.elem, SamplerType):
                out.update({g.name: "sampler"} | {f"{g.name}[{k}]": "sampler" for k in range(g.type.size)})
        for p, _ in self.interface.uniforms:
            if isinstance(p.type, SamplerType):
                out[p.name] = "sampler"
        return out

    def function_lines(self, ind):
        """Every function the entry reaches, as a nested `def` of `_run` (they read globals only when called)."""
        lines = []
        for f in self.reach.functions:
            if f.body is None:
                raise error(E_UNSUPPORTED, f"function '{f.name}' is declared but never defined", f.span)
            lines.extend(NumpyFunctionWriter(self, f, f is self.entry).generate_function(ind))
        return lines

    def module_header(self):
        """The module's docstring, imports and flags."""
        shown = re.sub(r"[^A-Za-z0-9_./:+\- ]", "?", str(self.effect.filename))  # never let input text shape code
        return [f'"""Generated by fxtool from {shown}: entry point {self.entry.name} ({self.stage} shader), '
                f'{self.dtype}{", NaN checks" if self.nan_checks else ""}."""',
                "import numpy as np", "", "from fxtool.back.numpy import runtime as _rt", "",
                f"_dt = np.{self.dtype}", f"NAN_CHECKS = {self.nan_checks}",
                f"CAN_DISCARD = {id(self.entry) in self.discarders}", ""]

    # ------------------------------------------------------------------ the entry's interface
    def entry_uniform_lines(self, writer, ind):
        """Entry uniform parameters: compile-time args, then the uniforms dict, then defaults."""
        lines = []
        for i, (p, bound) in enumerate(self.interface.uniforms):
            name = self.namer.names[id(p)]
            d = self.uniform_desc(p.type)
            if i < len(self.args):
                lines.append(f"{ind}{name} = _rt.convert_uniform({self.args[i]!r}, {d}, {p.name!r})")
                continue
            if bound is not None:
                given = f"_rt.uniform(_U, {p.name!r}, {d}) if {p.name!r} in _U else "  # its own name first
                if isinstance(p.type, SamplerType):
                    given = ""  # a sampler's texture is looked up by the parameter's name too (sampler_aliases)
                cv = const_value(bound)
                if cv is not None:
                    lines.append(f"{ind}{name} = {given}_rt.convert_uniform({cv!r}, {d}, {p.name!r})")
                    continue
                code = writer.expr_value(bound)
                writer.flush_into(lines, ind)
                if isinstance(bound, VarRef) and id(bound.var) in self.bound_only:
                    g = self.namer.names[id(bound.var)]
                    code = f"{code} if _rt.bound_given({g}, {p.name!r}, {(p.name, bound.var.name)!r}) else None"
                lines.append(f"{ind}{name} = {given}{code}")
                continue
            if isinstance(p.type, SamplerType):  # no pass binds it: the texture given for the parameter's name
                lines.append(f"{ind}{name} = {self.sampler_binding(p)}")
                continue
            default = (f"_rt.convert_static({writer.expr_value(p.init)}, {d}, {p.name!r})" if p.init is not None
                       else f"_rt.missing_uniform({p.name!r}, {self.uniform_about(p)!r})")
            lines.append(f"{ind}{name} = _rt.uniform(_U, {p.name!r}, {d}) if {p.name!r} in _U else {default}")
        return lines

    def entry_call(self, ind):
        """The call of the entry: bind inputs, call, collect outputs by semantic."""
        entry = self.entry
        lines = []
        args = []
        inputs = list(self.interface.inputs)
        k = 1  # out/inout values follow the return value in the returned tuple
        returned = {}  # id(param) -> code of its value after the call
        has_outs = any(p.direction != "in" for p in entry.params)
        for p in entry.params:
            if "uniform" in p.storage:
                args.append(self.namer.names[id(p)])
                continue
            args.append(self.bind(p.type, inputs) if p.direction in ("in", "inout") else self.zero(p.type))
            if p.direction in ("out", "inout"):
                returned[id(p)] = f"_r[{k}]"
                k += 1
        fname = self.namer.names[id(entry)]
        lines.append(f"{ind}_r = {fname}({', '.join(args)})")
        lines.append(f"{ind}_out = {{")
        outs = self.interface.outputs
        for s in [s for s in outs if s.param is None] + [s for s in outs if s.param is not None]:
            t = s.type
            array = isinstance(t, ArrayType) and isinstance(t.elem, NumericType) and not t.elem.is_matrix and t.size
            if not isinstance(t, NumericType) and not array:
                raise error(E_UNSUPPORTED, f"entry output '{s.path}' of type '{s.type}' is not supported", s.span)
            code = returned[id(s.param)] if s.param is not None else "_r[0]" if has_outs else "_r"
            code += "".join(f".{self.namer.member(f.name)}" for f in s.fields)
            if array:  # an element per semantic, consecutive (`float2 uv[8] : TEXCOORD0`: TEXCOORD0..7), as D3D9
                for k, e in enumerate(array_elements(s, self.effect.pack_matrix)):
                    lines.append(f"{ind}    {e.semantic!r}: _rt.full({code}[{k}], _n, {rank(t.elem)}),")
                continue
            lines.append(f"{ind}    {s.semantic!r}: _rt.full({code}, _n, {rank(s.type)}),")
        lines.append(f"{ind}}}")
        if id(entry) in self.discarders:
            lines.append(f"{ind}_out['discarded'] = _st.discarded")
        if self.nan_checks:
            lines.append(f"{ind}_out['nan_line'] = _st.nan_line")
        lines.append(f"{ind}return _out")
        return lines

    def bind(self, t, slots):
        """The value of an input parameter (or field) of type `t`, from its interface slots (consumed in order)."""
        if isinstance(t, StructType):
            return f"{self.struct_name(t)}({', '.join(self.bind(f.type, slots) for f in t.fields)})"
        s = slots.pop(0)
        if isinstance(t, ArrayType) and isinstance(t.elem, NumericType) and t.size and s.sem is not None:
            # an element per D3D9 register (a matrix: its registers), semantics consecutive: a list, as arrays are
            elements = array_elements(s, self.effect.pack_matrix)
            return f"[{', '.join(self.bind(t.elem, [e]) for e in elements)}]"
        if not isinstance(t, NumericType):
            raise error(E_UNSUPPORTED, f"entry input '{s.path}' of type '{t}' is not supported by the "
                                       "NumPy backend", s.span)
        names = self.input_names.get(id(s), ())  # an array's element slots are keyed by semantic only
        what = f"{s.path} ({t})"
        if t.is_matrix and s.sem is not None:  # D3D9 feeds a matrix in registers: SEMn.. as the GLSL attributes
            regs = d3d9_registers([s], self.effect.pack_matrix, matrices=True)
            return (f"_rt.bind_matrix_input(_I, {[r.semantic for r in regs]!r}, {comp_shape(t)!r}, "
                    f"{regs[0].part.packing!r}, {self.np_dtype(t.base)}, names={names!r}, what={what!r})")
        # a D3D9 pixel shader cannot read POSITION, and an input the code never reads is not in the shader's
        # input declaration: either may be left out
        opt = ", optional=True" if self.stage == "pixel" and s.name == "POSITION" or not self.read(s) else ""
        return (f"_rt.bind_input(_I, {s.semantic!r}, {comp_shape(t)!r}, {rank(t)}, {self.np_dtype(t.base)}{opt}, "
                f"names={names!r}, what={what!r})")

    def read(self, s) -> bool:
        """Whether the entry's code reads input slot `s` (proc.reads.input_read)."""
        if self._reads is None:
            self._reads = read_paths(self.reach.functions)
        return input_read(s, self._reads)


class NumpyFunctionWriter(StmtWriter, ExprWriter, CallWriter, IntrinsicWriter):
    """Writes one function (or the global initializers) as Python: a method per model node kind, found by name
    (`stmt_<Node>`, `expr_<Node>`, `intrinsic_<name>`) in the mixins of stmts, exprs, calls and intrinsics."""

    def __init__(self, gen: NumpyGenerator, fn, is_entry):
        self.gen = gen
        self.fn = fn
        self.is_entry = is_entry
        self.lines = []
        self.depth = 0
        self.tmp_count = 0
        self.namer = gen.namer.scope()  # the function's locals
        self.frames = [Frame("function")]
        self.conds = []  # condition mask parts of enclosing varying ifs (since the innermost frame)
        self.mask = None
        self.uses_live = False
        self.uses_ret = False
        self.masked_callee = fn is not None and not is_entry and id(fn) in gen.discarders
        self.analysis = (VaryingAnalysis(fn, is_entry, self.masked_callee, gen.varying_globals) if fn is not None
                         else None)
        self.out_params = [p for p in fn.params if p.direction != "in"] if fn is not None else []
        self.final_return = None

    def emit(self, line):
        self.lines.append("    " * self.depth + line)

    def flush_into(self, body, ind):
        """Move the lines emitted so far (the statements an expression needed first) to `body`."""
        for ln in self.lines:
            body.append(ind + ln)
        self.lines = []

    def new_tmp(self, prefix="_t"):
        self.tmp_count += 1
        return f"{prefix}{self.tmp_count}"

    def name_of(self, v):
        return self.namer.of(v, v.name)

    def varying(self, e):
        if self.analysis is None:
            return False
        return self.analysis.varying(e)


def input_keys(slots):
    """(id(slot) -> the names a caller may give it by besides its semantic: its dotted path and its parameter or
    field name; key -> what it names, for the keys that name different inputs, as a semantic and as a name or
    as two names)."""
    named, sems = {}, {}
    for s in slots:
        leaf = s.fields[-1].name if s.fields else s.param.name if s.param is not None else None
        for k in dict.fromkeys((s.path, leaf)):
            if k:
                named.setdefault(k, []).append(s)
        if s.semantic:
            for k in key_variants(s.semantic):
                sems.setdefault(k, []).append(s)
    ambiguous = {}
    for k, owners in named.items():
        others = [o for o in sems.get(k, []) if all(o is not x for x in owners)]
        if len(owners) > 1 or others:
            ambiguous[k] = "; ".join([f"the input named {o.path} ({o.semantic})" for o in owners] +
                                     [f"the input with semantic {o.semantic} ({o.path})" for o in others])
    names = {id(s): tuple(k for k in dict.fromkeys((s.path, s.fields[-1].name if s.fields else s.path))
                          if k not in ambiguous and k != s.semantic) for s in slots}
    return names, ambiguous


# --------------------------------------------------------------------------- API
def infer_stage(effect, fn) -> str:
    """'pixel' or 'vertex': from the techniques that bind the function, else from its output semantics."""
    for t in effect.techniques:
        for p in t.passes:
            if p.pixel_shader is not None and p.pixel_shader.function is fn:
                return "pixel"
            if p.vertex_shader is not None and p.vertex_shader.function is fn:
                return "vertex"
    sem = fn.return_semantic
    if sem is not None and sem.name in ("COLOR", "DEPTH"):
        return "pixel"
    return "vertex"


def generate_source(effect, entry, args=(), dtype="float32", nan_checks=False, stage=None, binding=None,
                    sampler_states=None) -> str:
    """The generated Python module text for an entry point; `sampler_states` (sampler name -> {state: value})
    replaces the states the effect gives those samplers (an application's SetSamplerState)."""
    fn = find_entry(effect, entry, E_ENTRY)
    if dtype not in ("float32", "float64"):
        raise ValueError(f"dtype must be 'float32' or 'float64', not {dtype!r}")
    stage = stage or infer_stage(effect, fn)
    gen = NumpyGenerator(effect, fn, stage, args, dtype, nan_checks, binding.args if binding is not None else None)
    gen.sampler_states = dict(sampler_states or {})
    return gen.generate()
