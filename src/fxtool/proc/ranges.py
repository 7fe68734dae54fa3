"""Value-range analysis over the typed model: intervals plus vector-length facts, to find numerical hazards.

Each value is a `Range`: an interval holding every component, bounds on the vector's length, and `top` when
nothing is known (inputs, uniforms, parameters, texture reads). Intervals flow through `saturate`, `dot` of
unit vectors, `normalize`, `length`, `max`/`min`/`clamp`, arithmetic, swizzles, constructors and locals. The
length bounds are what make `normalize(l - n * dot(n, l))` visible: with unit `l`, `n` and a factor that
reaches 1, the triangle inequality only bounds the length below by 0 (it is 0 when `l == n`).

Hazards are recorded only where the analysis shows them: the operand is not `top` and its range contains the
bad value. One pass per function in statement order; loop-carried variables are widened to top before the
loop body, so the cost stays linear in the size of the function.

Calls are analysed in context: at each call of a user function whose arguments have known ranges, the callee
is analysed again with its parameters bound to them (to MAX_CALL_DEPTH nested calls; a context seen before is
not analysed twice), and a hazard found only there is recorded with the chain of calls that reaches it
(`Hazard.via`). Facts on `dot(a, b)` of two locals or parameters (from a condition such as `dot(n, l) < 0.99`,
also through a local `d = dot(n, l)`) travel with the arguments, so a caller's guard reaches the helper.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..ir import nodes as N
from .flow import always_exits
from ..ir.types import NumericType

INF = math.inf


@dataclass(slots=True)
class Range:
    """Treated as immutable (not frozen only because frozen dataclasses construct slowly)."""
    lo: float = -INF
    hi: float = INF
    top: bool = False
    len_lo: float = 0.0  # bounds on the Euclidean length (vectors; for scalars |x|)
    len_hi: float = INF
    zero_if_unknown: bool = False  # 0 is reached only where an unknown input is exactly 0 (`x * x`, `dot(v, v)`)

    @property
    def unit(self) -> bool:
        return self.len_lo == 1.0 and self.len_hi == 1.0 and not self.top

    def contains(self, x: float) -> bool:
        return self.lo <= x <= self.hi

    def __str__(self) -> str:
        return f"[{_num(self.lo)}, {_num(self.hi)}]"


def _num(x: float) -> str:
    if x == INF:
        return "inf"
    if x == -INF:
        return "-inf"
    return f"{x:.6g}"


TOP = Range(top=True)
BOOLS = Range(0.0, 1.0)


def _abs_bounds(lo: float, hi: float) -> tuple:
    if lo <= 0 <= hi:
        return 0.0, max(-lo, hi)
    a, b = abs(lo), abs(hi)
    return min(a, b), max(a, b)


def scalar(lo: float, hi: float, top: bool = False) -> Range:
    if math.isnan(lo) or math.isnan(hi):
        return TOP
    a, b = _abs_bounds(lo, hi)
    return Range(lo, hi, top, a, b)


def vec(lo: float, hi: float, n: int, top: bool = False, len_lo: float = 0.0, len_hi: float = INF) -> Range:
    """A vector of n components in [lo, hi], intersected with the given length bounds."""
    if math.isnan(lo) or math.isnan(hi):
        return TOP
    a, b = _abs_bounds(lo, hi)
    r = math.sqrt(n)
    return Range(lo, hi, top, max(len_lo, a * r if a > 0 else 0.0), min(len_hi, b * r))


def _size(t) -> int:
    return t.size if isinstance(t, NumericType) and not t.is_matrix else 0


def _mul(a: float, b: float) -> float:
    if (a == 0 and math.isinf(b)) or (b == 0 and math.isinf(a)):
        return 0.0
    return a * b


def _imul(a: Range, b: Range) -> tuple:
    ps = [_mul(x, y) for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
    return min(ps), max(ps)


def _key(e):
    """Environment key of a narrowable l-value: a local, `local.xy`, or `local.field`; and `dot(a, b)` of two
    locals or parameters, ordered so that `dot(b, a)` has the same key."""
    if isinstance(e, N.VarRef) and e.var.kind in ("local", "param"):
        return e.var
    if isinstance(e, N.Swizzle) and isinstance(e.base, N.VarRef):
        return (e.base.var, "swizzle", e.indices)
    if isinstance(e, N.Member) and isinstance(e.base, N.VarRef):
        return (e.base.var, e.field.name)
    if isinstance(e, N.IntrinsicCall) and e.name == "dot" and len(e.args) == 2:
        a, b = (_plain_var(x) for x in e.args)
        if a is not None and b is not None and a is not b:
            return _dot_key(a, b)
    return None


def _plain_var(e):
    while isinstance(e, N.Convert) and e.kind == "base":
        e = e.expr
    return e.var if isinstance(e, N.VarRef) and e.var.kind in ("local", "param") else None


def _dot_key(a, b) -> tuple:
    return (a, "dot", b) if id(a) <= id(b) else (b, "dot", a)


def _strip(e):
    while isinstance(e, N.Convert) and e.kind in ("splat", "base"):
        e = e.expr
    return e


def _reflection_normal(e: N.Binary):
    """`n` of the hand-written reflection `2 * dot(v, n) * n - v` (any order of the factors), or None."""
    v = e.right
    left = _strip(e.left)
    if not (isinstance(left, N.Binary) and left.op == "*"):
        return None
    for n, k in ((left.right, left.left), (left.left, left.right)):
        k = _strip(k)
        if not (isinstance(k, N.Binary) and k.op == "*"):
            continue
        for two, d in ((k.left, k.right), (k.right, k.left)):
            two, d = _strip(two), _strip(d)
            if isinstance(two, N.Literal) and two.value == 2 and isinstance(d, N.IntrinsicCall) and d.name == "dot":
                x, y = d.args
                if (same_expr(x, v) and same_expr(y, n)) or (same_expr(x, n) and same_expr(y, v)):
                    return n
    return None


def _mentions(key, var) -> bool:
    return isinstance(key, tuple) and (key[0] is var or (key[1] == "dot" and key[2] is var))


MAX_CALL_DEPTH = 4
MAX_CONTEXTS = 400  # analyses of callees in context per effect (a bound on the cost of deep call trees)


def _zero_if(r: Range, flag: bool) -> Range:
    if not flag or r.top:
        return r
    return Range(r.lo, r.hi, False, r.len_lo, r.len_hi, True)


def same_expr(a, b) -> bool:
    """Structural identity of simple l-value expressions (so `c * c` is known to be a square)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, N.VarRef):
        return a.var is b.var
    if isinstance(a, N.Swizzle):
        return a.indices == b.indices and same_expr(a.base, b.base)
    if isinstance(a, N.Member):
        return a.field is b.field and same_expr(a.base, b.base)
    if isinstance(a, N.Convert):
        return a.kind == b.kind and same_expr(a.expr, b.expr)
    if isinstance(a, N.Literal):
        return a.value == b.value
    return False


