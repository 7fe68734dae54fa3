"""Type predicates and constant evaluation (array sizes, register indices) shared by the lowerer's seam modules."""
from __future__ import annotations

import dataclasses
import math

from ...ir import nodes as N
from ...ir.types import VOID, ArrayType, NumericType, StructType, Type, leaf_types
from ...proc.constfold import cast_scalar, const_value, f32, static_value


def same_type(a: Type, b: Type) -> bool:
    """Types that convert without a conversion node (a struct only to itself)."""
    if a is b:
        return True
    if isinstance(a, StructType) or isinstance(b, StructType):
        return False
    return a == b


def is_aggregate(t: Type) -> bool:
    """A struct or an array (what flattening casts and constructors split into components)."""
    return isinstance(t, (StructType, ArrayType))


def flat_numeric(t: Type) -> bool:
    """A type made only of numeric leaves (what fxc's flattening casts accept)."""
    return all(isinstance(lt, NumericType) for lt in leaf_types(t))


def leaves_match(frm: Type, to: Type, same_base: bool) -> bool:
    """Leaf by leaf, every leaf of `to` has one in `frm` at its place (`frm` may have more): numeric from numeric
    (of the same base with `same_base`), an object (texture, sampler) from one of its own type."""
    a, b = list(leaf_types(frm)), list(leaf_types(to))
    return len(a) >= len(b) and all(
        (isinstance(x, NumericType) and isinstance(y, NumericType) and (x.base == y.base or not same_base))
        or (not isinstance(x, NumericType) and x == y) for x, y in zip(a, b))


def _component_count(t) -> int | None:
    leaves = list(leaf_types(t)) if is_aggregate(t) else [t]
    return sum(x.components for x in leaves) if all(isinstance(x, NumericType) for x in leaves) else None


def cast_counts_fit(frm, to) -> bool:
    """fxc's explicit casts between an aggregate and a matrix: a matrix source of several rows and columns, or a
    matrix target of several rows, needs the same component count on both sides."""
    a, b = _component_count(frm), _component_count(to)
    if a is None or b is None or a == b:
        return True
    src_matrix = isinstance(frm, NumericType) and frm.rows > 1 and frm.cols > 1
    return not src_matrix and not (isinstance(to, NumericType) and to.rows > 1)


def is_void(t: Type) -> bool:
    return t is VOID


# scalar intrinsics an array size or register index may be computed with (`static const int N = floor(sqrt(17));`)
_FOLDABLE = {"abs": abs, "ceil": math.ceil, "floor": math.floor, "round": round, "trunc": math.trunc,
             "sqrt": math.sqrt, "exp": math.exp, "exp2": lambda x: 2.0 ** x, "log": math.log, "log2": math.log2,
             "pow": lambda x, y: math.pow(abs(x), y),  # D3D9: abs(x) ** y
             "min": min, "max": max, "sin": math.sin, "cos": math.cos, "fmod": math.fmod,
             "rsqrt": lambda x: 1.0 / math.sqrt(x), "saturate": lambda x: min(max(x, 0.0), 1.0),
             "clamp": lambda x, lo, hi: min(max(x, lo), hi), "sign": lambda x: float((x > 0) - (x < 0))}


def _folds(v: N.Variable) -> bool:
    """A constant where a constant is required: a static const, or a const local, with an initializer."""
    return v.is_const and ("static" in v.storage or v.kind == "local") and v.init is not None


def _constant_part(e: N.Expr) -> tuple | None:
    """The flat components of an element, field or swizzle of a static const (`a.m[1]._13_22.y`), or None."""
    if isinstance(e, N.VarRef):
        if not _folds(e.var):
            return None
        flat = static_value(e.var.init)
        return flat if isinstance(flat, tuple) else None if flat is None else (flat,)
    if not isinstance(e, (N.Index, N.Member, N.Swizzle, N.MatrixSwizzle)):
        return None
    base = _constant_part(e.base)
    if base is None:
        return None
    if isinstance(e, N.Index):
        i = constant_value(e.index)
        n = len(list(leaf_types(e.type)))
        if not isinstance(i, (int, float)) or not 0 <= int(i) < len(base) // max(n, 1):
            return None
        return base[int(i) * n:(int(i) + 1) * n]
    if isinstance(e, N.Member):
        start = 0
        for f in e.base.type.fields:
            if f is e.field:
                return base[start:start + len(list(leaf_types(f.type)))]
            start += len(list(leaf_types(f.type)))
        return None
    if isinstance(e, N.Swizzle):
        return tuple(base[i] for i in e.indices) if all(i < len(base) for i in e.indices) else None
    cols = e.base.type.cols
    return tuple(base[r * cols + c] for r, c in e.elements)


