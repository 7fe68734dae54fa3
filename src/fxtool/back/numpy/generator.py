"""NumPy generator: turns one entry point of the typed effect model into a readable Python/NumPy module.

Straight-line HLSL becomes plain NumPy expressions on batch arrays. Control flow that depends on varying
values runs under lane masks (both sides of an `if`; `return`/`discard`/`break` retire lanes; loops run
while any lane is active); control flow on uniform values stays plain Python.
"""
from __future__ import annotations

import re

from ...diagnostics import error
from ...proc.constfold import const_value, static_value
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType
from ...ir.intrinsics import TEXTURE_FUNCS
from ...proc.interface import interface
from ...proc.namer import Namer
from ...proc.reach import reach, sampler_dim
from ...proc.select import find_entry
from . import intrinsics as I


# Diagnostic codes of the NumPy backend (docs/diagnostics.md).
E_UNSUPPORTED = "E0501"  # a construct the backend does not support
E_ENTRY = "E0502"  # no entry, technique or pass to compile; an entry input or output without a semantic


def rank(t) -> int:
    if isinstance(t, NumericType):
        return 2 if t.is_matrix else 1 if t.is_vector else 0
    return 0


def comp_shape(t) -> tuple:
    if t.is_matrix:
        return (t.rows, t.cols)
    if t.is_vector:
        return (t.cols,)
    return ()


def _root(e):
    while isinstance(e, (N.Swizzle, N.MatrixSwizzle, N.Member, N.Index)):
        e = e.base
    return e.var if isinstance(e, N.VarRef) else None


def _is_atomic(s: str) -> bool:
    if s.startswith(("-", "~")):
        return False
    depth = 0
    for ch in s:
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == " " and depth == 0:
            return False
    return True


def paren(s: str) -> str:
    return s if _is_atomic(s) else f"({s})"


def _retires(node, loop_level=True):
    """Does a statement contain return/discard (or break/continue targeting the enclosing loop)?"""
    stack = [(node, False)]
    while stack:
        n, in_loop = stack.pop()
        if isinstance(n, (N.Return, N.Discard)):
            return True
        if isinstance(n, (N.Break, N.Continue)) and not in_loop and loop_level:
            return True
        if isinstance(n, N.Stmt):
            inner = in_loop or isinstance(n, (N.For, N.While, N.DoWhile))
            for c in N.children(n):
                if isinstance(c, N.Stmt):
                    stack.append((c, inner))
    return False


def _has_continue(body):
    stack = [body]
    while stack:
        n = stack.pop()
        if isinstance(n, N.Continue):
            return True
        if isinstance(n, (N.For, N.While, N.DoWhile)):
            continue
        stack.extend(c for c in N.children(n) if isinstance(c, N.Stmt))
    return False


class Analysis:
    """Which variables may hold different values per lane (conservative: 'varying' is always safe)."""

    def __init__(self, fn, is_entry, masked_start, varying_globals):
        self.fn = fn
        self.V = set()
        self.vg = varying_globals
        for p in fn.params:
            if not (is_entry and "uniform" in p.storage):
                self.V.add(id(p))
        self.masked_start = masked_start
        if fn.body is not None:
            for _ in range(50):
                before = len(self.V)
                self.after_retire = masked_start
                self.stmt(fn.body, masked_start)
                if len(self.V) == before:
                    break

    def varying(self, e) -> bool:
        for n in N.walk(e):
            if isinstance(n, N.VarRef):
                v = n.var
                if id(v) in self.V or (v.kind == "global" and id(v) in self.vg):
                    return True
            elif isinstance(n, N.Call):
                return True
            elif isinstance(n, N.IntrinsicCall) and n.name.startswith("tex"):
                return True
        return False

    def loop_masked(self, s, ctx) -> bool:
        cond = s.cond
        if cond is not None and self.varying(cond):
            return True
        if _has_continue(s.body):
            return True
        if ctx and _retires(s.body):
            return True
        return self._retire_under_varying(s.body)

    def _retire_under_varying(self, body) -> bool:
        stack = [(body, False)]
        while stack:
            n, var = stack.pop()
            if isinstance(n, (N.Return, N.Discard, N.Break, N.Continue)) and var:
                return True
            if isinstance(n, N.If):
                v2 = var or self.varying(n.cond)
                stack.append((n.then, v2))
                if n.otherwise is not None:
                    stack.append((n.otherwise, v2))
            elif isinstance(n, (N.For, N.While, N.DoWhile)):
                v2 = var or (n.cond is not None and self.varying(n.cond))
                stack.append((n.body, v2))
            elif isinstance(n, N.Block):
                stack.extend((c, var) for c in n.stmts)
        return False

    def mark(self, target, ctx, value_varying):
        v = _root(target)
        if v is None:
            return
        if ctx or value_varying or self._index_varying(target):
            if v.kind == "global":
                self.vg.add(id(v))
            self.V.add(id(v))

    def _index_varying(self, target):
        e = target
        while isinstance(e, (N.Swizzle, N.MatrixSwizzle, N.Member, N.Index)):
            if isinstance(e, N.Index) and self.varying(e.index):
                return True
            e = e.base
        return False

    def exprs(self, e, ctx):
        for n in N.walk(e):
            if isinstance(n, N.Assign):
                self.mark(n.target, ctx, self.varying(n.value) or (n.op != "=" and self.varying(n.target)))
            elif isinstance(n, N.IncDec):
                self.mark(n.target, ctx, self.varying(n.target))
            elif isinstance(n, N.Call):
                for a, p in zip(n.args, n.function.params):
                    if p.direction != "in" and a is not None:
                        self.mark(a, True, True)
            elif isinstance(n, N.IntrinsicCall) and n.name in ("sincos", "modf", "frexp"):
                vary = any(self.varying(a) for a in n.args[:1])
                for a in n.args[1:]:
                    self.mark(a, ctx, vary)

    def stmt(self, s, ctx):
        ctx = ctx or self.after_retire
        if isinstance(s, N.Block):
            for x in s.stmts:
                self.stmt(x, ctx or self.after_retire)
        elif isinstance(s, N.DeclStmt):
            for v in s.vars:
                if v.init is not None:
                    self.exprs(v.init, ctx)
                    if self.varying(v.init):
                        self.V.add(id(v))
        elif isinstance(s, N.ExprStmt):
            self.exprs(s.expr, ctx)
        elif isinstance(s, N.If):
            self.exprs(s.cond, ctx)
            c2 = ctx or self.varying(s.cond)
            self.stmt(s.then, c2)
            if s.otherwise is not None:
                self.stmt(s.otherwise, c2)
            if c2 and _retires(s, loop_level=False):
                self.after_retire = True
        elif isinstance(s, (N.For, N.While, N.DoWhile)):
            if isinstance(s, N.For) and s.init is not None:
                self.stmt(s.init, ctx)
            masked = self.loop_masked(s, ctx)
            c2 = ctx or masked
            if s.cond is not None:
                self.exprs(s.cond, c2)
            self.stmt(s.body, c2)
            if isinstance(s, N.For) and s.step is not None:
                self.exprs(s.step, c2)
            if c2 and _retires(s.body, loop_level=False):
                self.after_retire = True
        elif isinstance(s, N.Return):
            if s.value is not None:
                self.exprs(s.value, ctx)
            if ctx:
                self.after_retire = True
        elif isinstance(s, N.Discard):
            if ctx:
                self.after_retire = True


