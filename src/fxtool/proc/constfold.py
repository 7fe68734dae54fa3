"""Constant folding over the typed model: the compile-time value of an expression, when it has one.

Floats fold as SM 2/3 runs them, in float32. Integer constants fold as fxc folds them before they reach the
float32 registers (docs/language.md, "Integer constants"): literals are 32-bit, `+ - *` exact with an int
result beyond 32 bits giving -2^31 and a uint one wrapping, `/` and `%` exact, and the negation of a
non-literal a float32 negation. `constant_locals` gives the locals fxc propagates into their uses."""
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


def const_value(e: N.Expr, known=None):
    """Compile-time value of an expression (Python number/bool or tuple), or None. `known`: Variable -> value of
    the locals whose value is known (constant_locals)."""
    if isinstance(e, N.Literal):
        if not isinstance(e.type, NumericType):
            return None
        return _literal_int(e.value, e.type.base) if _is_int(e.type) and not isinstance(e.value, bool) else e.value
    if isinstance(e, N.Convert) and e.kind == "base":
        v = const_value(e.expr, known)
        if v is None or isinstance(v, tuple):
            return None
        return convert_value(v, getattr(e.expr.type, "base", None), e.type.base)
    if isinstance(e, N.Convert) and e.kind == "splat" and isinstance(e.type, NumericType):
        v = const_value(e.expr, known)
        return None if v is None else (v,) * e.type.components if e.type.components > 1 else v
    if isinstance(e, N.Unary):
        v = const_value(e.operand, known)
        if isinstance(v, (int, float)):
            if e.op == "~":
                return _int32(~_int32(int(v)))
            if e.op == "-" and _is_int(e.type) and not isinstance(v, bool):
                # fxc negates a folded integer as a float32, unwrapped (-16782201 gives -16782200, -(-2^31)
                # gives 2^31); a uint wraps. A literal's sign is part of the literal (`-1u`: lowering folds it)
                v = int(-f32(v))
                return v & 0xFFFFFFFF if e.type.base == "uint" else v
            return _typed(e, -v if e.op == "-" else v if e.op == "+" else not v)
        return None
    if isinstance(e, N.Binary):
        a, b = const_value(e.left, known), const_value(e.right, known)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            if _is_int(e.left.type) and _is_int(e.right.type):
                return _fold_int(e, a, b)
            # float arithmetic folds in float32, as it runs (double stays double)
            single = isinstance(e.type, NumericType) and e.type.base in ("float", "half")
            if single or (isinstance(e.left.type, NumericType) and e.left.type.base in F32_BASES):
                a, b = (f32(a), f32(b)) if not isinstance(a, bool) and not isinstance(b, bool) else (a, b)
            try:
                fn = _OPS.get(e.op)
                if fn:
                    v = _typed(e, fn(a, b))
                elif e.op == "/":
                    v = a / b if e.type.is_float else _typed(e, math.trunc(f32(a / b)))
                elif e.op == "%":  # x - y * trunc(x / y), each step rounded as it runs (runtime.fmod)
                    r = f32 if single else float
                    v = r(a - r(b * math.trunc(r(a / b)))) if e.type.is_float else _typed(e, math.fmod(a, b))
                elif e.op in ("&&", "||"):
                    v = (bool(a) and bool(b)) if e.op == "&&" else (bool(a) or bool(b))
                else:
                    return None
            except (ZeroDivisionError, OverflowError, ValueError):  # fmod(x, 0) is a ValueError
                return None
            return f32(v) if single and isinstance(v, float) else v
        return None
    if isinstance(e, N.VarRef):
        if known is not None and e.var in known:
            return known[e.var]
        if e.var.is_const and "static" in e.var.storage and e.var.init is not None:
            return const_value(e.var.init, known)
        return None
    if isinstance(e, N.Construct):
        return _flat([const_value(a, known) for a in e.args])
    if isinstance(e, (N.Swizzle, N.MatrixSwizzle)):  # `float2(4, 4).y`: an initializer list's flattened part
        v = const_value(e.base, known)
        if v is None:
            return None
        parts = v if isinstance(v, tuple) else (v,)
        if isinstance(e, N.Swizzle):
            picked = [parts[i] if i < len(parts) else None for i in e.indices]
        else:  # a matrix's components are row-major (its constructor's order)
            cols = e.base.type.cols
            picked = [parts[r * cols + c] if r * cols + c < len(parts) else None for r, c in e.elements]
        if None in picked:
            return None
        return picked[0] if len(picked) == 1 else tuple(picked)
    return None


def _is_int(t) -> bool:
    return isinstance(t, NumericType) and t.base in ("int", "uint")


def _literal_int(v: int, base: str) -> int:
    """An integer literal as fxc reads it: 32 bits, an unsuffixed one signed (3000000000 is -1294967296)."""
    return _int32(v) if base == "int" else v & 0xFFFFFFFF


