"""Which parts of each global a shader's code reads: paths to the fields, elements and components that reach a
use, followed back through local copies (`float4x2 c = a; c[0].x` reads one column of `a`), as fxc's SM 1-3
register allocation sees them after optimisation (proc.reflect.d3d9_constant_registers)."""
from __future__ import annotations

from ..ir import nodes as N
from ..ir.types import ArrayType, NumericType
from .constfold import const_value

# A path is a tuple of steps from a value to a part of it: ("f", name) a struct field, ("i", k) an array
# element (k None: any, a dynamic index), ("m", row, col) a numeric component (a vector's k is (0, k)). The
# empty path is the whole value.
WHOLE = frozenset({()})
_COMPONENTWISE = frozenset("+ - * / % < > <= >= == != && ||".split())


def read_paths(functions) -> dict:
    """Variable -> the set of paths of it that the bodies of `functions` read (globals and locals alike)."""
    r = _Reads()
    for f in functions:
        if f.body is not None:
            r.body(f.body)
    r.settle()
    return {v: paths for v, paths in r.needs.items() if paths}


def input_read(slot, reads: dict) -> bool:
    """Whether an entry's code reads input slot `slot` (proc.interface.Slot of an `in` parameter), given the
    entry's `read_paths`: some part of its parameter read at, inside or around the slot's field path. fxc leaves
    an input the code never reads out of the shader's input declaration (as GLSL's linker drops the attribute), so
    the application need not feed it. An out or inout parameter's slot counts as read."""
    if slot.param is None or slot.param.direction != "in":
        return True
    path = tuple(("f", f.name) for f in slot.fields)
    return any(r[:len(path)] == path[:len(r)] for r in reads.get(slot.param, ()))


def _components(t) -> frozenset:
    """Every component path of a numeric value."""
    rows, cols = (t.rows, t.cols) if t.is_matrix else (1, t.cols if t.is_vector else 1)
    return frozenset((("m", r, c),) for r in range(rows) for c in range(cols))


def _index(e) -> int | None:
    k = const_value(e)
    return k if isinstance(k, int) and not isinstance(k, bool) else None


class _Reads:
    def __init__(self):
        self.needs: dict = {}  # Variable -> set of paths read
        self.defs: dict = {}  # local Variable -> the expressions assigned to it whole (`c = a`, `float4x2 c = a`)
        self.pending: dict = {}  # local Variable -> paths not yet followed into its definitions

    def body(self, body):
        for n in N.walk(body):
            if isinstance(n, N.DeclStmt):
                for v in n.vars:
                    if v.init is not None:
                        self.define(v, v.init)
            elif isinstance(n, N.Stmt):
                for c in N.children(n):
                    if isinstance(c, N.Expr):
                        self.root(c)

    def root(self, e):
        """An expression evaluated for its effect or used whole (a condition, a return value)."""
        if isinstance(e, N.Assign):
            self.assign(e)
        else:
            self.need(e, WHOLE)

    def define(self, v, value):
        self.defs.setdefault(v, []).append(value)
        if self.needs.get(v):
            self.need(value, frozenset(self.needs[v]))

    def assign(self, a):
        t = a.target
        if a.op == "=" and isinstance(t, N.VarRef) and t.var.kind == "local":
            self.define(t.var, a.value)
            return
        self.need(a.value, WHOLE)  # a part written, a compound operation, a global: the value whole
        self.need(t, WHOLE)  # its indices, and what a compound assignment reads

    def settle(self):
        while self.pending:
            v, paths = self.pending.popitem()
            for value in self.defs.get(v, ()):
                self.need(value, paths)

    def need(self, e, paths):
        """`paths` of the value of `e` are read."""
        if not paths:
            return
        if isinstance(e, N.VarRef):
            have = self.needs.setdefault(e.var, set())
            new = set(paths) - have
            if new:
                have |= new
                if e.var.kind == "local":
                    self.pending.setdefault(e.var, set()).update(new)
            return
        t = e.type
        if isinstance(e, N.Member):
            self.need(e.base, frozenset((("f", e.field.name),) + p for p in paths))
        elif isinstance(e, N.Index):
            self.need(e.index, WHOLE)
            self.need(e.base, self.index_paths(e, paths))
        elif isinstance(e, N.Swizzle) and isinstance(e.base.type, NumericType) and not e.base.type.is_matrix:
            if e.base.type.is_scalar:
                self.need(e.base, WHOLE)
            else:
                self.need(e.base, frozenset((("m", 0, e.indices[k]),) for k in self.picked(t, paths)))
        elif isinstance(e, N.MatrixSwizzle):
            self.need(e.base, frozenset((("m",) + tuple(e.elements[k]),) for k in self.picked(t, paths)))
        elif isinstance(e, N.Binary) and e.op == ",":
            self.root(e.left)
            self.need(e.right, paths)
        elif isinstance(e, N.Binary) and e.op in _COMPONENTWISE and self.same_shape(t, e.left.type, e.right.type):
            self.need(e.left, paths)
            self.need(e.right, paths)
        elif isinstance(e, N.Unary):
            self.need(e.operand, paths)
        elif isinstance(e, N.Ternary):
            self.need(e.cond, WHOLE)
            self.need(e.then, paths)
            self.need(e.otherwise, paths)
        elif isinstance(e, N.Convert) and e.kind == "base":
            self.need(e.expr, paths)
        elif isinstance(e, N.Convert) and e.kind == "truncate" and isinstance(t, NumericType) \
                and isinstance(e.expr.type, NumericType) and t.is_matrix == e.expr.type.is_matrix:
            self.need(e.expr, _components(t) if () in paths else paths)  # the kept components, where they were
        elif isinstance(e, N.Assign):
            self.assign(e)
            self.need(e.target, paths)
        else:  # a call, constructor, splat, cast, ...: every operand whole
            for c in N.children(e):
                self.root(c) if isinstance(c, N.Assign) else self.need(c, WHOLE)

    @staticmethod
    def same_shape(*types) -> bool:
        return all(isinstance(t, NumericType) for t in types) and len({(t.rows, t.cols) for t in types}) == 1

    @staticmethod
    def picked(t, paths) -> list:
        """The component numbers of a vector (or scalar) value that `paths` read."""
        if () in paths:
            return list(range(t.cols if isinstance(t, NumericType) and t.is_vector else 1))
        return sorted({p[0][2] for p in paths if p and p[0][0] == "m"})

    def index_paths(self, e, paths) -> frozenset:
        """The paths of an indexed value that reading `paths` of one element (a row, a component) reads."""
        bt, k = e.base.type, _index(e.index)
        if isinstance(bt, ArrayType):
            return frozenset((("i", k if k is not None and 0 <= k < (bt.size or 0) else None),) + p for p in paths)
        if not isinstance(bt, NumericType) or bt.is_scalar:
            return WHOLE
        if bt.is_matrix:
            rows = [k] if k is not None and 0 <= k < bt.rows else range(bt.rows)
            cols = self.picked(e.type, paths)
            return frozenset((("m", r, c),) for r in rows for c in cols)
        return frozenset({(("m", 0, k),)}) if k is not None and 0 <= k < bt.cols else WHOLE