@dataclass
class Hazard:
    kind: str  # "normalize" | "divide" | "sqrt" | "rsqrt" | "log" | "acos" | "asin" | "pow"
    node: object  # the call or division
    operand: object  # the offending operand expression
    range: Range
    via: tuple = ()  # the calls (outermost first) whose argument ranges make it reachable; () in any context
    others: int = 0  # how many more call chains reach it


@dataclass
class RangeResult:
    hazards: list = field(default_factory=list)
    ranges: dict = field(default_factory=dict)  # id(expr) -> Range for every expression evaluated


def _loop_written(stmt) -> set:
    out = set()
    for n in N.walk(stmt):
        if isinstance(n, (N.Assign, N.IncDec)):
            t = n.target
            while isinstance(t, (N.Swizzle, N.MatrixSwizzle, N.Member, N.Index)):
                t = t.base
            if isinstance(t, N.VarRef):
                out.add(t.var)
        elif isinstance(n, (N.Call, N.IntrinsicCall)):
            for a in n.args:  # out arguments
                while isinstance(a, (N.Swizzle, N.Member, N.Index)):
                    a = a.base
                if isinstance(a, N.VarRef):
                    out.add(a.var)
        elif isinstance(n, N.DeclStmt):
            out.update(n.vars)
    return out