def _int_result(v: int, base: str) -> int:
    """The result of folded integer `+ - *`: a uint wraps to 32 bits; an int beyond 32 bits is
    -2^31, what the x86 double-to-int conversion gives (3000000000 + 3000000000 folds to -2147483648)."""
    if base == "uint":
        return v & 0xFFFFFFFF
    return v if -(1 << 31) <= v < 1 << 31 else -(1 << 31)


def _fold_int(e: N.Binary, a, b):
    """A binary operator on two folded integers: exact (`/` truncated toward zero and `%` with the sign of
    the dividend, neither wrapped: -2147483648 / -1 is 2147483648)."""
    a, b = int(a), int(b)  # a bool operand (converted) is 0 or 1
    base = e.left.type.base
    fn = _OPS.get(e.op)
    if fn is not None:
        v = fn(a, b)
        return v if isinstance(v, bool) else _int_result(v, base)
    if e.op in ("/", "%"):
        if b == 0:
            return None
        q, r = abs(a) // abs(b), abs(a) % abs(b)
        return (q if (a < 0) == (b < 0) else -q) if e.op == "/" else (r if a >= 0 else -r)
    if e.op in ("&", "|", "^", "<<", ">>"):
        return _bitwise(e.op, _int32(a), _int32(b))
    if e.op in ("&&", "||"):
        return (bool(a) and bool(b)) if e.op == "&&" else (bool(a) or bool(b))
    return None


def convert_value(v, frm, to: str):
    """A folded scalar of base `frm` converted to base `to`: between int and uint the value stays (fxc converts
    neither on SM 2/3: 3000000000u as an int is 3e9), an integer to float rounds to float32, a float to an
    integer truncates (cast_scalar)."""
    if to in ("int", "uint") and frm in ("int", "uint") and not isinstance(v, bool):
        return int(v)
    if to in ("float", "half") and frm in ("int", "uint") and not isinstance(v, bool):
        return f32(float(v))
    return cast_scalar(v, to)


def constant_locals(functions) -> dict:
    """Variable -> value of each int or uint local of `functions` that has a constant initializer and is never
    written (assigned, stepped, or passed as an out argument): fxc propagates such values into their uses, so
    they fold there (`int a = 16782201; a + 1` is 16782202, not the float32 16782200 + 1)."""
    known = {}
    for f in functions:
        if f.body is None:
            continue
        written = _written(f.body)
        for v in f.locals:
            if v.init is not None and _is_int(v.type) and v not in written:
                value = static_value(v.init, known)
                if value is not None:
                    known[v] = value
    return known


F32_EXACT = 1 << 24  # every integer up to this magnitude is a float32, and + - * / % of them are exact there


def beyond_float32(e: N.Expr, known=None) -> bool:
    """Does an integer in `e` (a literal, or a folded part with the `known` locals) lie beyond +-2^24, where
    folding exactly and running in float32 registers can differ? Backends emit the folded value only then, so
    the code of other expressions stays as written."""
    for n in N.walk(e):
        if not _is_int(getattr(n, "type", None)):
            continue
        if isinstance(n, N.Literal) and isinstance(n.value, int) and abs(n.value) > F32_EXACT:
            return True
        v = const_value(n, known)
        if any(abs(x) > F32_EXACT for x in (v if isinstance(v, tuple) else (v,)) if isinstance(x, int)):
            return True
    return False


# intrinsics that write their arguments after the first (sincos(x, s, c), modf(x, ip), frexp(x, e))
_OUT_INTRINSICS = ("sincos", "modf", "frexp")


def _written(body) -> set:
    """The variables a function body may change: every variable in an assignment's or ++/--'s target and in
    an out or inout argument (conservative: `a[i] = x` counts `i` too)."""
    out = set()
    for n in N.walk(body):
        if isinstance(n, (N.Assign, N.IncDec)):
            parts = [n.target]
        elif isinstance(n, N.Call):
            parts = [a for p, a in zip(n.function.params, n.args) if p.direction != "in" and a is not None]
        elif isinstance(n, N.IntrinsicCall) and n.name in _OUT_INTRINSICS:
            parts = n.args[1:]
        else:
            continue
        out.update(x.var for part in parts for x in N.walk(part) if isinstance(x, N.VarRef))
    return out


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
    """A result of an operator on floats of integer type (`(int)` of it truncates): a whole number, None if not
    finite; comparisons stay bool."""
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


def static_value(e, known=None):
    """Like const_value, but also folds initializer lists: the flat tuple of an initializer's components."""
    if e is None:
        return None
    if isinstance(e, N.InitList):
        return _flat([static_value(x, known) for x in e.elems])
    if isinstance(e, N.Convert) and e.kind == "base" and isinstance(e.type, NumericType):
        v = static_value(e.expr, known)
        if isinstance(v, tuple):
            vals = tuple(convert_value(x, getattr(e.expr.type, "base", None), e.type.base) for x in v)
            return None if None in vals else vals
    v = const_value(e, known)
    if isinstance(v, (tuple, bool, int, float)):
        return v
    return None
