"""Divisions by zero that fxc finds once it propagates constants: a quotient of constants, locals or statics holding
one constant value, by zero (SM 1-3 have no infinity or NaN constant, so fxc refuses the folded quotient)."""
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


def _bare(e: N.Expr) -> N.Expr:
    while isinstance(e, N.Convert) and e.kind in ("base", "splat") or isinstance(e, N.Unary) and e.op in "+-":
        e = e.expr if isinstance(e, N.Convert) else e.operand  # the sign does not change a zero, nor constness
    return e


def _propagated(e: N.Expr, written: set):
    """The constant value of `e` (through conversions and a sign), a local or static that is never written after
    its declaration replaced by its value (an uninitialized static is 0); None where it has none."""
    e = _bare(e)
    v = const_value(e)
    if v is None and isinstance(e, N.VarRef) and id(e.var) not in written:
        var = e.var
        if var.kind == "local" and var.init is not None:
            v = static_value(var.init)
        elif var.kind == "global" and "static" in var.storage:
            v = 0 if var.init is None else static_value(var.init)
    return v


def zero_division(fn: N.Function) -> N.Binary | None:
    """The first `/` or `%` reachable from entry `fn` whose quotient folds to infinity or NaN once propagated:
    the divisor a variable (a local or static never written after its declaration) holding a zero (in one
    component), the dividend a constant or such a variable. What the suite shows; a varying dividend, or a
    literal zero divisor (`x / 0`, lint's H002), is left alone."""
    nodes = list(reachable_nodes(fn))
    written = _written(nodes)
    for n in nodes:
        if isinstance(n, N.Binary) and n.op in ("/", "%") and isinstance(_bare(n.right), N.VarRef) \
                and _propagated(n.left, written) is not None:
            v = _propagated(n.right, written)
            if v is not None and _has_zero(v):
                return n
    return None
