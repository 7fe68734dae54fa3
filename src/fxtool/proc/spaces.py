"""Space data-flow analysis: the coordinate space of each vector and the transform of each matrix, from names.

The seed's convention makes spaces checkable: `pos_world` is in world space, `object_to_clip` maps object to
clip space, and `mul(x_a, a_to_b)` is in space `b` (`mul(a_to_b, x_a)` too when the file uses column vectors).
Spaces flow through locals, struct fields, swizzles, casts and function returns. The analysis records three
kinds of finding: "matrix" (a matrix applied to a vector of another space), "store" (a value stored under a
name of another space) and "mix" (arithmetic mixing two spaces). One pass per function, in statement order.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..ir import nodes as N
from ..ir.types import NumericType

DEFAULT_SPACES = ("object", "world", "view", "clip", "tangent", "screen", "texture")

# Standard matrix semantics and the transform each implies (from, to).
SEMANTIC_TRANSFORMS = {
    "WORLD": ("object", "world"), "VIEW": ("world", "view"), "PROJECTION": ("view", "clip"),
    "WORLDVIEW": ("object", "view"), "VIEWPROJECTION": ("world", "clip"),
    "WORLDVIEWPROJECTION": ("object", "clip"),
    "WORLDINVERSE": ("world", "object"), "VIEWINVERSE": ("view", "world"), "PROJECTIONINVERSE": ("clip", "view"),
    "WORLDVIEWINVERSE": ("view", "object"), "VIEWPROJECTIONINVERSE": ("clip", "world"),
    "WORLDVIEWPROJECTIONINVERSE": ("clip", "object"),
}

_MATRIX_NAME = re.compile(r"(?:^|_)([a-z]+)_to_([a-z]+)(?:_?\d+(?:x\d+)?)?$")
_SPACE_SUFFIX = re.compile(r"_([a-z]+)\d*$")
_PRESERVE = frozenset("normalize saturate abs frac floor ceil round trunc ddx ddy fwidth".split())
_SAME_SPACE_ARGS = {"reflect": (0, 1), "refract": (0, 1), "lerp": (0, 1), "min": (0, 1), "max": (0, 1),
                    "clamp": (0, 1, 2), "cross": (0, 1), "faceforward": (0, 1, 2)}
_SCALAR_PAIR = frozenset(["dot", "distance"])


def name_space(name: str, spaces=DEFAULT_SPACES) -> str | None:
    """The space a name declares by its suffix (`pos_world` → world, `light_view2` → view), or None."""
    m = _SPACE_SUFFIX.search(name.lower())
    return m.group(1) if m and m.group(1) in spaces else None


def matrix_transform(name: str, spaces=DEFAULT_SPACES) -> tuple | None:
    """(from, to) of a matrix named `<from>_to_<to>` (`object_to_world3x3` too); a part that is not a known
    space is None, so `bone_to_object` is (None, "object")."""
    m = _MATRIX_NAME.search(name.lower())
    if not m:
        return None
    a, b = m.group(1), m.group(2)
    a, b = (a if a in spaces else None), (b if b in spaces else None)
    return (a, b) if (a or b) else None


@dataclass
class SpaceFinding:
    kind: str  # "matrix" | "store" | "mix"
    node: object  # the expression the finding is about
    message: str


@dataclass
class SpaceResult:
    findings: list = field(default_factory=list)
    column_vectors: bool = False
    space_of: dict = field(default_factory=dict)  # id(expr) -> space, for every vector expression with one
    returns: dict = field(default_factory=dict)  # id(Function) -> space of its return value
    # id(unsuffixed local, parameter or struct field) -> (it, {space or None of each value stored in it})
    stores: dict = field(default_factory=dict)
    # id(parameter) -> (it, {space or None of each argument passed to it})
    call_args: dict = field(default_factory=dict)
    # id(unsuffixed local, parameter or struct field) -> (it, space): every value it holds is in that space
    inferred: dict = field(default_factory=dict)


def _is_constant(e) -> bool:
    while isinstance(e, N.Convert):
        e = e.expr
    if isinstance(e, N.Literal):
        return True
    if isinstance(e, N.Construct):
        return all(_is_constant(a) for a in e.args)
    if isinstance(e, N.Unary):
        return _is_constant(e.operand)
    return False


def _is_scalar_operand(e) -> bool:
    if isinstance(e, N.Convert) and e.kind == "splat":
        return True
    return isinstance(e.type, NumericType) and e.type.is_scalar


def _is_vector(t) -> bool:
    return isinstance(t, NumericType) and t.rows == 0 and t.cols > 0  # NumericType.is_vector, without the property


def _is_matrix(t) -> bool:
    return isinstance(t, NumericType) and t.rows > 0


_PREC = {"||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6, "<": 7, ">": 7, "<=": 7, ">=": 7,
         "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10}


def expr_text(e, limit: int = 60) -> str:
    """HLSL-like text of a model expression for messages (implicit conversions are not shown)."""
    s = _text(e, 0)
    return s if len(s) <= limit else s[:limit - 3] + "..."


def _fmt_num(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        r = repr(v)
        return r[:-2] if r.endswith(".0") else r
    return str(v)


def _text(e, prec: int) -> str:
    if isinstance(e, N.Literal):
        return _fmt_num(e.value)
    if isinstance(e, N.VarRef):
        return e.var.name
    if isinstance(e, N.Member):
        return f"{_text(e.base, 99)}.{e.field.name}"
    if isinstance(e, N.Swizzle):
        return f"{_text(e.base, 99)}.{e.text or ''.join('xyzw'[i] for i in e.indices)}"
    if isinstance(e, N.MatrixSwizzle):
        return f"{_text(e.base, 99)}.{e.text}"
    if isinstance(e, N.Index):
        return f"{_text(e.base, 99)}[{_text(e.index, 0)}]"
    if isinstance(e, N.Convert):
        inner = _text(e.expr, prec if not e.explicit else 11)
        return f"({e.type}){inner}" if e.explicit else inner
    if isinstance(e, N.Unary):
        return f"{e.op}{_text(e.operand, 11)}"
    if isinstance(e, N.Binary):
        p = _PREC.get(e.op, 0)
        s = f"{_text(e.left, p)} {e.op} {_text(e.right, p + 1)}"
        return f"({s})" if p < prec else s
    if isinstance(e, N.Ternary):
        s = f"{_text(e.cond, 1)} ? {_text(e.then, 0)} : {_text(e.otherwise, 0)}"
        return f"({s})" if prec > 0 else s
    if isinstance(e, N.Assign):
        return f"{_text(e.target, 0)} {e.op} {_text(e.value, 0)}"
    if isinstance(e, (N.IntrinsicCall, N.Call)):
        name = e.name if isinstance(e, N.IntrinsicCall) else e.function.name
        return f"{name}({', '.join(_text(a, 0) for a in e.args)})"
    if isinstance(e, N.Construct):
        return f"{e.type}({', '.join(_text(a, 0) for a in e.args)})"
    return "..."


_describe = expr_text


class _Analyzer:
    def __init__(self, effect: N.Effect, spaces, seeds=None):
        self.effect = effect
        self.spaces = tuple(spaces)
        self.seeds = seeds or {}  # id(parameter or struct field) -> space known from outside the function
        self.result = SpaceResult()
        self.env: dict = {}  # unsuffixed local (or (local, field name)) -> space
        self.tenv: dict = {}  # unsuffixed matrix local -> (from, to)
        self.ret_spaces: list = []
        self._declared: dict = {}  # name -> name_space(name): a regular expression per name, not per reference
        self._transforms: dict = {}  # id(Variable) -> (it, var_transform(it))

    # ---------------------------------------------------------------- names
    def declared_space(self, name: str) -> str | None:
        try:
            return self._declared[name]
        except KeyError:
            sp = self._declared[name] = name_space(name, self.spaces)
            return sp

    def var_transform(self, var: N.Variable) -> tuple | None:
        known = self._transforms.get(id(var))
        if known is not None and known[0] is var:
            return known[1]
        t = matrix_transform(var.name, self.spaces)
        if t is None and var.semantic is not None:
            t = SEMANTIC_TRANSFORMS.get(var.semantic.name)
        self._transforms[id(var)] = (var, t)
        return t

    def record(self, key, space) -> None:
        """A value of `space` (None: unknown) is stored in an unsuffixed local, parameter or struct field."""
        self.result.stores.setdefault(id(key), (key, set()))[1].add(space)

    def finding(self, kind, node, message):
        self.result.findings.append(SpaceFinding(kind, node, message))

    # ---------------------------------------------------------------- column-vector detection
    def detect_convention(self, functions, bodies):
        row = col = 0
        for fn in functions:
            if fn.body is None:
                continue
            for n in bodies[id(fn)] if id(fn) in bodies else N.walk(fn.body):
                if isinstance(n, N.IntrinsicCall) and n.name == "mul" and len(n.args) == 2:
                    a, b = n.args
                    if _is_vector(a.type) and _is_matrix(b.type) and self._static_transform(b):
                        row += 1
                    elif _is_matrix(a.type) and _is_vector(b.type) and self._static_transform(a):
                        col += 1
        self.result.column_vectors = col > row

    def _static_transform(self, e) -> tuple | None:
        while isinstance(e, N.Convert):
            e = e.expr
        if isinstance(e, N.VarRef):
            return self.var_transform(e.var)
        if isinstance(e, N.Member):
            return matrix_transform(e.field.name, self.spaces)
        return None

    # ---------------------------------------------------------------- functions and statements
    def run(self, functions, bodies):
        self.detect_convention(functions, bodies)
        for fn in functions:
            if fn.body is None:
                continue
            self.env, self.tenv, self.ret_spaces = {}, {}, []
            for p in fn.params:
                if id(p) in self.seeds:
                    self.env[p] = self.seeds[id(p)]
            self.stmt(fn.body)
            spaces = set(self.ret_spaces)
            if len(spaces) == 1 and None not in spaces:
                self.result.returns[id(fn)] = spaces.pop()
        return self.result

    def stmt(self, s):
        kind = type(s)  # the node kinds are final classes: `type(s) is K` is `isinstance(s, K)`
        if kind is N.Block:
            for x in s.stmts:
                self.stmt(x)
        elif kind is N.DeclStmt:
            for v in s.vars:
                if v.init is not None:
                    self.store_var(v, v.init, v.span)
        elif kind is N.ExprStmt:
            self.expr(s.expr)
        elif kind is N.If:
            self.expr(s.cond)
            before = dict(self.env), dict(self.tenv)
            self.stmt(s.then)
            after_then = self.env, self.tenv
            self.env, self.tenv = before  # (their only use: no copies needed)
            if s.otherwise is not None:
                self.stmt(s.otherwise)
            self.env = {k: v for k, v in self.env.items() if after_then[0].get(k) == v}
            self.tenv = {k: v for k, v in self.tenv.items() if after_then[1].get(k) == v}
        elif kind is N.For:
            if s.init is not None:
                self.stmt(s.init)
            if s.cond is not None:
                self.expr(s.cond)
            self.stmt(s.body)
            if s.step is not None:
                self.expr(s.step)
        elif kind is N.While or kind is N.DoWhile:
            self.expr(s.cond)
            self.stmt(s.body)
        elif kind is N.Return:
            if s.value is not None:
                self.ret_spaces.append(self.expr(s.value))

    # ---------------------------------------------------------------- stores
    def store_var(self, var: N.Variable, value, span_node):
        if _is_matrix(var.type):
            t = self.transform(value)
            want = matrix_transform(var.name, self.spaces)
            if want and t and want != t and None not in want and None not in t:
                self.finding("store", value, f"'{_describe(value)}' maps {t[0]} to {t[1]} space but is stored "
                                             f"in '{var.name}'")
            if want is None:
                self.tenv[var] = t
            return
        sp = self.expr(value)
        want = self.declared_space(var.name) if _is_vector(var.type) else None
        if want and sp and want != sp:
            self.finding("store", value, f"{sp}-space value '{_describe(value)}' stored in '{var.name}'")
        if want is None and _is_vector(var.type):
            self.record(var, sp)
        if want is None:
            if sp is None:
                self.env.pop(var, None)
            else:
                self.env[var] = sp

    def assign(self, e: N.Assign):
        target = e.target
        base = target
        while isinstance(base, (N.Swizzle, N.Index)) and not isinstance(base, N.Member):
            if isinstance(base, N.Index):
                self.expr(base.index)
            base = base.base
        if isinstance(base, N.VarRef) and base is target and e.op == "=":
            self.store_var(base.var, e.value, e)
            return self.space_ref(base)
        sp = self.expr(e.value)
        if isinstance(base, N.Member):
            self.expr(base.base)
        name = base.var.name if isinstance(base, N.VarRef) else base.field.name if isinstance(base, N.Member) else None
        if name is None or not (_is_vector(base.type) or _is_vector(target.type)):
            return sp
        want = self.declared_space(name)
        if want is None and _is_vector(base.type) and (e.op in ("=", "+=", "-=") or _is_vector(e.value.type)):
            # a scalar component store (`v.w = 1`) or scaling (`v *= k`) keeps what the vector holds
            if _is_vector(target.type) or e.op != "=":
                self.record(base.var if isinstance(base, N.VarRef) else base.field, sp)
        if want is None and isinstance(base, N.Member) and isinstance(base.base, N.VarRef) and e.op == "=" \
                and base is target:
            key = (base.base.var, base.field.name)
            if sp is None:
                self.env.pop(key, None)
            else:
                self.env[key] = sp
            return sp
        if want is None and isinstance(base, N.VarRef):
            want = self.env.get(base.var)
        if want and sp and want != sp:
            if e.op == "=":
                self.finding("store", e.value, f"{sp}-space value '{_describe(e.value)}' stored in "
                                               f"'{_describe(target)}'")
            elif e.op in ("+=", "-="):
                self.finding("mix", e, f"'{e.op}' mixes {want} space ('{_describe(target)}') and {sp} space "
                                       f"('{_describe(e.value)}')")
        return want or sp

    # ---------------------------------------------------------------- expressions
    def space_ref(self, e) -> str | None:
        if isinstance(e, N.VarRef):
            if not _is_vector(e.var.type):
                return None
            return self.declared_space(e.var.name) or self.env.get(e.var)
        return None

    def expr(self, e) -> str | None:
        sp = _EXPR_KINDS.get(type(e), _Analyzer._other)(self, e)
        if sp is not None:
            self.result.space_of[id(e)] = sp
        return sp

    def _mix(self, node, a, b, sa, sb, what="mixes"):
        if sa and sb and sa != sb:
            self.finding("mix", node, f"'{_describe(node)}' {what} {sa} space ('{_describe(a)}') and "
                                      f"{sb} space ('{_describe(b)}')")

    def _literal(self, e) -> None:
        return None

    def _member(self, e) -> str | None:
        self.expr(e.base)
        if not _is_vector(e.type):
            return None
        sp = self.declared_space(e.field.name)
        if sp is None and isinstance(e.base, N.VarRef):
            sp = self.env.get((e.base.var, e.field.name))
        return sp or self.seeds.get(id(e.field))

    def _swizzle(self, e) -> str | None:
        sp = self.expr(e.base)
        return sp if _is_vector(e.type) else None

    def _convert(self, e) -> str | None:
        sp = self.expr(e.expr)
        return sp if _is_vector(e.type) else None

    def _index(self, e) -> str | None:
        self.expr(e.index)
        sp = self.expr(e.base)
        return sp if _is_vector(e.type) and _is_vector(e.base.type) else None

    def _unary(self, e) -> str | None:
        return self.expr(e.operand)

    def _binary(self, e) -> str | None:
        sa, sb = self.expr(e.left), self.expr(e.right)
        if e.op in ("+", "-", "*", "/"):
            if _is_vector(e.left.type) and _is_vector(e.right.type):
                self._mix(e, e.left, e.right, sa, sb)
            if not _is_vector(e.type):
                return None
            if e.op in ("+", "-") and (_is_constant(e.left) or _is_constant(e.right)):
                return None  # an affine remap (`pos_clip.xy * 0.5 + 0.5`) leaves the space
            if e.op == "/" and not _is_constant(e.right) and _is_scalar_operand(e.right):
                return None  # division by a varying scalar is a projection (`v.xy / v.z`)
            return sa or sb
        return None

    def _ternary(self, e) -> str | None:
        self.expr(e.cond)
        sa, sb = self.expr(e.then), self.expr(e.otherwise)
        self._mix(e, e.then, e.otherwise, sa, sb, "selects between")
        return sa or sb

    def _construct(self, e) -> str | None:
        sps = [self.expr(a) for a in e.args]
        vec_args = [(a, s) for a, s in zip(e.args, sps) if _is_vector(a.type)]
        if len(vec_args) == 1 and vec_args[0][0] is e.args[0] and _is_vector(e.type):
            return vec_args[0][1]
        return None

    def _call(self, e) -> str | None:
        for a, p in zip(e.args, e.function.params):
            sa = self.expr(a)
            if p.direction in ("out", "inout"):
                root = a
                while isinstance(root, (N.Swizzle, N.Index)):
                    root = root.base
                if isinstance(root, N.VarRef) and _is_vector(root.type) and not self.declared_space(root.var.name):
                    self.record(root.var, None)
                elif isinstance(root, N.Member) and _is_vector(root.type):
                    self.record(root.field, None)
            if p.direction != "out" and _is_vector(p.type):
                self.result.call_args.setdefault(id(p), (p, set()))[1].add(sa)
            want = self.declared_space(p.name) if _is_vector(p.type) else None
            if want and sa and want != sa and p.direction != "out":
                self.finding("store", a, f"{sa}-space value '{_describe(a)}' passed as '{p.name}' of "
                                         f"'{e.function.name}'")
        return self.result.returns.get(id(e.function)) if _is_vector(e.type) else None

    def _other(self, e) -> str | None:
        for c in N.children(e):
            self.expr(c)
        return None

    def intrinsic(self, e: N.IntrinsicCall) -> str | None:
        name = e.name
        if name == "mul" and len(e.args) == 2:
            a, b = e.args
            if _is_vector(a.type) and _is_matrix(b.type):
                return self.apply(e, b, a)
            if _is_matrix(a.type) and _is_vector(b.type):
                if self.result.column_vectors:
                    return self.apply(e, a, b)
                self.transform(a)
                self.expr(b)
                return None
            self.expr(a)
            self.expr(b)
            return None
        sps = [self.expr(a) for a in e.args]
        if name in _PRESERVE:
            return sps[0] if sps and _is_vector(e.type) else None
        if name in _SAME_SPACE_ARGS:
            idx = [i for i in _SAME_SPACE_ARGS[name] if i < len(e.args) and _is_vector(e.args[i].type)]
            known = [(e.args[i], sps[i]) for i in idx if sps[i]]
            for (a, sa), (b, sb) in zip(known, known[1:]):
                self._mix(e, a, b, sa, sb)
            return known[0][1] if known and _is_vector(e.type) else None
        if name in _SCALAR_PAIR and len(e.args) == 2:
            self._mix(e, e.args[0], e.args[1], sps[0], sps[1])
        return None

    def apply(self, call, matrix, vector) -> str | None:
        t = self.transform(matrix)
        sv = self.expr(vector)
        if t is None:
            return None
        frm, to = t
        if frm and sv and frm != sv:
            self.finding("matrix", call, f"'{_describe(matrix)}' maps {frm} space but is applied to "
                                         f"{sv}-space '{_describe(vector)}'")
        return to

    def transform(self, e) -> tuple | None:
        """(from, to) of a matrix expression, or None."""
        if isinstance(e, N.Convert):
            return self.transform(e.expr)
        if isinstance(e, N.VarRef):
            t = self.var_transform(e.var)
            return t if t is not None else self.tenv.get(e.var)
        if isinstance(e, N.Member):
            self.expr(e.base)
            return matrix_transform(e.field.name, self.spaces)
        if isinstance(e, N.IntrinsicCall) and e.name == "mul" and len(e.args) == 2 \
                and _is_matrix(e.args[0].type) and _is_matrix(e.args[1].type):
            ta, tb = self.transform(e.args[0]), self.transform(e.args[1])
            if self.result.column_vectors:
                ta, tb = tb, ta
            if ta and tb:
                if ta[1] and tb[0] and ta[1] != tb[0]:
                    self.finding("matrix", e, f"matrix product maps to {ta[1]} space, then applies a matrix "
                                              f"from {tb[0]} space")
                    return None
                return (ta[0], tb[1])
            return None
        if isinstance(e, N.Assign):
            self.assign(e)
            return None
        for c in N.children(e):
            self.expr(c)
        return None



# expression kind -> its method (the kinds are final classes: a lookup by type is an isinstance chain's answer)
_EXPR_KINDS = {
    N.Literal: _Analyzer._literal, N.VarRef: _Analyzer.space_ref, N.Member: _Analyzer._member,
    N.Swizzle: _Analyzer._swizzle, N.Convert: _Analyzer._convert, N.Index: _Analyzer._index, N.Unary: _Analyzer._unary,
    N.Assign: _Analyzer.assign, N.Binary: _Analyzer._binary, N.Ternary: _Analyzer._ternary,
    N.Construct: _Analyzer._construct, N.IntrinsicCall: _Analyzer.intrinsic, N.Call: _Analyzer._call,
}

def analyze(effect: N.Effect, spaces=DEFAULT_SPACES, links=(), entries=frozenset(), bodies=None) -> SpaceResult:
    """Run the space analysis over every defined function (callees first, so returns flow to callers).

    It also infers the space of unsuffixed vectors (`result.inferred`): a local, parameter or struct field
    every stored value of which is in one space. Parameters of functions that are not entry points (ids in
    `entries`) take the space that every call passes; `links` are (output, input) pairs of a pass (a vertex
    shader's output and the pixel shader's input under the same semantic: struct fields or parameters), and
    the input takes the output's space. These spaces from outside a function need a second run, which gives
    the inferred spaces only: the findings are the first run's. `bodies`: reach.body_nodes (or body_scan_nodes:
    the scans here read only calls, variable references and intrinsic calls) of the effect's functions, where
    the caller has them."""
    from .reach import body_nodes, call_order
    bodies = body_nodes(effect.functions) if bodies is None else bodies
    order = call_order([f for f in effect.functions if f.body is not None], bodies)
    result = _Analyzer(effect, spaces).run(order, bodies)
    seeds: dict = {}
    for _ in range(3):  # spaces from call sites and links can feed each other: a few rounds reach them
        new = _seeds(result, links, entries, spaces)
        if new == seeds:
            break
        seeds = new
        later = _Analyzer(effect, spaces, seeds).run(order, bodies)
        later.findings = result.findings
        result = later
    result.inferred = _single_spaces(result, seeds, spaces)
    return result


def _single(values):
    return next(iter(values)) if len(values) == 1 and None not in values else None


def _seeds(result: SpaceResult, links, entries, spaces) -> dict:
    out = {}
    for pid, (p, args) in result.call_args.items():
        sp = _single(args)
        if sp is not None and pid not in entries and name_space(p.name, spaces) is None:
            out[pid] = sp
    known = _single_spaces(result, out, spaces)
    for src, dst in links:
        if isinstance(src, N.Function):
            sp = result.returns.get(id(src))
        else:
            sp = known.get(id(src), (None, None))[1] or name_space(src.name, spaces)
        if sp is not None and name_space(dst.name, spaces) is None:
            out[id(dst)] = sp
    return out


def _single_spaces(result: SpaceResult, seeds: dict, spaces) -> dict:
    out = {}
    for kid, (key, stored) in result.stores.items():
        values = set(stored)
        if kid in seeds:
            values.add(seeds[kid])
        elif getattr(key, "kind", None) == "param":
            values.add(None)  # it also holds what it was called with
        sp = _single(values)
        if sp is not None:
            out[kid] = (key, sp)
    for kid, sp in seeds.items():
        if kid not in result.stores:
            out[kid] = (None, sp)
    return out
