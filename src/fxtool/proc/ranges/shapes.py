"""Expression shapes the range analysis recognises: narrowable l-values and their keys, structural identity,
the hand-written reflection, and the variables a loop writes."""
from __future__ import annotations

from ...ir import nodes as N
from ...ir.types import NumericType


def vector_size(t) -> int:
    """Components of a scalar (1) or vector type, else 0 (NumericType.size, read from the fields)."""
    return (t.cols or 1) if isinstance(t, NumericType) and t.rows == 0 else 0


def env_key(e):
    """Environment key of a narrowable l-value: a local, `local.xy`, or `local.field`; and `dot(a, b)` of two
    locals or parameters, ordered so that `dot(b, a)` has the same key."""
    if isinstance(e, N.VarRef) and e.var.kind in ("local", "param"):
        return e.var
    if isinstance(e, N.Swizzle) and isinstance(e.base, N.VarRef):
        return (e.base.var, "swizzle", e.indices)
    if isinstance(e, N.Member) and isinstance(e.base, N.VarRef):
        return (e.base.var, e.field.name)
    if isinstance(e, N.IntrinsicCall) and e.name == "dot" and len(e.args) == 2:
        a, b = (plain_var(x) for x in e.args)
        if a is not None and b is not None and a is not b:
            return dot_key(a, b)
    return None


def plain_var(e):
    while isinstance(e, N.Convert) and e.kind == "base":
        e = e.expr
    return e.var if isinstance(e, N.VarRef) and e.var.kind in ("local", "param") else None


def dot_key(a, b) -> tuple:
    return (a, "dot", b) if id(a) <= id(b) else (b, "dot", a)


def strip_conversions(e):
    while isinstance(e, N.Convert) and e.kind in ("splat", "base"):
        e = e.expr
    return e


def reflection_normal(e: N.Binary):
    """`n` of the hand-written reflection `2 * dot(v, n) * n - v` (any order of the factors), or None."""
    v = e.right
    left = strip_conversions(e.left)
    if not (isinstance(left, N.Binary) and left.op == "*"):
        return None
    for n, k in ((left.right, left.left), (left.left, left.right)):
        k = strip_conversions(k)
        if not (isinstance(k, N.Binary) and k.op == "*"):
            continue
        for two, d in ((k.left, k.right), (k.right, k.left)):
            two, d = strip_conversions(two), strip_conversions(d)
            if isinstance(two, N.Literal) and two.value == 2 and isinstance(d, N.IntrinsicCall) and d.name == "dot":
                x, y = d.args
                if (same_expr(x, v) and same_expr(y, n)) or (same_expr(x, n) and same_expr(y, v)):
                    return n
    return None


def mentions(key, var) -> bool:
    return isinstance(key, tuple) and (key[0] is var or (key[1] == "dot" and key[2] is var))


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


def loop_written(stmt) -> set:
    """The variables a loop's body (or its step, an expression) assigns, passes as an argument or declares."""
    out = set()
    for n in N.walk_list(stmt):
        kind = type(n)  # the node kinds are final classes: `type(n) is K` is `isinstance(n, K)`
        if kind is N.Assign or kind is N.IncDec:
            t = n.target
            while isinstance(t, (N.Swizzle, N.MatrixSwizzle, N.Member, N.Index)):
                t = t.base
            if isinstance(t, N.VarRef):
                out.add(t.var)
        elif kind is N.Call or kind is N.IntrinsicCall:
            for a in n.args:  # out arguments
                while isinstance(a, (N.Swizzle, N.Member, N.Index)):
                    a = a.base
                if isinstance(a, N.VarRef):
                    out.add(a.var)
        elif kind is N.DeclStmt:
            out.update(n.vars)
    return out
