"""Constant folding over the typed model: the compile-time value of an expression, when it has one."""
from __future__ import annotations

import math
import operator as op
import struct

from ..ir import nodes as N
from ..ir.types import NumericType

_OPS = {"+": op.add, "-": op.sub, "*": op.mul, "<": op.lt, ">": op.gt, "<=": op.le, ">=": op.ge,
        "==": op.eq, "!=": op.ne}


def cast_scalar(v, base: str):
    """A Python number/bool converted as HLSL converts to `base` (integers are 32-bit and wrap), or None
    for an infinite or NaN float converted to an integer (no defined value: left to run time)."""
    if base == "bool":
        return bool(v)
    if base in ("int", "uint"):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        return _wrap(int(v), base)
    return float(v)


def _wrap(v: int, base: str) -> int:
    v &= 0xFFFFFFFF
    return v - (1 << 32) if base == "int" and v >= 1 << 31 else v


def _int_div(a: int, b: int) -> int:
    """C's integer division: the quotient truncated toward zero."""
    q = abs(a) // abs(b)
    return q if (a < 0) == (b < 0) else -q


def f32(x: float) -> float:
    """`x` rounded to float32, as SM 2/3 hardware holds every value (beyond the float32 range: infinity)."""
    try:
        return struct.unpack("f", struct.pack("f", x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def const_value(e: N.Expr):
    """Compile-time value of an expression (Python number/bool or tuple), or None."""
    if isinstance(e, N.Literal):
        return None if not isinstance(e.type, NumericType) else e.value
    if isinstance(e, N.Convert) and e.kind == "base":
        v = const_value(e.expr)
        if v is None or isinstance(v, tuple):
            return None
        return cast_scalar(v, e.type.base)
    if isinstance(e, N.Convert) and e.kind == "splat" and isinstance(e.type, NumericType):
        v = const_value(e.expr)
        return None if v is None else (v,) * e.type.components if e.type.components > 1 else v
    if isinstance(e, N.Unary):
        v = const_value(e.operand)
        if isinstance(v, (int, float)):
            return _typed(e, -v if e.op == "-" else v if e.op == "+" else (not v) if e.op == "!" else ~int(v))
        return None
    if isinstance(e, N.Binary):
        a, b = const_value(e.left), const_value(e.right)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            # float arithmetic folds in float32, as it runs (double stays double); `%` has the sign of the
            # dividend (fmod), integer `/` truncates toward zero
            single = isinstance(e.type, NumericType) and e.type.base in ("float", "half")
            if single or (isinstance(e.left.type, NumericType) and e.left.type.base in ("float", "half")):
                a, b = (f32(a), f32(b)) if not isinstance(a, bool) and not isinstance(b, bool) else (a, b)
            try:
                fn = _OPS.get(e.op)
                if fn:
                    v = _typed(e, fn(a, b))
                elif e.op == "/":
                    v = a / b if e.type.is_float else _typed(e, _int_div(int(a), int(b)))
                elif e.op == "%":  # C's remainder: the sign of the dividend (fmod for floats)
                    v = math.fmod(a, b) if e.type.is_float else _typed(e, int(a) - int(b) * _int_div(int(a), int(b)))
                elif e.op in ("&&", "||"):
                    v = (bool(a) and bool(b)) if e.op == "&&" else (bool(a) or bool(b))
                else:
                    return None
            except (ZeroDivisionError, OverflowError, ValueError):  # fmod(x, 0) is a ValueError
                return None
            return f32(v) if single and isinstance(v, float) else v
        return None
    if isinstance(e, N.VarRef) and e.var.is_const and "static" in e.var.storage and e.var.init is not None:
        return const_value(e.var.init)
    if isinstance(e, N.Construct):
        return _flat([const_value(a) for a in e.args])
    return None


def _typed(e: N.Expr, v):
    """An integer result wrapped to the expression's 32-bit type (comparisons stay bool)."""
    base = getattr(e.type, "base", None)
    return _wrap(int(v), base) if base in ("int", "uint") and not isinstance(v, bool) else v


def _flat(vals):
    """The components of constant parts in order, or None if one part is not constant."""
    if any(v is None for v in vals):
        return None
    flat = []
    for v in vals:
        flat.extend(v if isinstance(v, tuple) else (v,))
    return tuple(flat)


def static_value(e):
    """Like const_value, but also folds initializer lists: the flat tuple of an initializer's components."""
    if e is None:
        return None
    if isinstance(e, N.InitList):
        return _flat([static_value(x) for x in e.elems])
    if isinstance(e, N.Convert) and e.kind == "base" and isinstance(e.type, NumericType):
        v = static_value(e.expr)
        if isinstance(v, tuple):
            vals = tuple(cast_scalar(x, e.type.base) for x in v)
            return None if None in vals else vals
    v = const_value(e)
    if isinstance(v, (tuple, bool, int, float)):
        return v
    return None
