"""User functions in GLSL: definitions and parameters (out/inout, arrays), calls, entry arguments, overload names."""
from __future__ import annotations

from ...diagnostics import UNKNOWN_SPAN, error
from ...ir import nodes as N
from ...ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType, Type
from ...proc.constfold import static_value
from ...codes import G_SELECT, G_SEMANTIC
from . import matrices as M
from .decls import has_array
from .exprs import P_POST


def glsl_key(t: Type) -> str:
    """A parameter type as GLSL overloading sees it (int, uint, half and double are all float there)."""
    if isinstance(t, ArrayType):
        return f"{glsl_key(t.elem)}[{t.size}]"
    if isinstance(t, NumericType) and t.base in ("int", "uint", "half", "double"):
        return str(t.with_base("float"))
    return str(t)


def is_sampler_or_texture(t: Type) -> bool:
    """A sampler or texture type, or an array of them: GLSL holds such values in uniforms only."""
    while isinstance(t, ArrayType):
        t = t.elem
    return isinstance(t, (SamplerType, TextureType))


def name_colliding_overloads(effect: N.Effect, namer) -> None:
    """Overloads that differ only where GLSL sees the same type (`f(int)` and `f(float)`: ints are floats)
    get distinct names in `namer`; the first keeps the HLSL name."""
    seen = {}
    for f in effect.functions:
        if f.body is None:
            continue
        key = (f.name, tuple(glsl_key(p.type) for p in f.params))
        if key not in seen:
            seen[key] = f
            continue
        namer.names[id(f)] = namer.numbered(f.name, plain=False)


class CallsMixin:
    """GlslStageWriter's function definitions, calls and entry arguments."""

    def definition(self, fn: N.Function):
        """The function itself, or for a declaration the overload that defines it (None: never defined)."""
        if fn.body is not None:
            return fn
        return next((f for f in self.gen.effect.overloads(fn.name) if f.body is not None and
                     [str(p.type) for p in f.params] == [str(p.type) for p in fn.params]), None)

    def function(self, fn: N.Function, is_entry: bool) -> list:
        real = self.definition(fn)
        if real is None:
            raise error(G_SELECT, f"function '{fn.name}' is declared but never defined", fn.span)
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
            if is_entry and value is not None and is_sampler_or_texture(p.type):
                # GLSL has no sampler locals: every use of the parameter reads the sampler it is bound to
                self.bound_args[id(p)] = value
                continue
            pname = self.namer.of(p, p.name)
            if is_entry and "uniform" in p.storage:
                if value is None:
                    raise error(G_SEMANTIC, f"uniform parameter '{p.name}' has no compile argument", p.span)
                q = "const " if static_value(value) is not None else ""
                consts.append(f"{q}{self.decl(p.type, pname, p.span)} = {self.expr(value)};")
                continue
            if isinstance(p.type, StructType) or isinstance(p.type, ArrayType) or isinstance(p.type, NumericType) \
                    or isinstance(p.type, SamplerType):
                qual = {"in": "", "out": "out ", "inout": "inout "}[p.direction]
                if qual and isinstance(p.type, ArrayType) and not self.target.array_out_params:
                    raise self.unsupported(f"the array {p.direction} parameter '{p.name}'", p.span)
                params.append(qual + self.decl(p.type, pname, p.span))
            else:
                raise self.unsupported(f"a parameter of type '{p.type}'", p.span)
        ret = "void" if fn.return_type.hlsl == "void" else self.gtype(fn.return_type, fn.span)
        if isinstance(fn.return_type, ArrayType):
            raise self.unsupported("an array return type", fn.span)
        if has_array(fn.return_type) and not self.target.array_returns:
            raise self.unsupported(f"the return type '{fn.return_type}' (a struct holding an array)", fn.span)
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

    def expr_Call(self, e: N.Call):
        fn = self.definition(e.function) or e.function
        return f"{self.namer.of(fn, fn.name)}({', '.join(self.expr(a) for a in e.args)})", P_POST

    # ------------------------------------------------------------------ the entry's arguments in main()
    def build_input(self, t: Type, sem, slots: list) -> str:
        """Constructor of an entry parameter from its input slots (consumed in order)."""
        if isinstance(t, StructType):
            args = [self.build_input(f.type, f.semantic, slots) for f in t.fields]
            return f"{self.gtype(t, t.span)}({', '.join(args)})"
        if isinstance(t, ArrayType):
            if not self.target.array_constructors:
                raise self.unsupported("an array shader input (no array constructors)", slots[0].span)
            span = slots[0].span
            args = [self.build_input(t.elem, None, slots) for _ in range(t.size)]  # an element: 1 slot, or a matrix's
            return f"{self.type_decl(t, span)}({', '.join(args)})"
        if isinstance(t, NumericType) and t.is_matrix and slots and slots[0].part is not None:
            return self.matrix_input(t, slots)
        return self.input_value(slots.pop(0))

    def matrix_input(self, t: NumericType, slots: list) -> str:
        """A matrix input (attribute or varying) built from its registers (consumed) as the HLSL rows."""
        part = slots[0].part
        regs = [self.input_value(slots.pop(0)) for _ in range(t.rows if part.packing == "row_major" else t.cols)]
        if part.packing == "row_major":
            rows = regs
        else:  # register j is HLSL column j: row i gathers component i of each
            rows = [f"vec{t.cols}({', '.join(f'{reg}.{M.SWZ[i]}' for reg in regs)})" if t.cols > 1 else
                    f"{regs[0]}.{M.SWZ[i]}" for i in range(t.rows)]
        if t.rows != t.cols and not self.emulated(t):
            return f"{self.gtype(t, UNKNOWN_SPAN)}({', '.join(rows)})"
        return M.from_rows(rows, t.rows, t.cols)

    def matrix_registers(self, t: NumericType, access: str, packing: str) -> list:
        """The D3D9 registers of the matrix value `access` (a variable): its HLSL rows (row_major) or columns."""
        if packing == "row_major":
            width = M.side(t.rows, t.cols) if self.emulated(t) else t.cols
            return [M.head(f"{access}[{i}]", t.cols, width) for i in range(t.rows)]
        return [f"{M.vec(t.rows)}({', '.join(f'{access}[{i}][{j}]' for i in range(t.rows))})" if t.rows > 1
                else f"{access}[0][{j}]" for j in range(t.cols)]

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
        return [f"{access} = {self.build_input(t, None, slots)};"]

    def scatter_output(self, t: Type, sem, access: str, slots: list) -> list:
        if isinstance(t, NumericType) and t.is_matrix and slots and slots[0].part is not None:
            out = []
            for text in self.matrix_registers(t, access, slots[0].part.packing):
                out += self.store_output(slots.pop(0), text)
            return out
        if isinstance(t, StructType):
            out = []
            for f in t.fields:
                out += self.scatter_output(f.type, f.semantic, f"{access}.{self.namer.of(f, f.name)}", slots)
            return out
        if isinstance(t, ArrayType):
            out = []
            for k in range(t.size):
                out += self.scatter_output(t.elem, None, f"{access}[{k}]", slots)
            return out
        return self.store_output(slots.pop(0), access)