class Frame:
    """A function or masked loop: `base` is the mask variable of its active lanes (None = all lanes)."""

    def __init__(self, kind, base=None, lp=None, it=None, plain=False):
        self.kind = kind  # "function" | "loop"
        self.base = base
        self.lp = lp
        self.it = it
        self.plain = plain  # a plain Python loop (uniform condition, no masked exits)


class NumpyGenerator:
    """Builds the Python module of one entry point: names, uniforms and globals, every function, the entry call."""

    def __init__(self, effect, entry_fn, stage, args, dtype, nan_checks, binding_args=None):
        self.effect = effect
        self.entry = entry_fn
        self.stage = stage
        self.args = tuple(args)
        self.iface = interface(entry_fn, stage, binding_args or (), require=E_ENTRY)
        self.dtype = dtype
        self.nan = nan_checks
        self.reach = reach(effect, [entry_fn])
        for a in binding_args or ():  # a pass's compile arguments may name uniforms the entry never reads
            for n in N.walk(a):
                if isinstance(n, N.VarRef) and n.var.kind == "global" and n.var not in self.reach.globals:
                    self.reach.globals.append(n.var)
        self.top = []  # module-level lines (constants, struct classes)
        self.consts = {}
        self.namer = Namer("numpy")  # globals, functions, structs; each function writer has a child scope
        self.sites = {}  # (file, line) -> id
        self.site_list = [None]
        self.discarders = self._discarders()
        self.varying_globals = set()
        self.written_globals = {}
        self._scan_global_writes()
        self._scan_computed_globals()

    # ------------------------------------------------------------------ names
    def global_name(self, obj, base):
        return self.namer.of(obj, base)

    def const(self, code):
        """A module-level constant array (hoisted so it is built once)."""
        if code not in self.consts:
            name = f"_K{len(self.consts)}"
            self.consts[code] = name
            self.top.append(f"{name} = {code}")
        return self.consts[code]

    def site(self, span):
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

    # ------------------------------------------------------------------ types
    def np_dtype(self, base):
        """Array dtype of a scalar base. int and uint are floats holding whole numbers: SM 2/3 hardware has no
        integer registers, so their values round and overflow as floats do (docs/numpy.md)."""
        if base == "bool":
            return "np.bool_"
        return "_dt"

    def desc(self, t):
        if isinstance(t, NumericType):
            return f"('n', {comp_shape(t)!r}, {self.np_dtype(t.base)})"
        if isinstance(t, StructType):
            return self.struct_name(t)
        if isinstance(t, ArrayType):
            return f"('a', {t.size}, {self.desc(t.elem)})"
        return "None"

    def uniform_desc(self, t):
        if isinstance(t, ArrayType) and isinstance(t.elem, NumericType):
            return f"('u', {t.size}, {comp_shape(t.elem)!r}, {self.np_dtype(t.elem.base)})"
        return self.desc(t)

    def struct_name(self, st):
        return self.global_name(st, st.name)

    def zero(self, t):
        if isinstance(t, NumericType):
            if not comp_shape(t):
                return {"bool": "False", "int": "0", "uint": "0"}.get(t.base, "0.0")
            return self.const(f"np.zeros({comp_shape(t) + (1,)!r}, {self.np_dtype(t.base)})")
        if isinstance(t, StructType):
            return f"{self.struct_name(t)}()"
        if isinstance(t, ArrayType):
            return f"_rt.zero({self.desc(t)})"
        return "None"

    # ------------------------------------------------------------------ pre-scans
    def _discarders(self):
        out = set()
        fns = self.reach.functions
        changed = True
        while changed:
            changed = False
            for f in fns:
                if id(f) in out or f.body is None:
                    continue
                for n in N.walk(f.body):
                    if isinstance(n, N.Discard) or (isinstance(n, N.IntrinsicCall) and n.name == "clip") \
                            or (isinstance(n, N.Call) and id(n.function) in out):
                        out.add(id(f))
                        changed = True
                        break
        return out

    def _scan_global_writes(self):
        for f in self.reach.functions:
            if f.body is None:
                continue
            ws = set()
            for n in N.walk(f.body):
                tgt = None
                if isinstance(n, (N.Assign, N.IncDec)):
                    tgt = n.target
                if tgt is not None:
                    v = _root(tgt)
                    if v is not None and v.kind == "global":
                        ws.add(id(v))
                        self.varying_globals.add(id(v))
                if isinstance(n, N.Call):
                    for a, p in zip(n.args, n.function.params):
                        if p.direction != "in" and a is not None:
                            v = _root(a)
                            if v is not None and v.kind == "global":
                                ws.add(id(v))
                                self.varying_globals.add(id(v))
            self.written_globals[id(f)] = ws

    def _scan_computed_globals(self):
        """A global initialized by a function call (or from one that is) may hold one value per lane."""
        for g in self.reach.globals:
            if g.init is not None and any(
                    isinstance(n, N.Call) or (isinstance(n, N.IntrinsicCall) and n.name.startswith("tex"))
                    or (isinstance(n, N.VarRef) and id(n.var) in self.varying_globals) for n in N.walk(g.init)):
                self.varying_globals.add(id(g))

    # ------------------------------------------------------------------ module
    def generate(self) -> str:
        eff = self.effect
        entry = self.entry
        # names: globals and functions first (they are visible in every function)
        for g in self.reach.globals:
            self.global_name(g, g.name)
        for f in self.reach.functions:
            self.global_name(f, f.name)
        for p in entry.params:
            if "uniform" in p.storage:
                self.global_name(p, p.name)
        for st in self.reach.structs:
            self.struct_name(st)

        body = []  # lines of _run
        ind = "    "
        # functions first: a global's initializer may call any of them (they read globals only when called)
        for f in self.reach.functions:
            if f.body is None:
                raise error(E_UNSUPPORTED, f"function '{f.name}' is declared but never defined", f.span)
            fg = NumpyFunctionWriter(self, f, f is entry)
            body.extend(fg.generate_function(ind))
        # uniforms and globals, in declaration order (initializers may read earlier globals: preshaders). A
        # non-constant initializer runs once every global has its value or a zero, also in declaration order, so
        # a function it calls may read globals declared after it (as when GLSL runs them at the top of main).
        globals_writer = NumpyFunctionWriter(self, None, False)
        computed = []  # lines of the non-constant initializers
        for g in self.reach.globals:
            name = self.namer.names[id(g)]
            if isinstance(g.type, TextureType):
                continue
            if isinstance(g.type, SamplerType):
                tex_name = g.texture.name if g.texture is not None else None
                states = {}
                for s in g.states:
                    if isinstance(s.value, (str, int, float, bool, tuple)) and s.key != "texture":
                        states[s.name] = s.value
                ss = self.const(f"_rt.sampler_state({states!r})")
                dim = sampler_dim(g, self.reach.functions)  # a generic sampler: its lookups' dimension
                body.append(f"{ind}{name} = (_rt.texture(_T, {(g.name, tex_name)!r}, {dim!r}), {ss}, {dim!r})")
                continue
            d = self.uniform_desc(g.type) if g.is_uniform else self.desc(g.type)
            later = g.init is not None and static_value(g.init) is None
            if later:
                init = globals_writer.expr_value(g.init)
                if isinstance(g.type, NumericType):
                    init = f"_rt.convert_static({init}, {d}, {g.name!r})"
                at = ind
                if g.is_uniform:  # a preshader: computed unless the caller passes it
                    computed.append(f"{ind}if {g.name!r} not in _U:")
                    at = ind + "    "
                globals_writer.flush_into(computed, at)
                computed.append(f"{at}{name} = {init}")
            if g.is_uniform:
                if g.init is not None and not later:
                    init = globals_writer.expr_value(g.init)
                    globals_writer.flush_into(body, ind)
                    default = f"_rt.convert_static({init}, {d}, {g.name!r})"
                elif later:
                    default = self.zero(g.type)
                else:
                    default = f"_rt.missing_uniform({g.name!r})"
                body.append(f"{ind}{name} = _rt.uniform(_U, {g.name!r}, {d}) if {g.name!r} in _U else {default}")
            elif g.init is not None and not later:
                init = globals_writer.expr_value(g.init)
                globals_writer.flush_into(body, ind)
                if isinstance(g.type, NumericType):
                    init = f"_rt.convert_static({init}, {d}, {g.name!r})"
                body.append(f"{ind}{name} = {init}")
            else:
                body.append(f"{ind}{name} = {self.zero(g.type)}")
        body.extend(computed)
        # entry uniform parameters: compile-time args, then the uniforms dict, then defaults
        for i, (p, bound) in enumerate(self.iface.uniforms):
            name = self.namer.names[id(p)]
            d = self.uniform_desc(p.type)
            if i < len(self.args):
                body.append(f"{ind}{name} = _rt.convert_uniform({self.args[i]!r}, {d}, {p.name!r})")
                continue
            if bound is not None:
                a = bound
                cv = const_value(a)
                if cv is not None:
                    body.append(f"{ind}{name} = _rt.convert_uniform({cv!r}, {d}, {p.name!r})")
                    continue
                code = globals_writer.expr_value(a)
                globals_writer.flush_into(body, ind)
                body.append(f"{ind}{name} = {code}")
                continue
            default = (f"_rt.convert_static({globals_writer.expr_value(p.init)}, {d}, {p.name!r})" if p.init is not None
                       else f"_rt.missing_uniform({p.name!r})")
            body.append(f"{ind}{name} = _rt.uniform(_U, {p.name!r}, {d}) if {p.name!r} in _U else {default}")
        # the call of the entry: bind inputs, call, collect outputs
        body.extend(self.entry_call(ind))

        shown = re.sub(r"[^A-Za-z0-9_./:+\- ]", "?", str(eff.filename))  # never let input text shape the code
        out = [f'"""Generated by fxtool from {shown}: entry point {entry.name} ({self.stage} shader), '
               f'{self.dtype}{", NaN checks" if self.nan else ""}."""',
               "import numpy as np", "", "from fxtool.back.numpy import runtime as _rt", "",
               f"_dt = np.{self.dtype}", f"NAN_CHECKS = {self.nan}",
               f"CAN_DISCARD = {id(entry) in self.discarders}", ""]
        classes = []
        for st in self.reach.structs:
            fields = ", ".join(repr(self.namer.member(f.name)) for f in st.fields)
            descs = ", ".join(self.desc(f.type) for f in st.fields)
            classes.append(f"class {self.struct_name(st)}(_rt.Struct):")
            classes.append(f"    \"\"\"struct {st.name}\"\"\"")
            classes.append(f"    __slots__ = _fields = ({fields}{',' if len(st.fields) == 1 else ''})")
            classes.append(f"    _descs = ({descs}{',' if len(st.fields) == 1 else ''})")
            classes.append("")
        sites = [s for s in self.site_list[1:]]
        out += classes
        out += self.top
        out += ["", f"NAN_SITES = {[None] + sites!r}  # id -> (file, line, source text)", "", "",
                "def _run(_I, _U, _T, _n, _st):"]
        out += body
        out += ["", "",
                "def shader(inputs, uniforms=None, textures=None, n=None, quads=False, block=None):",
                "    \"\"\"Run the entry point over a batch: inputs by semantic, uniforms by name, "
                "textures by sampler.",
                "    quads=True: every 4 lanes are a 2x2 pixel quad (x, y), (x+1, y), (x, y+1), (x+1, y+1), which",
                "    gives ddx/ddy/fwidth their screen-space meaning; otherwise they are 0. The lanes run in blocks",
                "    of `block` lanes (default runtime.BLOCK_LANES) so that temporaries stay in cache.\"\"\"",
                "    with np.errstate(all='ignore'):",
                "        return _rt.run_blocked(_run, inputs or {}, uniforms or {}, textures or {}, n, quads,",
                "                               NAN_CHECKS, block)", ""]
        return "\n".join(out)

    def entry_call(self, ind):
        entry = self.entry
        lines = []
        args = []
        inputs = list(self.iface.inputs)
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
        outs = self.iface.outputs
        for s in [s for s in outs if s.param is None] + [s for s in outs if s.param is not None]:
            if not isinstance(s.type, NumericType):
                raise error(E_UNSUPPORTED, f"entry output '{s.path}' of type '{s.type}' is not supported", s.span)
            code = returned[id(s.param)] if s.param is not None else "_r[0]" if has_outs else "_r"
            code += "".join(f".{self.namer.member(f.name)}" for f in s.fields)
            lines.append(f"{ind}    {s.semantic!r}: _rt.full({code}, _n, {rank(s.type)}),")
        lines.append(f"{ind}}}")
        if id(entry) in self.discarders:
            lines.append(f"{ind}_out['discarded'] = _st.discarded")
        if self.nan:
            lines.append(f"{ind}_out['nan_line'] = _st.nan_line")
        lines.append(f"{ind}return _out")
        return lines

    def bind(self, t, slots):
        """The value of an input parameter (or field) of type `t`, from its interface slots (consumed in order)."""
        if isinstance(t, StructType):
            return f"{self.struct_name(t)}({', '.join(self.bind(f.type, slots) for f in t.fields)})"
        s = slots.pop(0)
        if not isinstance(t, NumericType):
            raise error(E_UNSUPPORTED, f"entry input '{s.path}' of type '{t}' is not supported by the "
                                       "NumPy backend", s.span)
        # a D3D9 pixel shader cannot read POSITION: it may be left out of the inputs
        opt = ", optional=True" if self.stage == "pixel" and s.name == "POSITION" else ""
        return f"_rt.bind_input(_I, {s.semantic!r}, {comp_shape(t)!r}, {rank(t)}, {self.np_dtype(t.base)}{opt})"