class _Analyzer:
    def __init__(self, shared=None, depth: int = 0):
        self.result = RangeResult()
        self.env: dict = {}
        self.alias: dict = {}  # local -> the `dot(a, b)` key it was initialised with
        self.depth = depth
        # across the contexts of one analysis: context key -> hazards found there, and a budget
        self.shared = shared if shared is not None else {"seen": {}, "budget": MAX_CONTEXTS}

    def hazard(self, kind, node, operand, r):
        self.result.hazards.append(Hazard(kind, node, operand, r))

    # ---------------------------------------------------------------- statements
    def function(self, fn: N.Function, env=None):
        self.env = dict(env or {})
        self.alias = {}
        if fn.body is not None:
            self.stmt(fn.body)

    def in_context(self, call: N.Call, args: list) -> None:
        """Analyse the callee with its parameters bound to the call's argument ranges; its hazards that need
        this context are recorded with the call."""
        fn = call.function
        if fn.body is None or self.depth >= MAX_CALL_DEPTH:
            return
        env = {}
        for p, a, r in zip(fn.params, call.args, args):
            if p.direction != "out" and not r.top:
                env[p] = r
        params = {id(_plain_var(a)): p for p, a in zip(fn.params, call.args)
                  if p.direction == "in" and _plain_var(a) is not None}
        for k, r in self.env.items():
            if isinstance(k, tuple) and k[1] == "dot" and id(k[0]) in params and id(k[2]) in params:
                env[_dot_key(params[id(k[0])], params[id(k[2])])] = r
        if not env:
            return
        key = (id(fn), tuple(sorted((((id(k), 0) if not isinstance(k, tuple) else (id(k[0]), id(k[2]))),
                                     r.lo, r.hi, r.len_lo, r.len_hi) for k, r in env.items())))
        seen = self.shared["seen"]
        if key not in seen:
            if self.shared["budget"] <= 0:
                return
            self.shared["budget"] -= 1
            sub = _Analyzer(self.shared, self.depth + 1)
            sub.function(fn, env)
            seen[key] = sub.result.hazards
        for h in seen[key]:
            self.result.hazards.append(Hazard(h.kind, h.node, h.operand, h.range, (call,) + h.via))

    def stmt(self, s):
        if isinstance(s, N.Block):
            for x in s.stmts:
                self.stmt(x)
        elif isinstance(s, N.DeclStmt):
            for v in s.vars:
                self.env[v] = self.expr(v.init) if v.init is not None else TOP
                k = _key(v.init) if v.init is not None else None
                if isinstance(k, tuple) and k[1] == "dot":
                    self.alias[v] = k  # a guard on `d = dot(n, l)` is a guard on dot(n, l)
        elif isinstance(s, N.ExprStmt):
            self.expr(s.expr)
        elif isinstance(s, N.If):
            self.expr(s.cond)
            before = dict(self.env)
            self.narrow(s.cond, True)
            self.stmt(s.then)
            after_then = self.env
            self.env = dict(before)
            self.narrow(s.cond, False)
            if s.otherwise is not None:
                self.stmt(s.otherwise)
            if always_exits(s.then) and not (s.otherwise is not None and always_exits(s.otherwise)):
                pass  # only the else path continues (`if (d < 0) discard;` leaves d >= 0)
            elif s.otherwise is not None and always_exits(s.otherwise):
                self.env = after_then
            else:
                self.env = self.join(after_then, self.env)
        elif isinstance(s, (N.For, N.While, N.DoWhile)):
            if isinstance(s, N.For) and s.init is not None:
                self.stmt(s.init)
            for v in _loop_written(s.body) | (_loop_written(N.ExprStmt(s.span, s.step)) if
                                               isinstance(s, N.For) and s.step is not None else set()):
                self.env[v] = TOP
            written = _loop_written(s.body)
            self.env = {k: v for k, v in self.env.items() if not any(_mentions(k, w) for w in written)}
            if s.cond is not None:
                self.expr(s.cond)
            self.stmt(s.body)
            if isinstance(s, N.For) and s.step is not None:
                self.expr(s.step)
        elif isinstance(s, N.Return):
            if s.value is not None:
                self.expr(s.value)

    @staticmethod
    def join(a: dict, b: dict) -> dict:
        out = {}
        for k in a.keys() & b.keys():
            x, y = a[k], b[k]
            if x is y or x == y:
                out[k] = x
            elif x.top or y.top:
                out[k] = TOP
            else:
                out[k] = Range(min(x.lo, y.lo), max(x.hi, y.hi), False, min(x.len_lo, y.len_lo),
                               max(x.len_hi, y.len_hi))
        return out

    def narrow(self, cond, positive: bool):
        """Refine a local's range under `x > k`, `x >= k`, `k < x`... (and `&&` when positive)."""
        if isinstance(cond, N.Binary) and cond.op == "&&" and positive:
            self.narrow(cond.left, True)
            self.narrow(cond.right, True)
            return
        if not (isinstance(cond, N.Binary) and cond.op in ("<", ">", "<=", ">=")):
            return
        op, a, b = cond.op, cond.left, cond.right
        flip = {"<": ">", ">": "<", "<=": ">=", ">=": "<="}
        if _key(a) is None:
            a, b, op = b, a, flip[op]
        key = _key(a)
        if key is None or not isinstance(a.type, NumericType) or not a.type.is_scalar:
            return
        if not positive:
            op = {"<": ">=", ">": "<=", "<=": ">", ">=": "<"}[op]
        k = self.result.ranges.get(id(b)) or self.expr(b)
        if k.top:
            return
        cur = self.result.ranges.get(id(a)) or self.env.get(key, TOP)
        lo, hi = cur.lo, cur.hi
        if op == ">":
            lo = max(lo, math.nextafter(k.lo, INF))
        elif op == ">=":
            lo = max(lo, k.lo)
        elif op == "<":
            hi = min(hi, math.nextafter(k.hi, -INF))
        else:
            hi = min(hi, k.hi)
        if lo <= hi:
            self.env[key] = scalar(lo, hi)
            if key in self.alias:
                self.env[self.alias[key]] = scalar(lo, hi)

    # ---------------------------------------------------------------- expressions
    def expr(self, e) -> Range:
        r = self._expr(e)
        self.result.ranges[id(e)] = r
        return r

    def _expr(self, e) -> Range:
        t = e.type
        n = _size(t)
        if isinstance(e, N.Literal):
            v = e.value
            if isinstance(v, bool):
                v = 1.0 if v else 0.0
            if isinstance(v, (int, float)):
                return scalar(float(v), float(v))
            return TOP
        if isinstance(e, N.VarRef):
            v = e.var
            if v.kind in ("local", "param"):
                return self.env.get(v, TOP)
            if v.kind == "global" and "static" in v.storage and v.is_const and v.init is not None:
                return self.expr(v.init)
            return TOP
        if isinstance(e, N.Member):
            self.expr(e.base)
            if isinstance(e.base, N.VarRef):
                return self.env.get((e.base.var, e.field.name), TOP)
            return TOP
        if isinstance(e, N.Swizzle):
            b = self.expr(e.base)
            k = _key(e)
            if k is not None and k in self.env:
                return self.env[k]  # narrowed by a condition
            if b.top:
                return TOP
            bn = _size(e.base.type)
            if n == bn and sorted(e.indices) == list(range(bn)):
                return b  # a permutation keeps the length
            if n <= 1:
                return scalar(b.lo, b.hi)
            return vec(b.lo, b.hi, n, len_hi=b.len_hi)
        if isinstance(e, N.Convert):
            b = self.expr(e.expr)
            if b.top or not isinstance(t, NumericType) or t.is_matrix:
                return TOP
            if e.kind == "splat":
                return vec(b.lo, b.hi, n) if n > 1 else b
            if e.kind == "truncate":
                return vec(b.lo, b.hi, n, len_hi=b.len_hi) if n > 1 else scalar(b.lo, b.hi)
            if e.kind == "base":
                if t.base == "bool":
                    return BOOLS if n <= 1 else vec(0.0, 1.0, n)
                if t.base in ("int", "uint"):
                    return vec(math.trunc(b.lo) if math.isfinite(b.lo) else b.lo,
                               math.trunc(b.hi) if math.isfinite(b.hi) else b.hi, max(n, 1))
                return b
            return TOP
        if isinstance(e, N.Unary):
            b = self.expr(e.operand)
            if e.op == "-":
                return TOP if b.top else Range(-b.hi, -b.lo, False, b.len_lo, b.len_hi)
            if e.op == "!":
                return BOOLS
            return b if e.op == "+" else TOP
        if isinstance(e, N.Binary):
            return self.binary(e, n)
        if isinstance(e, N.Ternary):
            self.expr(e.cond)
            saved = dict(self.env)
            self.narrow(e.cond, True)
            a = self.expr(e.then)
            self.env = dict(saved)
            self.narrow(e.cond, False)
            b = self.expr(e.otherwise)
            self.env = saved
            if a.top or b.top:
                return TOP
            return Range(min(a.lo, b.lo), max(a.hi, b.hi), False, min(a.len_lo, b.len_lo), max(a.len_hi, b.len_hi))
        if isinstance(e, N.Construct):
            rs = [self.expr(a) for a in e.args]
            if not rs or any(r.top for r in rs) or n == 0:
                return TOP
            # |(a, b, ...)|^2 is the sum of the parts' squared lengths
            lo2 = sum(r.len_lo ** 2 for r in rs)
            hi2 = sum(r.len_hi ** 2 for r in rs)
            return vec(min(r.lo for r in rs), max(r.hi for r in rs), n, len_lo=math.sqrt(lo2),
                       len_hi=math.sqrt(hi2))
        if isinstance(e, N.Assign):
            return self.assign(e)
        if isinstance(e, N.IntrinsicCall):
            return self.intrinsic(e, n)
        if isinstance(e, N.IncDec):
            self.expr(e.target)
            self.invalidate(e.target)
            return TOP
        if isinstance(e, N.Call):
            args = [self.expr(a) for a in e.args]
            self.in_context(e, args)
            for a, p in zip(e.args, e.function.params):
                if p.direction != "in":
                    self.invalidate(a)
            return TOP
        for c in N.children(e):
            self.expr(c)
        return TOP

    def _drop_parts(self, var):
        for k in [k for k in self.env if _mentions(k, var)]:
            del self.env[k]
        self.alias.pop(var, None)

    def invalidate(self, target):
        while isinstance(target, (N.Swizzle, N.MatrixSwizzle, N.Index)):
            target = target.base
        if isinstance(target, N.VarRef):
            self.env[target.var] = TOP
            self._drop_parts(target.var)
        elif isinstance(target, N.Member) and isinstance(target.base, N.VarRef):
            self.env[(target.base.var, target.field.name)] = TOP

    def assign(self, e: N.Assign) -> Range:
        v = self.expr(e.value)
        tgt = e.target
        if e.op != "=":
            old = self.expr(tgt)
            op = e.op[:-1]
            if op == "/":
                self.check_divisor(e, e.value, v)
            v = self.arith(op, old, v, _size(tgt.type), e.target, e.value)
        else:
            for c in N.children(tgt):
                if isinstance(c, N.Expr) and not isinstance(tgt, (N.Swizzle, N.Member)):
                    self.expr(c)
        if isinstance(tgt, N.VarRef):
            self._drop_parts(tgt.var)
            self.env[tgt.var] = v
        elif isinstance(tgt, N.Member) and isinstance(tgt.base, N.VarRef):
            self.env[(tgt.base.var, tgt.field.name)] = v
        else:
            self.invalidate(tgt)
        return v

    # ---------------------------------------------------------------- arithmetic
    def binary(self, e: N.Binary, n: int) -> Range:
        a, b = self.expr(e.left), self.expr(e.right)
        if e.op == "-" and n > 1 and not b.top:
            normal = _reflection_normal(e)
            if normal is not None and self.result.ranges.get(id(normal), TOP).unit:
                return vec(-b.len_hi, b.len_hi, n, len_lo=b.len_lo, len_hi=b.len_hi)  # |2(v.n)n - v| = |v|
        if e.op in ("<", ">", "<=", ">=", "==", "!=", "&&", "||"):
            return BOOLS if n <= 1 else vec(0.0, 1.0, n)
        if e.op in ("/", "%"):
            self.check_divisor(e, e.right, b)
        if e.op == "*" and n > 1 and not (a.top or b.top):
            # scalar * vector arrives as splat(scalar) * vector: |k v| = |k| |v|
            for k_node, v in ((e.left, b), (e.right, a)):
                if isinstance(k_node, N.Convert) and k_node.kind == "splat":
                    k = self.result.ranges.get(id(k_node.expr), TOP)
                    if not k.top:
                        lo, hi = _imul(a, b)
                        klo, khi = _abs_bounds(k.lo, k.hi)
                        return vec(lo, hi, n, len_lo=_mul(klo, v.len_lo), len_hi=_mul(khi, v.len_hi))
        return self.arith(e.op, a, b, n, e.left, e.right)

    def check_divisor(self, node, operand, r: Range):
        if not r.top and r.contains(0.0) and not r.zero_if_unknown:
            self.hazard("divide", node, operand, r)

    def arith(self, op, a: Range, b: Range, n: int, left=None, right=None) -> Range:
        if op == "*" and left is not None and same_expr(left, right):
            m = max(a.lo * a.lo, a.hi * a.hi) if not a.top else INF
            lo = 0.0 if (a.top or a.contains(0.0)) else min(a.lo * a.lo, a.hi * a.hi)
            r = vec(lo, m, n) if n > 1 else scalar(lo, m)
            return _zero_if(r, a.top or a.zero_if_unknown)
        if a.top or b.top:
            return TOP
        if op in ("+", "-"):
            if op == "-":
                b = Range(-b.hi, -b.lo, False, b.len_lo, b.len_hi)
            lo, hi = a.lo + b.lo, a.hi + b.hi
            if math.isnan(lo) or math.isnan(hi):
                return TOP
            if n > 1:
                len_lo = max(0.0, a.len_lo - b.len_hi, b.len_lo - a.len_hi)
                return vec(lo, hi, n, len_lo=len_lo, len_hi=a.len_hi + b.len_hi)
            # a sum of non-negative terms is 0 only where each is
            return _zero_if(scalar(lo, hi), op == "+" and a.lo >= 0 and b.lo >= 0
                            and (a.zero_if_unknown or a.lo > 0) and (b.zero_if_unknown or b.lo > 0))
        if op == "*":
            lo, hi = _imul(a, b)
            z = (a.zero_if_unknown or not a.contains(0.0)) and (b.zero_if_unknown or not b.contains(0.0)) \
                and (a.zero_if_unknown or b.zero_if_unknown)
            if n <= 1:
                return _zero_if(scalar(lo, hi), z)
            if n > 1:
                # component-wise: |a * b| <= |a| |b|, and can be 0 whatever the lengths are
                return vec(lo, hi, n, len_hi=_mul(a.len_hi, b.len_hi))
            return scalar(lo, hi)
        if op == "/":
            if b.contains(0.0):
                return TOP  # reported; do not cascade
            inv = Range(min(1 / b.lo, 1 / b.hi), max(1 / b.lo, 1 / b.hi))
            lo, hi = _imul(a, inv)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        return TOP

    # ---------------------------------------------------------------- intrinsics
    def intrinsic(self, e: N.IntrinsicCall, n: int) -> Range:
        name = e.name
        if name == "dot" and len(e.args) == 2 and same_expr(e.args[0], e.args[1]):
            a = self.expr(e.args[0])
            self.expr(e.args[1])
            return _zero_if(scalar(0.0, INF), True) if a.top else scalar(a.len_lo ** 2, a.len_hi ** 2)
        rs = [self.expr(a) for a in e.args]
        if name == "saturate":
            r = rs[0]
            lo, hi = (0.0, 1.0) if r.top else (min(max(r.lo, 0.0), 1.0), min(max(r.hi, 0.0), 1.0))
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name in ("max", "min"):
            a, b = rs
            if a.top and b.top:
                return TOP
            if name == "max":
                lo, hi = max(a.lo, b.lo), max(a.hi, b.hi)
            else:
                lo, hi = min(a.lo, b.lo), min(a.hi, b.hi)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name == "clamp":
            x, a, b = rs
            if a.top or b.top:
                return TOP
            lo = min(max(x.lo, a.lo), b.lo)
            hi = min(max(x.hi, a.hi), b.hi)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name == "abs":
            r = rs[0]
            if r.top:
                return TOP
            lo, hi = _abs_bounds(r.lo, r.hi)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name == "dot":
            a, b = rs
            k = _key(e)
            if k is not None and k in self.env:
                return self.env[k]  # narrowed by a condition, here or at a call site
            if a.top or b.top:
                return TOP
            p = _mul(a.len_hi, b.len_hi)
            return scalar(-p, p)
        if name == "length":
            r = rs[0]
            return TOP if r.top else scalar(r.len_lo, r.len_hi)
        if name == "normalize":
            r = rs[0]
            if not r.top and r.len_lo <= 0.0:
                self.hazard("normalize", e, e.args[0], r)
            return vec(-1.0, 1.0, n, len_lo=1.0, len_hi=1.0) if n > 1 else scalar(-1.0, 1.0)
        if name in ("sqrt", "rsqrt", "log", "log2", "log10"):
            r = rs[0]
            bad = (r.lo < 0.0) if name == "sqrt" else (r.lo < 0.0 or (r.lo <= 0.0 and not r.zero_if_unknown))
            if not r.top and bad:
                self.hazard(name if name in ("sqrt", "rsqrt") else "log", e, e.args[0], r)
            if r.top or r.hi < 0:
                return TOP
            if name == "sqrt":
                lo, hi = math.sqrt(max(r.lo, 0.0)), math.sqrt(r.hi)
                return _zero_if(vec(lo, hi, n) if n > 1 else scalar(lo, hi), r.zero_if_unknown)
            return TOP
        if name in ("acos", "asin"):
            r = rs[0]
            if not r.top and (r.lo < -1.0 or r.hi > 1.0):
                self.hazard(name, e, e.args[0], r)
            lo, hi = (0.0, math.pi) if name == "acos" else (-math.pi / 2, math.pi / 2)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name == "pow":
            b, x = rs
            if not b.top and b.lo < 0.0:
                self.hazard("pow", e, e.args[0], b)
            if not b.top and not x.top and 0.0 <= b.lo and b.hi <= 1.0 and x.lo >= 0.0:
                return vec(0.0, 1.0, n) if n > 1 else scalar(0.0, 1.0)
            return TOP
        if name == "rcp":
            self.check_divisor(e, e.args[0], rs[0])
            return TOP
        if name in ("sin", "cos"):
            return vec(-1.0, 1.0, n) if n > 1 else scalar(-1.0, 1.0)
        if name in ("frac", "step", "smoothstep"):
            return vec(0.0, 1.0, n) if n > 1 else scalar(0.0, 1.0)
        if name == "lerp":
            a, b, s = rs
            if a.top or b.top or s.top or s.lo < 0.0 or s.hi > 1.0:
                return TOP
            return vec(min(a.lo, b.lo), max(a.hi, b.hi), n) if n > 1 else scalar(min(a.lo, b.lo), max(a.hi, b.hi))
        if name in ("floor", "ceil", "round", "trunc"):
            r = rs[0]
            if r.top:
                return TOP
            f = getattr(math, {"round": "floor", "trunc": "floor"}.get(name, name))
            lo = f(r.lo) if math.isfinite(r.lo) else r.lo
            hi = math.ceil(r.hi) if math.isfinite(r.hi) else r.hi
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name in ("sincos", "modf", "frexp"):
            for i in (1, 2) if name == "sincos" else (1,):
                if i < len(e.args):
                    self.invalidate(e.args[i])
        return TOP


def analyze_function(fn: N.Function) -> RangeResult:
    a = _Analyzer()
    a.function(fn)
    return a.result


def analyze(effect: N.Effect) -> RangeResult:
    """Ranges and hazards of every defined function (each analysed on its own: parameters are unknown), and
    the hazards that calls make reachable (see the module's docstring): one per operation, with the first
    call chain in effect order."""
    a = _Analyzer()
    for fn in effect.functions:
        if fn.body is not None:
            a.function(fn)
    out, first = [], {}
    # a hazard found without a context needs no call to explain it: those first
    for h in sorted(a.result.hazards, key=lambda h: bool(h.via)):
        k = (id(h.node), h.kind)
        if k not in first:
            first[k] = h
            out.append(h)
        elif h.via and first[k].via:
            first[k].others += 1
    order = {id(h): i for i, h in enumerate(a.result.hazards)}
    a.result.hazards = sorted(out, key=lambda h: order[id(h)])
    return a.result
