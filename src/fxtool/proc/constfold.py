"""Constant folding over the typed model: the compile-time value of an expression, when it has one.

Folding gives what SM 2/3 run time gives (docs/language.md): every value is a float32, `int` and `uint` included
(whole numbers that round above 2^24 and never wrap); only the bitwise operators work on 32-bit integers."""
from __future__ import annotations

import math
import operator as op
import struct

from ..ir import nodes as N
from ..ir.types import NumericType

F32_BASES = ("float", "half", "int", "uint")
_OPS = {"+": op.add, "-": op.sub, "*": op.mul, "<": op.lt, ">": op.gt, "<=": op.le, ">=": op.ge,
        "==": op.eq, "!=": op.ne}


def cast_scalar(v, base: str):
    """A Python number/bool converted as SM 2/3 converts to `base`: an int or uint is the float32 value
    truncated toward zero (a Python int, never wrapped); None for an infinite or NaN value converted to an
    integer (left to run time)."""
    if base == "bool":
        return bool(v)
    if base in ("int", "uint"):
        return _whole(v)
    return float(v)


def _whole(v):
    """`v` as an SM 2/3 integer: float32, truncated toward zero; None where that is infinite or NaN."""
    x = f32(float(v))
    return int(x) if math.isfinite(x) else None


def _int32(v: int) -> int:
    """The two's-complement 32-bit value of an integer (the bitwise operators, SM 4 integers)."""
    v &= 0xFFFFFFFF
    return v - (1 << 32) if v >= 1 << 31 else v


def f32(x: float) -> float:
    """`x` rounded to float32, as SM 2/3 hardware holds every value (beyond the float32 range: infinity)."""
    try:
        return struct.unpack("f", struct.pack("f", x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def const_value(e: N.Expr):
    """Compile-time value of an expression (Python number/bool or tuple), or None."""
    if isinstance(e, N.Literal):
        if not isinstance(e.type, NumericType):
            return None
        return _whole(e.value) if e.type.base in ("int", "uint") and not isinstance(e.value, bool) else e.value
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
            if e.op == "~":
                return _typed(e, ~_int32(int(v)))
            return _typed(e, -v if e.op == "-" else v if e.op == "+" else not v)
        return None
    if isinstance(e, N.Binary):
        a, b = const_value(e.left), const_value(e.right)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            # arithmetic folds in float32, as it runs, ints included (double stays double); `%` has the sign of
            # the dividend (fmod), integer `/` truncates the float quotient toward zero
            single = isinstance(e.type, NumericType) and e.type.base in ("float", "half")
            if single or (isinstance(e.left.type, NumericType) and e.left.type.base in F32_BASES):
                a, b = (f32(a), f32(b)) if not isinstance(a, bool) and not isinstance(b, bool) else (a, b)
            try:
                fn = _OPS.get(e.op)
                if fn:
                    v = _typed(e, fn(a, b))
                elif e.op == "/":
                    v = a / b if e.type.is_float else _typed(e, math.trunc(f32(a / b)))
                elif e.op == "%":  # the sign of the dividend (fmod, exact: ints too)
                    v = math.fmod(a, b) if e.type.is_float else _typed(e, math.fmod(a, b))
                elif e.op in ("&", "|", "^", "<<", ">>"):
                    v = _typed(e, _bitwise(e.op, _int32(int(a)), _int32(int(b))))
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


def dword_value(e: N.Expr):
    """The value of a render-state or annotation expression: a literal (through conversions and a sign) as
    written, since the effect framework keeps DWORDs exact; anything else folds as const_value does."""
    x, sign = e, 1
    while isinstance(x, N.Convert) and x.kind == "base" or isinstance(x, N.Unary) and x.op in "+-":
        if isinstance(x, N.Unary):
            sign = -sign if x.op == "-" else sign
            x = x.operand
        else:
            x = x.expr
    if isinstance(x, N.Literal) and isinstance(x.value, int) and not isinstance(x.value, bool) \
            and isinstance(e.type, NumericType) and e.type.base in ("int", "uint"):
        return sign * x.value
    return const_value(e)


def _typed(e: N.Expr, v):
    """An integer result as SM 2/3 holds it: a whole float32 (comparisons stay bool); None if not finite."""
    base = getattr(e.type, "base", None)
    return _whole(v) if base in ("int", "uint") and not isinstance(v, bool) else v


def _bitwise(op: str, a: int, b: int) -> int:
    if op in ("<<", ">>"):
        b &= 31
        return _int32(a << b) if op == "<<" else a >> b
    return {"&": a & b, "|": a | b, "^": a ^ b}[op]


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
