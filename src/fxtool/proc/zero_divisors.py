"""Divisions by zero that fxc finds once it propagates constants: a divisor that is a local or static holding one
constant value (SM 1-3 have no infinity or NaN constant, so fxc refuses the folded quotient)."""
from __future__ import annotations

from ..ir import nodes as N
from .constfold import const_value, static_value


def reachable_nodes(fn: N.Function, done=None):
    """Every node of `fn` and of the functions it calls, each function once."""
    done = set() if done is None else done
    if id(fn) in done or fn.body is None:
        return
    done.add(id(fn))
    for n in N.walk(fn.body):
        yield n
        if isinstance(n, N.Call):
            yield from reachable_nodes(n.function, done)


def _root(e: N.Expr):
    """The variable an l-value writes (`a.b[i].xy` -> a), or None."""
    while isinstance(e, (N.Index, N.Member, N.Swizzle, N.MatrixSwizzle, N.Convert)):
        e = e.base if isinstance(e, (N.Index, N.Member, N.Swizzle, N.MatrixSwizzle)) else e.expr
    return e.var if isinstance(e, N.VarRef) else None


def _written(nodes) -> set:
    """ids of the variables some node assigns, steps or passes to an out/inout parameter."""
    out = set()
    for n in nodes:
        targets = []
        if isinstance(n, (N.Assign, N.IncDec)):
            targets.append(n.target)
        elif isinstance(n, N.Call):
            targets += [a for p, a in zip(n.function.params, n.args) if p.direction in ("out", "inout")]
        out.update(id(v) for v in map(_root, targets) if v is not None)
    return out


def _has_zero(v) -> bool:
    return any(x == 0 and not isinstance(x, bool) for x in (v if isinstance(v, tuple) else (v,)))


def zero_division(fn: N.Function) -> N.Binary | None:
    """The first `/` or `%` reachable from entry `fn` whose divisor is zero once the locals and statics that
    are never written after their declaration are replaced by their values (an uninitialized static is 0)."""
    nodes = list(reachable_nodes(fn))
    written = _written(nodes)
    for n in nodes:
        if not (isinstance(n, N.Binary) and n.op in ("/", "%")):
            continue
        d = n.right
        while isinstance(d, N.Convert) and d.kind in ("base", "splat") or isinstance(d, N.Unary) and d.op in "+-":
            d = d.expr if isinstance(d, N.Convert) else d.operand
        v = const_value(d)
        if v is None and isinstance(d, N.VarRef) and id(d.var) not in written:
            var = d.var
            if var.kind == "local" and var.init is not None:
                v = static_value(var.init)
            elif var.kind == "global" and "static" in var.storage:
                v = 0 if var.init is None else static_value(var.init)
        if v is not None and _has_zero(v):
            return n
    return None