def constant_value(e: N.Expr):
    """const_value, also through calls of the scalar intrinsics above and the static consts computed with them
    (fxc folds those where a constant is required: array sizes, register indices). None when not constant."""
    v = const_value(e)
    if v is not None:
        return v
    if isinstance(e, N.IntrinsicCall) and e.name in _FOLDABLE and isinstance(e.type, NumericType) \
            and e.type.is_scalar:
        args = [constant_value(a) for a in e.args]
        if any(not isinstance(a, (int, float)) for a in args):
            return None
        try:
            return cast_scalar(f32(_FOLDABLE[e.name](*args)), e.type.base)
        except (ValueError, OverflowError, ZeroDivisionError):
            return None
    if isinstance(e, N.VarRef) and _folds(e.var):
        return constant_value(e.var.init)
    if isinstance(e, (N.Index, N.Member, N.Swizzle, N.MatrixSwizzle)):
        part = _constant_part(e)
        return part[0] if part is not None and len(part) == 1 else None
    # an operation on folded operands: const_value applies its own rules to literals of the values
    if isinstance(e, N.Convert):
        return _refold(e, expr=e.expr)
    if isinstance(e, N.Unary):
        return _refold(e, operand=e.operand)
    if isinstance(e, N.Binary):
        return _refold(e, left=e.left, right=e.right)
    return None


def _refold(e: N.Expr, **operands):
    literals = {}
    for name, operand in operands.items():
        v = constant_value(operand)
        if not isinstance(v, (int, float)):
            return None
        literals[name] = N.Literal(operand.type, operand.span, v)
    return const_value(dataclasses.replace(e, **literals))


def uniform_vector_index(e: N.Index) -> bool:
    """`v[i]` of a vector with an index that only uniforms decide: fxc cannot unroll it into constant indices."""
    if not (isinstance(e.base.type, NumericType) and e.base.type.is_vector) or const_value(e.index) is not None:
        return False
    reads = [n.var for n in N.walk(e.index) if isinstance(n, N.VarRef)]
    return bool(reads) and all(v.is_uniform for v in reads)


def _counter(e: N.Expr):
    """The variable an expression reads, through base conversions (`(float)i`), or None."""
    while isinstance(e, N.Convert) and e.kind == "base":
        e = e.expr
    return e.var if isinstance(e, N.VarRef) else None


_COMPARE = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
            ">=": lambda a, b: a >= b, "!=": lambda a, b: a != b}
_MIRROR = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "!=": "!="}


def counted_trips(loop: N.For, limit: int) -> int | None:
    """How many times `for (i = a; i < b; i += c)` runs, counting up to `limit`, with a, b, c constants; None for
    any other loop, or one whose body writes the counter or can leave early."""
    init, cond, step = loop.init, loop.cond, loop.step
    if isinstance(init, N.DeclStmt) and len(init.vars) == 1 and init.vars[0].init is not None:
        var, start = init.vars[0], const_value(init.vars[0].init)
    elif isinstance(init, N.ExprStmt) and isinstance(init.expr, N.Assign) and init.expr.op == "=":
        var, start = _counter(init.expr.target), const_value(init.expr.value)
    else:
        return None
    if var is None or not isinstance(start, (int, float)) or isinstance(start, bool):
        return None
    while isinstance(cond, N.Convert) and cond.kind == "base":
        cond = cond.expr
    if not (isinstance(cond, N.Binary) and cond.op in _COMPARE):
        return None
    op, bound = cond.op, const_value(cond.right)
    if _counter(cond.right) is var:
        op, bound = _MIRROR[op], const_value(cond.left)
    elif _counter(cond.left) is not var:
        return None
    if isinstance(step, N.IncDec) and _counter(step.target) is var:
        delta = 1 if step.op == "++" else -1
    elif isinstance(step, N.Assign) and step.op in ("+=", "-=") and _counter(step.target) is var:
        delta = const_value(step.value)
        delta = -delta if step.op == "-=" and isinstance(delta, (int, float)) else delta
    else:
        return None
    if not isinstance(bound, (int, float)) or not isinstance(delta, (int, float)) or not delta:
        return None
    for n in N.walk(loop.body):
        if isinstance(n, (N.Break, N.Return, N.Discard)) or \
                isinstance(n, (N.Assign, N.IncDec)) and _counter(n.target) is var:
            return None
    trips, i = 0, start
    while trips < limit and _COMPARE[op](i, bound):
        trips, i = trips + 1, i + delta
    return trips
