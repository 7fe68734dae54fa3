"""The range analysis proper: one pass over each function in statement order, calls analysed in context, and
the hazards it finds (see the package's docstring)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ...ir import nodes as N
from ...ir.types import NumericType
from ..flow import always_exits
from .interval import BOOLS, INF, TOP, Range, abs_bounds, mul, product_bounds, scalar, vec, zero_if
from .shapes import (dot_key, env_key, loop_written, mentions, plain_var, reflection_normal, same_expr,
                     vector_size)

MAX_CALL_DEPTH = 4
_FLIPPED = {"<": ">", ">": "<", "<=": ">=", ">=": "<="}  # `k < x` is `x > k`
_NEGATED = {"<": ">=", ">": "<=", "<=": ">", ">=": "<"}  # the else branch of `x < k` has `x >= k`
MAX_CONTEXTS = 400  # analyses of callees in context per effect (a bound on the cost of deep call trees)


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


class _Analyzer:
    def __init__(self, shared=None, depth: int = 0):
        self.result = RangeResult()
        self.env: dict = {}
        self.alias: dict = {}  # local -> the `dot(a, b)` key it was initialised with
        self.depth = depth
        # across the contexts of one analysis: context key -> hazards found there, and a budget
        self.shared = shared if shared is not None else {"seen": {}, "budget": MAX_CONTEXTS, "literals": {}}
        self.literals = self.shared["literals"]  # float -> its Range, across the contexts of one analysis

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
        params = {id(plain_var(a)): p for p, a in zip(fn.params, call.args)
                  if p.direction == "in" and plain_var(a) is not None}
        for k, r in self.env.items():
            if isinstance(k, tuple) and k[1] == "dot" and id(k[0]) in params and id(k[2]) in params:
                env[dot_key(params[id(k[0])], params[id(k[2])])] = r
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
        f = _STMT_KINDS.get(type(s))
        if f is not None:  # break, continue and discard change no range
            f(self, s)

    def _block(self, s):
        for x in s.stmts:
            self.stmt(x)

    def _decl(self, s):
        for v in s.vars:
            self.env[v] = self.expr(v.init) if v.init is not None else TOP
            k = env_key(v.init) if v.init is not None else None
            if isinstance(k, tuple) and k[1] == "dot":
                self.alias[v] = k  # a guard on `d = dot(n, l)` is a guard on dot(n, l)

    def _expr_stmt(self, s):
        self.expr(s.expr)

    def _if(self, s):
        self.expr(s.cond)
        before = dict(self.env)
        self.narrow(s.cond, True)
        self.stmt(s.then)
        after_then = self.env
        self.env = before  # (its only use: no copy needed)
        self.narrow(s.cond, False)
        if s.otherwise is not None:
            self.stmt(s.otherwise)
        else_exits = s.otherwise is not None and always_exits(s.otherwise)
        if always_exits(s.then) and not else_exits:
            pass  # only the else path continues (`if (d < 0) discard;` leaves d >= 0)
        elif else_exits:
            self.env = after_then
        else:
            self.env = self.join(after_then, self.env)

    def _loop(self, s):
        is_for = type(s) is N.For
        if is_for and s.init is not None:
            self.stmt(s.init)
        written = loop_written(s.body)
        for v in written | (loop_written(s.step) if is_for and s.step is not None else set()):
            self.env[v] = TOP
        if written:  # drop the facts on parts of what the loop writes (shapes.mentions, one set lookup per key)
            self.env = {k: v for k, v in self.env.items()
                        if not (isinstance(k, tuple) and (k[0] in written or (k[1] == "dot" and k[2] in written)))}
        else:
            self.env = dict(self.env)
        if s.cond is not None:
            self.expr(s.cond)
        self.stmt(s.body)
        if is_for and s.step is not None:
            self.expr(s.step)

    def _return(self, s):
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
        key = env_key(a)
        if key is None:
            a, b, op = b, a, _FLIPPED[op]
            key = env_key(a)
        if key is None or not isinstance(a.type, NumericType) or not a.type.is_scalar:
            return
        if not positive:
            op = _NEGATED[op]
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
        return _EXPR_KINDS.get(type(e), _Analyzer._other)(self, e)

    def _literal(self, e) -> Range:
        v = e.value
        if isinstance(v, bool):
            v = 1.0 if v else 0.0
        if isinstance(v, (int, float)):
            v = float(v)
            if v == 0.0:  # 0.0 and -0.0 are one dict key but two ranges
                return scalar(v, v)
            known = self.literals.get(v)
            if known is None:
                known = self.literals[v] = scalar(v, v)  # a Range is never changed: one per value is shared
            return known
        return TOP

    def _var_ref(self, e) -> Range:
        v = e.var
        if v.kind in ("local", "param"):
            return self.env.get(v, TOP)
        if v.kind == "global" and "static" in v.storage and v.is_const and v.init is not None:
            return self.expr(v.init)
        return TOP

    def _member(self, e) -> Range:
        self.expr(e.base)
        if isinstance(e.base, N.VarRef):
            return self.env.get((e.base.var, e.field.name), TOP)
        return TOP

    def _swizzle(self, e) -> Range:
        b = self.expr(e.base)
        k = env_key(e)
        if k is not None and k in self.env:
            return self.env[k]  # narrowed by a condition
        if b.top:
            return TOP
        n = vector_size(e.type)
        bn = vector_size(e.base.type)
        if n == bn and sorted(e.indices) == list(range(bn)):
            return b  # a permutation keeps the length
        if n <= 1:
            return scalar(b.lo, b.hi)
        return vec(b.lo, b.hi, n, len_hi=b.len_hi)

    def _convert(self, e) -> Range:
        t = e.type
        b = self.expr(e.expr)
        if b.top or not isinstance(t, NumericType) or t.is_matrix:
            return TOP
        n = t.size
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

    def _unary(self, e) -> Range:
        b = self.expr(e.operand)
        if e.op == "-":
            return TOP if b.top else Range(-b.hi, -b.lo, False, b.len_lo, b.len_hi)
        if e.op == "!":
            return BOOLS
        return b if e.op == "+" else TOP

    def _ternary(self, e) -> Range:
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

    def _construct(self, e) -> Range:
        rs = [self.expr(a) for a in e.args]
        n = vector_size(e.type)
        if not rs or any(r.top for r in rs) or n == 0:
            return TOP
        # |(a, b, ...)|^2 is the sum of the parts' squared lengths
        lo2 = sum(r.len_lo ** 2 for r in rs)
        hi2 = sum(r.len_hi ** 2 for r in rs)
        return vec(min(r.lo for r in rs), max(r.hi for r in rs), n, len_lo=math.sqrt(lo2),
                   len_hi=math.sqrt(hi2))

    def _inc_dec(self, e) -> Range:
        self.expr(e.target)
        self.invalidate(e.target)
        return TOP

    def _call(self, e) -> Range:
        args = [self.expr(a) for a in e.args]
        self.in_context(e, args)
        for a, p in zip(e.args, e.function.params):
            if p.direction != "in":
                self.invalidate(a)
        return TOP

    def _other(self, e) -> Range:
        for c in N.children(e):
            self.expr(c)
        return TOP

    def _drop_parts(self, var):
        for k in [k for k in self.env if mentions(k, var)]:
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
            v = self.arith(op, old, v, vector_size(tgt.type), e.target, e.value)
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
    def binary(self, e: N.Binary) -> Range:
        n = vector_size(e.type)
        a, b = self.expr(e.left), self.expr(e.right)
        if e.op == "-" and n > 1 and not b.top:
            normal = reflection_normal(e)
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
                        lo, hi = product_bounds(a, b)
                        klo, khi = abs_bounds(k.lo, k.hi)
                        return vec(lo, hi, n, len_lo=mul(klo, v.len_lo), len_hi=mul(khi, v.len_hi))
        return self.arith(e.op, a, b, n, e.left, e.right)

    def check_divisor(self, node, operand, r: Range):
        if not r.top and r.contains(0.0) and not r.zero_if_unknown:
            self.hazard("divide", node, operand, r)

    def arith(self, op, a: Range, b: Range, n: int, left=None, right=None) -> Range:
        if op == "*" and left is not None and same_expr(left, right):
            m = max(a.lo * a.lo, a.hi * a.hi) if not a.top else INF
            lo = 0.0 if (a.top or a.contains(0.0)) else min(a.lo * a.lo, a.hi * a.hi)
            r = vec(lo, m, n) if n > 1 else scalar(lo, m)
            return zero_if(r, a.top or a.zero_if_unknown)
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
            return zero_if(scalar(lo, hi), op == "+" and a.lo >= 0 and b.lo >= 0
                            and (a.zero_if_unknown or a.lo > 0) and (b.zero_if_unknown or b.lo > 0))
        if op == "*":
            lo, hi = product_bounds(a, b)
            z = (a.zero_if_unknown or not a.contains(0.0)) and (b.zero_if_unknown or not b.contains(0.0)) \
                and (a.zero_if_unknown or b.zero_if_unknown)
            if n <= 1:
                return zero_if(scalar(lo, hi), z)
            if n > 1:
                # component-wise: |a * b| <= |a| |b|, and can be 0 whatever the lengths are
                return vec(lo, hi, n, len_hi=mul(a.len_hi, b.len_hi))
            return scalar(lo, hi)
        if op == "/":
            if b.contains(0.0):
                return TOP  # reported; do not cascade
            inv = Range(min(1 / b.lo, 1 / b.hi), max(1 / b.lo, 1 / b.hi))
            lo, hi = product_bounds(a, inv)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        return TOP

    # ---------------------------------------------------------------- intrinsics
    def intrinsic(self, e: N.IntrinsicCall) -> Range:
        n = vector_size(e.type)
        name = e.name
        if name == "dot" and len(e.args) == 2 and same_expr(e.args[0], e.args[1]):
            a = self.expr(e.args[0])
            self.expr(e.args[1])
            return zero_if(scalar(0.0, INF), True) if a.top else scalar(a.len_lo ** 2, a.len_hi ** 2)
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
            lo, hi = abs_bounds(r.lo, r.hi)
            return vec(lo, hi, n) if n > 1 else scalar(lo, hi)
        if name == "dot":
            a, b = rs
            k = env_key(e)
            if k is not None and k in self.env:
                return self.env[k]  # narrowed by a condition, here or at a call site
            if a.top or b.top:
                return TOP
            p = mul(a.len_hi, b.len_hi)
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
                return zero_if(vec(lo, hi, n) if n > 1 else scalar(lo, hi), r.zero_if_unknown)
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



# statement kind -> its method
_STMT_KINDS = {
    N.Block: _Analyzer._block, N.DeclStmt: _Analyzer._decl, N.ExprStmt: _Analyzer._expr_stmt, N.If: _Analyzer._if,
    N.For: _Analyzer._loop, N.While: _Analyzer._loop, N.DoWhile: _Analyzer._loop, N.Return: _Analyzer._return,
}
# expression kind -> its method (the kinds are final classes: a lookup by type is an isinstance chain's answer)
_EXPR_KINDS = {
    N.Literal: _Analyzer._literal, N.VarRef: _Analyzer._var_ref, N.Member: _Analyzer._member,
    N.Swizzle: _Analyzer._swizzle, N.Convert: _Analyzer._convert, N.Unary: _Analyzer._unary,
    N.Binary: _Analyzer.binary, N.Ternary: _Analyzer._ternary, N.Construct: _Analyzer._construct,
    N.Assign: _Analyzer.assign, N.IntrinsicCall: _Analyzer.intrinsic, N.IncDec: _Analyzer._inc_dec,
    N.Call: _Analyzer._call,
}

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