class NumpyFunctionWriter:
    """Writes one function (or the global initializers) as Python: a method per model node kind."""

    def __init__(self, gen: NumpyGenerator, fn, is_entry):
        self.gen = gen
        self.fn = fn
        self.is_entry = is_entry
        self.lines = []
        self.depth = 0
        self.tmp = 0
        self.namer = gen.namer.scope()  # the function's locals
        self.frames = [Frame("function")]
        self.conds = []  # condition mask parts of enclosing varying ifs (since the innermost frame)
        self.mask = None
        self.uses_live = False
        self.uses_ret = False
        self.masked_callee = fn is not None and not is_entry and id(fn) in gen.discarders
        self.analysis = Analysis(fn, is_entry, self.masked_callee, gen.varying_globals) if fn is not None else None
        self.outs = [p for p in fn.params if p.direction != "in"] if fn is not None else []
        self.final_return = None

    # ------------------------------------------------------------------ output
    def emit(self, line):
        self.lines.append("    " * self.depth + line)

    def flush_into(self, body, ind):
        for ln in self.lines:
            body.append(ind + ln)
        self.lines = []

    def new_tmp(self, prefix="_t"):
        self.tmp += 1
        name = f"{prefix}{self.tmp}"
        return name

    def name_of(self, v):
        return self.namer.of(v, v.name)

    def varying(self, e):
        if self.analysis is None:
            return False
        return self.analysis.varying(e)

    # ------------------------------------------------------------------ masks
    def refresh_mask(self):
        parts = []
        base = self.frames[-1].base
        if base is not None:
            parts.append(base)
        parts.extend(self.conds)
        if not parts:
            self.mask = None
        elif len(parts) == 1 and re.fullmatch(r"\w+", parts[0]):
            self.mask = parts[0]
        else:
            name = self.new_tmp("_m")
            self.emit(f"{name} = {' & '.join(parts)}")
            self.mask = name

    def store_var(self, name, value, t, mask):
        if mask is None:
            self.emit(f"{name} = {value}")
        elif isinstance(t, NumericType):
            self.emit(f"{name} = _rt.select({mask}, {value}, {name})")  # the lane axis is last: masks broadcast
        else:
            self.emit(f"{name} = _rt.sel({mask}, {value}, {name}, {self.gen.desc(t)})")

    # ------------------------------------------------------------------ functions
    def generate_function(self, ind):
        fn = self.fn
        gen = self.gen
        params = []
        for p in fn.params:
            if self.is_entry and "uniform" in p.storage:
                params.append(self.name_of(p))  # named in the module scope
            else:
                params.append(self.name_of(p))
        if self.masked_callee:
            params.append("_m")
            self.frames[0].base = "_live"
            self.uses_live = True
        fname = gen.namer.names[id(fn)]
        self.emit(f"def {fname}({', '.join(params)}):")
        self.depth += 1
        self.emit(f'"""{fn.signature}"""')
        writes = [gen.namer.names[g] for g in gen.written_globals.get(id(fn), ()) if g in gen.namer.names]
        if writes:
            self.emit(f"nonlocal {', '.join(sorted(writes))}")
        header_at = len(self.lines)
        for p in fn.params:
            if p.direction == "out":
                self.emit(f"{self.name_of(p)} = {gen.zero(p.type)}")
        self.refresh_mask()
        last = fn.body.stmts[-1] if fn.body.stmts else None
        self.final_return = last if isinstance(last, N.Return) else None
        self.block(fn.body)
        if not isinstance(last, N.Return):  # falls off the end
            self.emit(f"return {self.ret_tuple('_ret' if self.uses_ret else 'None')}")
        init = []
        if self.uses_live:
            init.append("    " * self.depth + ("_live = _m" if self.masked_callee else "_live = _rt.ones(_n)"))
        if self.uses_ret and str(fn.return_type) != "void":
            init.append("    " * self.depth + f"_ret = {gen.zero(fn.return_type)}")
        elif self.uses_ret:
            init.append("    " * self.depth + "_ret = None")
        self.lines[header_at:header_at] = init
        self.depth -= 1
        out = [ind + ln for ln in self.lines]
        out.append("")
        return out

    def ret_tuple(self, value):
        if not self.outs:
            return value
        return ", ".join([value] + [self.name_of(p) for p in self.outs])

    # ------------------------------------------------------------------ statements
    def block(self, s):
        if isinstance(s, N.Block):
            for x in s.stmts:
                self.stmt(x)
                if isinstance(x, (N.Return, N.Discard, N.Break, N.Continue)):
                    break  # the rest of the block is unreachable
        else:
            self.stmt(s)

    def body(self, s):
        start = len(self.lines)
        self.block(s)
        if len(self.lines) == start:
            self.emit("pass")

    def stmt(self, s):
        m = getattr(self, "stmt_" + type(s).__name__, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"statement '{type(s).__name__}' is not supported", s.span)
        m(s)

    def stmt_Block(self, s):
        self.block(s)

    def stmt_DeclStmt(self, s):
        for v in s.vars:
            name = self.name_of(v)
            if v.init is None:
                self.emit(f"{name} = {self.gen.zero(v.type)}")
            else:
                self.emit(f"{name} = {self.value_copy(v.init)}")

    def stmt_ExprStmt(self, s):
        self.expr_stmt(s.expr)

    def expr_stmt(self, e):
        if isinstance(e, N.Assign):
            self.assign(e)
        elif isinstance(e, N.IncDec):
            self.incdec(e, want_value=False)
        elif isinstance(e, N.Binary) and e.op == ",":
            self.expr_stmt(e.left)
            self.expr_stmt(e.right)
        elif isinstance(e, (N.Call, N.IntrinsicCall)):
            code = self.expr(e)
            if not re.fullmatch(r"\w+|_r\d+\[0\]", code):
                self.emit(code)
        else:
            self.expr(e)  # evaluated for nested side effects only

    def stmt_If(self, s):
        if not self.varying(s.cond):
            c = self.expr(s.cond)
            self.emit(f"if {c}:")
            self.depth += 1
            self.body(s.then)
            self.depth -= 1
            if s.otherwise is not None:
                self.emit("else:")
                self.depth += 1
                self.body(s.otherwise)
                self.depth -= 1
            if _retires(s, loop_level=False) and self.mask is not None:
                self.refresh_mask()
            return
        c = self.new_tmp("_c")
        self.emit(f"{c} = _rt.as_mask({self.expr(s.cond)})")
        saved_conds, saved_mask = list(self.conds), self.mask
        self.conds = saved_conds + [c]
        self.refresh_mask()
        self.block(s.then)
        if s.otherwise is not None:
            self.conds = saved_conds + [f"~{c}"]
            self.refresh_mask()
            self.block(s.otherwise)
        self.conds = saved_conds
        if _retires(s, loop_level=True):
            self.refresh_mask()
        else:
            self.mask = saved_mask

    def stmt_For(self, s):
        ctx = self.mask is not None
        masked = self.analysis.loop_masked(s, ctx)
        if isinstance(s, N.For) and s.init is not None:
            self.stmt(s.init)
        guard = self.new_tmp("_g")
        self.emit(f"{guard} = 0")
        sp = s.span
        limit = f"if {guard} > _rt.MAX_LOOP_ITERATIONS: _rt.loop_limit({sp.file!r}, {sp.line}, {sp.col})"
        if not masked:
            self.frames.append(Frame("loop", base=self.frames[-1].base, plain=True))
            saved_conds = self.conds
            if isinstance(s, N.DoWhile):
                self.emit("while True:")
                self.depth += 1
                self.emit(f"{guard} += 1")
                self.emit(limit)
                self.body(s.body)
                c = self.expr(s.cond)
                self.emit(f"if not {paren(c)}:")
                self.emit("    break")
            else:
                self.emit("while True:")
                self.depth += 1
                self.emit(f"{guard} += 1")
                self.emit(limit)
                if s.cond is not None:
                    c = self.expr(s.cond)
                    self.emit(f"if not {paren(c)}:")
                    self.emit("    break")
                self.body(s.body)
                if isinstance(s, N.For) and s.step is not None:
                    self.expr_stmt(s.step)
            self.depth -= 1
            self.frames.pop()
            self.conds = saved_conds
            if _retires(s.body, loop_level=False):
                self.refresh_mask()
            return
        lp = self.new_tmp("_lp")
        self.emit(f"{lp} = _rt.ones(_n)" if self.mask is None else f"{lp} = {self.mask}")
        has_cont = _has_continue(s.body)
        it = self.new_tmp("_it") if has_cont else None
        frame = Frame("loop", base=lp, lp=lp, it=it)
        saved_conds = self.conds
        self.frames.append(frame)
        self.conds = []
        self.emit("while True:")
        self.depth += 1
        self.emit(f"{guard} += 1")
        self.emit(limit)

        def test_cond():
            frame.base = lp
            self.refresh_mask()
            c = self.expr(s.cond)
            if self.varying(s.cond):
                self.emit(f"{lp} = {lp} & {paren(c)}")
            else:
                self.emit(f"if not {paren(c)}:")
                self.emit("    break")

        if not isinstance(s, N.DoWhile) and s.cond is not None:
            test_cond()
        self.emit(f"if not {lp}.any():")
        self.emit("    break")
        if it:
            self.emit(f"{it} = {lp}")
            frame.base = it
        self.refresh_mask()
        self.block(s.body)
        frame.base = lp
        self.refresh_mask()
        if isinstance(s, N.For) and s.step is not None:
            self.expr_stmt(s.step)
        if isinstance(s, N.DoWhile):
            test_cond()
            self.emit(f"if not {lp}.any():")
            self.emit("    break")
        self.depth -= 1
        self.frames.pop()
        self.conds = saved_conds
        self.refresh_mask()

    stmt_While = stmt_DoWhile = stmt_For

    def _retire_lanes(self, m):
        """Lanes under mask `m` leave the function: update _live and every enclosing masked loop."""
        self.uses_live = True
        self.emit(f"_live = _live & ~{m}")
        for f in self.frames[1:]:
            if f.lp:
                self.emit(f"{f.lp} = {f.lp} & ~{m}")
            if f.it:
                self.emit(f"{f.it} = {f.it} & ~{m}")
        if self.frames[0].base is None:
            self.frames[0].base = "_live"
        for f in self.frames[1:]:
            if f.plain and f.base is None:
                f.base = "_live"

    def stmt_Return(self, s):
        m = self.mask
        value = None
        if s.value is not None:
            value = self.expr(s.value) if m is None else self.value_copy(s.value)
        if m is None:
            self.emit(f"return {self.ret_tuple(value if value is not None else 'None')}")
            return
        self.uses_ret = True
        if value is not None:
            self.store_var("_ret", value, self.fn.return_type, m)
        if s is self.final_return and len(self.frames) == 1 and not self.conds:
            self.emit(f"return {self.ret_tuple('_ret')}")
            return
        self._retire_lanes(m)
        self.emit("if not _live.any():")
        self.emit(f"    return {self.ret_tuple('_ret')}")

    def stmt_Discard(self, s):
        m = self.mask
        self.emit(f"_st.discard({m})")
        if m is None:
            self.uses_ret = True
            self.emit(f"return {self.ret_tuple('_ret')}")
            return
        self.uses_ret = True
        self._retire_lanes(m)
        self.emit("if not _live.any():")
        self.emit(f"    return {self.ret_tuple('_ret')}")

    def _loop_frame(self):
        for f in reversed(self.frames):
            if f.kind == "loop":
                return f
        return None

    def stmt_Break(self, s):
        f = self._loop_frame()
        if f.plain:
            self.emit("break")
            return
        m = self.mask
        self.emit(f"{f.lp} = {f.lp} & ~{m}")
        if f.it:
            self.emit(f"{f.it} = {f.it} & ~{m}")

    def stmt_Continue(self, s):
        f = self._loop_frame()
        if f.plain:
            self.emit("continue")
            return
        self.emit(f"{f.it} = {f.it} & ~{self.mask}")

    # ------------------------------------------------------------------ assignment
    def value_copy(self, e):
        """An expression's value for storing: structs and arrays are copied (value semantics)."""
        code = self.expr(e)
        t = e.type
        if isinstance(t, (StructType, ArrayType)) and isinstance(e, (N.VarRef, N.Member, N.Index)):
            return f"_rt.copy({self.gen.desc(t)}, {code})"
        return code

    def assign(self, e):
        t = e.target.type
        if e.op == "=":
            value = self.value_copy(e.value)
        else:
            op = e.op[:-1]
            cur = self.expr(e.target)
            rhs = self.expr(e.value)
            tgt_base = t.base if isinstance(t, NumericType) else "float"
            val_base = e.value.type.base if isinstance(e.value.type, NumericType) else tgt_base
            value = self.binop(op, cur, rhs, val_base, e.value.type, e)
            if val_base != tgt_base:
                value = self.convert_base(value, val_base, tgt_base)
        self.store(e.target, value, self.mask)

    def incdec(self, e, want_value):
        cur = self.expr(e.target)
        old = None
        if want_value and not e.prefix:
            old = self.new_tmp()
            self.emit(f"{old} = {cur}")
            cur = old
        value = f"{paren(cur)} {'+' if e.op == '++' else '-'} 1"
        self.store(e.target, value, self.mask)
        if want_value:
            return old if old else self.expr(e.target)
        return None

    def store(self, target, value, mask):
        """Write `value` to an l-value under `mask`."""
        t = target.type
        if isinstance(target, N.VarRef):
            self.store_var(self.name_of(target.var), value, t, mask)
            return
        if isinstance(target, N.Member):
            base = self.expr(target.base)
            self.store_var(f"{base}.{self.gen.namer.member(target.field.name)}", value, t, mask)
            return
        if isinstance(target, N.Swizzle):
            bt = target.base.type
            if bt.is_scalar:
                self.store(target.base, value, mask)
                return
            cur = self.expr(target.base)
            self.store(target.base, f"_rt.swz_set({cur}, {tuple(target.indices)!r}, {value})", mask)
            return
        if isinstance(target, N.MatrixSwizzle):
            cur = self.expr(target.base)
            self.store(target.base, f"_rt.mswz_set({cur}, {tuple(target.elements)!r}, {value})", mask)
            return
        if isinstance(target, N.Index):
            bt = target.base.type
            if isinstance(bt, NumericType):
                cur = self.expr(target.base)
                idx = self.expr(target.index)
                self.store(target.base, f"_rt.vindex_set({cur}, {idx}, {value}, {rank(bt)})", mask)
                return
            # array (a Python list)
            lst = self.expr(target.base)
            cv = const_value(target.index)
            if isinstance(cv, int) and not isinstance(cv, bool):
                self.store_var(f"{lst}[{max(0, min(cv, bt.size - 1))}]", value, t, mask)
                return
            idx = self.expr(target.index)
            if not self.varying(target.index):
                self.store_var(f"{lst}[_rt.ci({idx}, {bt.size})]", value, t, mask)
                return
            val = self.new_tmp()
            self.emit(f"{val} = {value}")
            k = self.new_tmp("_k")
            mk = self.new_tmp("_m")
            self.emit(f"for {k} in range({bt.size}):")
            self.depth += 1
            cond = f"(np.clip({idx}, 0, {bt.size - 1}) == {k})"
            self.emit(f"{mk} = {cond}" if mask is None else f"{mk} = {mask} & {cond}")
            self.store_var(f"{lst}[{k}]", val, t, mk)
            self.depth -= 1
            return
        raise error(E_UNSUPPORTED, "unsupported assignment target", target.span)

    # ------------------------------------------------------------------ expressions
    def expr_value(self, e):
        return self.expr(e)

    def chk(self, code, e):
        """In NaN-check mode, record the first site where a float result is NaN/Inf."""
        if not self.gen.nan or not isinstance(e.type, NumericType) or not e.type.is_float:
            return code
        if self.fn is None:
            return code
        site = self.gen.site(e.span)
        return f"_rt.check(_st, {code}, {site}, {rank(e.type)}, {self.mask})"

    def literal(self, v, t):
        if isinstance(v, bool) or (isinstance(t, NumericType) and t.base == "bool"):
            return "True" if v else "False"
        f = float(int(v)) if isinstance(t, NumericType) and t.base in ("int", "uint") else float(v)
        if f != f:
            return "np.nan"
        if f in (float("inf"), float("-inf")):
            return "np.inf" if f > 0 else "(-np.inf)"
        # a typed scalar, so that arithmetic on constants rounds as the shader's dtype does (a Python float
        # would compute in float64); ints are whole-number floats, as SM 2/3 holds them
        return f"_dt({f!r})"

    def const_array(self, v, t):
        flat = list(v) if isinstance(v, tuple) else [v]
        if t.base == "bool":
            vals = [bool(x) for x in flat]
        elif t.base in ("int", "uint"):
            vals = [int(x) for x in flat]
        else:
            vals = [float(x) for x in flat]
        # components first, then a lane axis of 1 that broadcasts against any batch
        code = f"np.array({vals!r}, {self.gen.np_dtype(t.base)}).reshape({comp_shape(t) + (1,)!r})"
        return self.gen.const(code)

    def expr(self, e) -> str:
        m = getattr(self, "expr_" + type(e).__name__, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"expression '{type(e).__name__}' is not supported", e.span)
        return m(e)

    def expr_Literal(self, e):
        return self.literal(e.value, e.type)

    def expr_VarRef(self, e):
        v = e.var
        if isinstance(v.type, TextureType):
            raise error(E_UNSUPPORTED, "textures are read through samplers", e.span)
        name = self.name_of(v)
        if (isinstance(v.type, ArrayType) and v.kind == "global" and v.is_uniform
                and isinstance(v.type.elem, NumericType)):
            return f"list({name})"  # a uniform ndarray used as a whole array value
        return name

    def _uniform_array(self, e):
        return (isinstance(e, N.VarRef) and isinstance(e.var.type, ArrayType) and e.var.kind == "global"
                and e.var.is_uniform and isinstance(e.var.type.elem, NumericType))

    def expr_Swizzle(self, e):
        bt = e.base.type
        b = self.expr(e.base)
        idx = tuple(e.indices)
        n = len(idx)
        if bt.is_scalar:
            return b if n == 1 else f"_rt.splat({b}, ({n},))"
        if n == 1:
            return f"{paren(b)}[{idx[0]}]"
        if idx == tuple(range(idx[0], idx[0] + n)):
            if idx[0] == 0 and n == bt.cols:
                return b
            return f"{paren(b)}[{idx[0]}:{idx[0] + n}]"  # a view
        return f"{paren(b)}[{list(idx)!r}]"

    def expr_MatrixSwizzle(self, e):
        b = self.expr(e.base)
        els = tuple(e.elements)
        if len(els) == 1:
            return f"{paren(b)}[{els[0][0]}, {els[0][1]}]"
        return f"_rt.mswz({b}, {els!r})"

    def expr_Member(self, e):
        return f"{paren(self.expr(e.base))}.{self.gen.namer.member(e.field.name)}"

    def expr_Index(self, e):
        bt = e.base.type
        cv = const_value(e.index)
        lit = isinstance(cv, int) and not isinstance(cv, bool)
        if isinstance(bt, ArrayType):
            if self._uniform_array(e.base):
                b = self.name_of(e.base.var)
                if lit:
                    return f"{b}[{max(0, min(cv, bt.size - 1))}]"
                if not self.varying(e.index):
                    return f"{b}[_rt.ci({self.expr(e.index)}, {bt.size})]"
                return f"_rt.uindex({b}, {self.expr(e.index)})"
            b = self.expr(e.base)
            if lit:
                return f"{paren(b)}[{max(0, min(cv, bt.size - 1))}]"
            i = self.expr(e.index)
            if not self.varying(e.index):
                return f"{paren(b)}[_rt.ci({i}, {bt.size})]"  # a uniform index into a local array
            return f"_rt.gather({b}, {i}, {self.gen.desc(bt.elem)})"
        b = self.expr(e.base)
        if lit:
            return f"{paren(b)}[{cv}]"  # a component, or a matrix row
        return f"_rt.vindex({b}, {self.expr(e.index)})"

    def expr_Unary(self, e):
        x = self.expr(e.operand)
        if e.op == "-":
            return f"-{paren(x)}"
        if e.op == "+":
            return x
        if e.op == "!":
            return f"np.logical_not({x})"
        return f"_rt.bitwise_not({x})"

    def operand(self, e):
        """A binary operand: a splat stays the scalar, which broadcasts (no copy) against the other operand."""
        if isinstance(e, N.Convert) and e.kind == "splat":
            inner = self.expr(e.expr)
            inner_t = e.expr.type
            if isinstance(inner_t, NumericType) and inner_t.base != e.type.base:
                inner = self.convert_base(inner, inner_t.base, e.type.base)
            return inner  # a scalar broadcasts against (components..., lanes) as it is
        cv = const_value(e) if isinstance(e, (N.Construct, N.Convert)) else None
        if isinstance(cv, tuple) and isinstance(e.type, NumericType):
            return self.const_array(cv, e.type)
        return self.expr(e)

    def binop(self, op, a, b, base, t, e):
        is_float = base in ("half", "float", "double")
        if op == "/":
            if not is_float:
                return f"_rt.idiv({a}, {b})"
            if self._pyconst(a) and self._pyconst(b):
                return f"_rt.fdiv({a}, {b}, _dt)"
            return self.chk(f"{paren(a)} / {paren(b)}", e)
        if op == "%":
            return self.chk(f"np.fmod({a}, {b})", e) if is_float else f"_rt.imod({a}, {b})"
        if op == "&&":
            return f"{paren(a)} & {paren(b)}"
        if op == "||":
            return f"{paren(a)} | {paren(b)}"
        if op in ("+", "-", "*"):
            return self.chk(f"{paren(a)} {op} {paren(b)}", e)
        if op in ("&", "|", "^", "<<", ">>"):
            return f"_rt.bitwise({op!r}, {a}, {b})"  # on the whole numbers the float-held ints carry
        return f"{paren(a)} {op} {paren(b)}"

    @staticmethod
    def _pyconst(s):
        return re.fullmatch(r"\(?-?[\d.e+\-]+\)?|True|False", s) is not None

    def expr_Binary(self, e):
        if e.op == ",":
            self.expr_stmt(e.left)
            return self.expr(e.right)
        base = e.left.type.base if isinstance(e.left.type, NumericType) else "float"
        return self.binop(e.op, self.operand(e.left), self.operand(e.right), base, e.type, e)

    def expr_Ternary(self, e):
        c = self.expr(e.cond)
        a = self.expr(e.then)
        b = self.expr(e.otherwise)
        if isinstance(e.cond.type, NumericType) and e.cond.type.is_scalar:
            if not self.varying(e.cond):
                return f"({a} if {c} else {b})"
            if not isinstance(e.type, NumericType):
                return f"_rt.sel(_rt.as_mask({c}), {a}, {b}, {self.gen.desc(e.type)})"
        return f"_rt.select({c}, {a}, {b})"

    def expr_Assign(self, e):
        self.assign(e)
        return self.expr(e.target)

    def expr_IncDec(self, e):
        return self.incdec(e, want_value=True)

    def expr_Call(self, e):
        fn = e.function
        args = []
        for a, p in zip(e.args, fn.params):
            if a is None:
                args.append(self.gen.zero(p.type))
            elif p.direction == "in" and isinstance(p.type, NumericType) and not self.varying(a):
                # a literal or uniform becomes an array, so the callee's component indexing (x[0],
                # swizzles) works on it as on a per-lane value
                args.append(f"np.asarray({self.expr(a)}, {self.gen.np_dtype(p.type.base)})")
            else:  # an in argument is copied (value semantics); out/inout ones are the l-values written back
                args.append(self.value_copy(a) if p.direction == "in" else self.expr(a))
        if id(fn) in self.gen.discarders:
            args.append(self.mask if self.mask is not None else "_rt.ones(_n)")
        call = f"{self.gen.namer.names[id(fn)]}({', '.join(args)})"
        outs = [(a, p) for a, p in zip(e.args, fn.params) if p.direction != "in"]
        if not outs:
            return self.chk(call, e)
        r = self.new_tmp("_r")
        self.emit(f"{r} = {call}")
        for k, (a, p) in enumerate(outs, start=1):
            self.store(a, f"{r}[{k}]", self.mask)
        return f"{r}[0]"

    def expr_Construct(self, e):
        t = e.type
        cv = const_value(e)
        if isinstance(cv, tuple):
            return self.const_array(cv, t)
        parts = []
        for a in e.args:
            parts.append(f"({self.expr(a)}, {rank(a.type)})")
        dt = self.gen.np_dtype(t.base)
        if t.is_matrix:
            return f"_rt.mat({dt}, {t.rows}, {t.cols}, {', '.join(parts)})"
        return f"_rt.vec({dt}, {', '.join(parts)})"

    def convert_base(self, x, frm, to):
        floats = ("half", "float", "double")
        if frm == to or (frm in floats and to in floats):
            return x
        if to == "bool":
            return f"_rt.to_bool({x})"
        if to in ("int", "uint"):
            return f"_rt.to_int({x}, _dt)" if frm in floats else f"_rt.to_float({x}, _dt)"
        return f"_rt.to_float({x}, _dt)"

    def expr_Convert(self, e):
        frm, to = e.expr.type, e.type
        cv = const_value(e)
        if cv is not None and isinstance(to, NumericType):
            if isinstance(cv, tuple) or not to.is_scalar:
                if not isinstance(cv, tuple):
                    cv = (cv,) * to.components
                return self.const_array(cv, to)
            return self.literal(cv, to)
        x = self.expr(e.expr)
        if e.kind == "base":
            return self.convert_base(x, frm.base, to.base)
        if e.kind == "splat":
            if isinstance(frm, NumericType) and frm.base != to.base:
                x = self.convert_base(x, frm.base, to.base)
            return f"_rt.splat({x}, {comp_shape(to)!r})"
        if e.kind == "truncate":
            if to.is_scalar:
                return f"{paren(x)}[0, 0]" if frm.is_matrix else f"{paren(x)}[0]"
            if to.is_vector:
                return f"{paren(x)}[:{to.cols}]"
            return f"{paren(x)}[:{to.rows}, :{to.cols}]"
        if e.kind == "cast":
            if isinstance(to, NumericType) and isinstance(frm, NumericType):
                x2 = self.convert_base(x, frm.base, to.base)
                return f"_rt.reshape_comp({x2}, {rank(frm)}, {comp_shape(to)!r})"
            if isinstance(to, StructType):
                return self._struct_fill(to, x)
        raise error(E_UNSUPPORTED, f"conversion from '{frm}' to '{to}' is not supported", e.span)

    def _struct_fill(self, st, x):
        parts = []
        for f in st.fields:
            if isinstance(f.type, NumericType):
                parts.append(f"_rt.splat({x}, {comp_shape(f.type)!r})" if comp_shape(f.type) else x)
            elif isinstance(f.type, StructType):
                parts.append(self._struct_fill(f.type, x))
            else:
                parts.append(self.gen.zero(f.type))
        return f"{self.gen.struct_name(st)}({', '.join(parts)})"

    def expr_InitList(self, e):
        elems = list(e.elems)
        pos = [0]

        def build(t):
            if isinstance(t, ArrayType):
                return "[" + ", ".join(build(t.elem) for _ in range(max(t.size, 1))) + "]"
            if isinstance(t, StructType):
                return f"{self.gen.struct_name(t)}({', '.join(build(f.type) for f in t.fields)})"
            if isinstance(t, NumericType):
                k = t.components
                items = elems[pos[0]:pos[0] + k]
                pos[0] += k
                if t.is_scalar:
                    return self.expr(items[0])
                vals = [const_value(x) for x in items]
                if all(v is not None and not isinstance(v, tuple) for v in vals):
                    return self.const_array(tuple(vals), t)
                parts = ", ".join(f"({self.expr(x)}, 0)" for x in items)
                dt = self.gen.np_dtype(t.base)
                if t.is_matrix:
                    return f"_rt.mat({dt}, {t.rows}, {t.cols}, {parts})"
                return f"_rt.vec({dt}, {parts})"
            return "None"

        return build(e.type)

    def expr_IntrinsicCall(self, e):
        name = e.name
        if name in I.RENAMED:
            k = I.VECTOR_ARGS.get(name, 0)
            # vector arguments whole: as an operand a splat stays a scalar, which dot() would read as a vector
            args = [self.expr(x) if i < k else self.operand(x) for i, x in enumerate(e.args)]
            if k and all(rank(x.type) == 0 for x in e.args[:k]):  # scalars as 1-component vectors
                args = [f"_rt.as_vector({x})" if i < k else x for i, x in enumerate(args)]
                if rank(e.type) == 0 and name not in ("dot", "length", "distance"):
                    return self.chk(f"{I.RENAMED[name]}({', '.join(args)})[0]", e)
            return self.chk(f"{I.RENAMED[name]}({', '.join(args)})", e)
        if name in I.DERIVATIVES:
            a = e.args[0]
            if not self.varying(a):
                return f"np.zeros_like({self.operand(a)})"  # a uniform value does not change across pixels
            return self.chk(f"{I.DERIVATIVES[name]}({self.operand(a)}, _st)", e)
        if name in TEXTURE_FUNCS:
            return self.texture(e)
        m = getattr(self, "intrinsic_" + name, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"intrinsic '{name}' is not supported by the NumPy backend", e.span)
        return m(e)

    def _reinterpret(self, e):
        """asfloat/asint/asuint: the runtime needs the argument's base (ints are held as whole-number floats)."""
        return f"_rt.{e.name}({self.operand(e.args[0])}, {e.args[0].type.base!r})"

    intrinsic_asfloat = intrinsic_asint = intrinsic_asuint = _reinterpret

    def intrinsic_noise(self, e):
        raise error(E_UNSUPPORTED, "'noise' is not supported by the NumPy backend "
                                   "(it has no defined result outside texture-shader profiles)", e.span)

    def intrinsic_clip(self, e):
        a = e.args
        x = self.expr(a[0])
        m = f"_rt.clip_mask({x}, {rank(a[0].type)})"
        self.emit(f"_st.discard({m if self.mask is None else f'{self.mask} & {m}'})")
        return "None"

    def intrinsic_sincos(self, e):
        a = e.args
        x = self.expr(a[0])
        self.store(a[1], f"np.sin({x})", self.mask)
        self.store(a[2], f"np.cos({x})", self.mask)
        return "None"

    def _with_out(self, e, fn):
        """An intrinsic with an out parameter: the runtime returns (result, out value)."""
        a = e.args
        x = self.expr(a[0])
        r = self.new_tmp("_r")
        self.emit(f"{r} = {fn}({x})")
        self.store(a[1], f"{r}[1]", self.mask)
        return f"{r}[0]"

    def intrinsic_modf(self, e):
        return self._with_out(e, "_rt.modf")

    def intrinsic_frexp(self, e):
        return self._with_out(e, "_rt.frexp")

    def intrinsic_all(self, e):
        return f"_rt.all_({self.expr(e.args[0])}, {rank(e.args[0].type)})"

    def intrinsic_any(self, e):
        return f"_rt.any_({self.expr(e.args[0])}, {rank(e.args[0].type)})"

    def intrinsic_mad(self, e):
        a = e.args
        return self.chk(f"{paren(self.operand(a[0]))} * {paren(self.operand(a[1]))} + {paren(self.operand(a[2]))}", e)

    intrinsic_fma = intrinsic_mad

    def intrinsic_mul(self, e):
        return self.chk(self.mul(e), e)

    def mul(self, e):
        x, y = e.args
        a, b = self.expr(x), self.expr(y)
        tx, ty = x.type, y.type
        if tx.is_scalar or ty.is_scalar:
            return f"{paren(a)} * {paren(b)}"
        if tx.is_vector and ty.is_vector:
            return f"_rt.dot({a}, {b})"
        if tx.is_vector:
            return f"_rt.mul_vm({a}, {b})"
        if ty.is_vector:
            return f"_rt.mul_mv({a}, {b})"
        return f"_rt.mul_mm({a}, {b})"

    def texture(self, e):
        name = e.name
        s = self.expr(e.args[0])
        c = self.expr(e.args[1])
        ct = e.args[1].type
        dim = next(d for d in ("1D", "2D", "3D", "CUBE") if name[3:].startswith(d))
        k = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3}[dim]
        if name.endswith("proj"):
            c = f"{paren(c)}[:{k}] / {paren(c)}[3:4]" if k > 1 else f"{paren(c)}[0] / {paren(c)}[3]"
        elif ct.size > k:
            c = f"{paren(c)}[:{k}]" if k > 1 else f"{paren(c)}[0]"
        return f"_rt.tex({s}, {c}, _dt)"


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


def generate_source(effect, entry, args=(), dtype="float32", nan_checks=False, stage=None, binding=None) -> str:
    """The generated Python module text for an entry point."""
    fn = find_entry(effect, entry, E_ENTRY)
    if dtype not in ("float32", "float64"):
        raise ValueError(f"dtype must be 'float32' or 'float64', not {dtype!r}")
    stage = stage or infer_stage(effect, fn)
    return NumpyGenerator(effect, fn, stage, args, dtype, nan_checks,
                          binding.args if binding is not None else None).generate()
