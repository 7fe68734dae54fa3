"""The SM 2/3 intrinsic function table: which intrinsics exist, their parameter kinds and result types.

`resolve(name, arg_types)` returns (param_types, result_type, out_params) or raises LookupError with a
message. Parameter types are what each argument must be converted to; the lowering inserts the conversions.
"""
from __future__ import annotations

from .types import BOOL, FLOAT, FLOAT4, VOID, NumericType, SamplerType, Type, matrix, vector

# Component-wise float functions of one argument: T -> T (ints are converted to float).
FLOAT_UNARY = frozenset("""sin cos tan asin acos atan sinh cosh tanh exp exp2 log log2 log10 sqrt rsqrt
    frac floor ceil round trunc saturate ddx ddy fwidth degrees radians rcp ddx_coarse ddx_fine ddy_coarse
    ddy_fine""".split())
# Component-wise of one argument that keep int types.
ANY_UNARY = frozenset(["abs"])
FLOAT_BINARY = frozenset("atan2 pow fmod step ldexp".split())
ANY_BINARY = frozenset("min max".split())
FLOAT_TERNARY = frozenset("lerp smoothstep mad fma".split())
ANY_TERNARY = frozenset(["clamp"])
BOOL_UNARY = frozenset("isnan isinf isfinite".split())
REDUCE_BOOL = frozenset("all any".split())

TEXTURE_FUNCS = {}  # name: (sampler dim, coordinate size, sizes of the extra gradient arguments)
for _dim, _n in (("1D", 1), ("2D", 2), ("3D", 3), ("CUBE", 3)):
    _p = "tex" + _dim
    TEXTURE_FUNCS[_p] = (_dim, _n, ())
    TEXTURE_FUNCS[_p + "lod"] = (_dim, 4, ())
    TEXTURE_FUNCS[_p + "bias"] = (_dim, 4, ())
    TEXTURE_FUNCS[_p + "proj"] = (_dim, 4, ())
    TEXTURE_FUNCS[_p + "grad"] = (_dim, _n, (_n, _n))

OTHER = frozenset("""dot cross length distance normalize reflect refract faceforward mul transpose determinant
    lit sincos modf frexp D3DCOLORtoUBYTE4 noise clip dst sign asfloat asint asuint abort errorf printf""".split())

NAMES = (FLOAT_UNARY | ANY_UNARY | FLOAT_BINARY | ANY_BINARY | FLOAT_TERNARY | ANY_TERNARY | BOOL_UNARY
         | REDUCE_BOOL | frozenset(TEXTURE_FUNCS) | OTHER) - frozenset(["abort", "errorf", "printf"])


class ArgumentCount(LookupError):
    """An intrinsic called with the wrong number of arguments."""


def is_intrinsic(name: str) -> bool:
    return name in NAMES


# D3D9's pow instruction (vs and ps) computes abs(x) ** y, so both backends take the base's absolute value; these
# bases cannot be negative, and keep it out of the code.
_NON_NEGATIVE = frozenset("abs saturate exp exp2 sqrt rsqrt length distance".split())


def pow_base_needs_abs(base) -> bool:
    """Whether `pow(base, y)` must spell abs(base): not for a call of the intrinsics above or a literal >= 0."""
    from .nodes import IntrinsicCall, Literal
    if isinstance(base, IntrinsicCall) and base.name in _NON_NEGATIVE:
        return False
    return not (isinstance(base, Literal) and not isinstance(base.value, bool) and base.value >= 0)


def _num(t: Type, i: int) -> NumericType:
    if not isinstance(t, NumericType):
        raise LookupError(f"argument {i + 1} must be numeric, not '{t}'")
    return t


def _float_base(ts) -> str:
    bases = {t.base for t in ts}
    if "double" in bases:
        return "double"
    if bases and bases <= {"half"}:
        return "half"
    return "float"


def _any_base(ts) -> str:
    bases = {t.base for t in ts}
    if bases & {"half", "float", "double"}:
        return _float_base([t for t in ts if t.is_float])
    if "uint" in bases and "int" not in bases:
        return "uint"
    return "int"


def _common_shape(ts):
    """HLSL: scalars splat; otherwise the smallest vector or matrix shape wins (truncation)."""
    shaped = [t for t in ts if not t.is_scalar]
    if not shaped:
        return (0, 0)
    mats = [t for t in shaped if t.is_matrix]
    ones = [t for t in ts if t.is_scalar and t.spelled == "vector"]
    if mats and ones:  # a float1 is a vector to fxc: with a matrix, refused as any vector is
        raise LookupError(f"cannot combine a matrix and a vector ('{mats[0]}' and '{ones[0].base}1')")
    if mats and len(mats) == len(shaped):
        return (min(t.rows for t in mats), min(t.cols for t in mats))
    if mats:  # fxc's component-wise intrinsics take matrices or vectors, not both (the operators do)
        raise LookupError(f"cannot combine a matrix and a vector ('{mats[0]}' and "
                          f"'{next(t for t in shaped if t.is_vector)}')")
    return (0, min(t.cols for t in shaped))


def _map(ts, base):
    rows, cols = _common_shape(ts)
    t = NumericType(base, rows, cols)
    return [t] * len(ts), t


def _vec(t: NumericType, base="float") -> NumericType:
    """Argument as a float vector of its own length (scalars stay scalars)."""
    if t.is_matrix:
        raise LookupError(f"a vector is required, not '{t}'")
    return NumericType(base, 0, t.cols)


def _no_matrix(name: str, ts) -> list:
    """fxc's vector intrinsics take scalars and vectors only: a matrix argument, even 1xN or Nx1, is refused."""
    for i, t in enumerate(ts):
        if t.is_matrix or t.spelled == "matrix":
            what = f"{t.base}1x1" if t.spelled == "matrix" else t
            raise LookupError(f"argument {i + 1} of '{name}' must be a scalar or vector, not '{what}'")
    return ts


def _vector_size(ts) -> int:
    """The vector length of a vector intrinsic's arguments: the shortest vector's (a scalar splats to it)."""
    sizes = [t.size for t in ts if not t.is_scalar]
    return min(sizes) if sizes else 1


def resolve(name: str, args: list):
    """Resolve intrinsic `name` for argument types `args`. Returns (param_types, result_type, out_indices)."""
    n = len(args)

    def want(k):
        if n != k:
            raise ArgumentCount(f"'{name}' takes {k} argument{'s' if k != 1 else ''}, {n} given")

    if name in FLOAT_UNARY or name in BOOL_UNARY or name in ANY_UNARY:
        want(1)
        t = _num(args[0], 0)
        base = _any_base([t]) if name in ANY_UNARY else _float_base([t])
        if name in BOOL_UNARY:
            return [t.with_base(base)], t.with_base("bool"), ()
        return [t.with_base(base)], t.with_base(base), ()
    if name == "sign":
        want(1)
        t = _num(args[0], 0)
        return [t], t.with_base("int"), ()
    if name in FLOAT_BINARY or name in ANY_BINARY:
        want(2)
        ts = [_num(a, i) for i, a in enumerate(args)]
        return (*_map(ts, _any_base(ts) if name in ANY_BINARY else _float_base(ts)), ())
    if name in FLOAT_TERNARY or name in ANY_TERNARY:
        want(3)
        ts = [_num(a, i) for i, a in enumerate(args)]
        return (*_map(ts, _any_base(ts) if name in ANY_TERNARY else _float_base(ts)), ())
    if name in REDUCE_BOOL:
        want(1)
        t = _num(args[0], 0)
        return [t], BOOL, ()
    if name in ("dot", "distance"):
        want(2)
        ts = _no_matrix(name, [_num(a, i) for i, a in enumerate(args)])
        k = min(t.size for t in ts) if all(not t.is_scalar for t in ts) else max(t.size for t in ts)
        base = _any_base(ts) if name == "dot" else _float_base(ts)
        p = vector(base, k)
        return [p, p], NumericType(base), ()
    if name == "length":
        want(1)
        t = _vec(_num(args[0], 0), _float_base([args[0]]))
        return [t], NumericType(t.base), ()
    if name == "normalize":
        want(1)
        t = _vec(_num(args[0], 0), _float_base([args[0]]))
        return [t], t, ()
    if name == "cross":
        want(2)
        return [vector("float", 3)] * 2, vector("float", 3), ()
    if name == "reflect":
        want(2)
        ts = _no_matrix(name, [_num(a, i) for i, a in enumerate(args)])
        k = _vector_size(ts)
        p = vector(_float_base(ts), k)
        return [p, p], p, ()
    if name == "refract":
        want(3)
        ts = _no_matrix(name, [_num(a, i) for i, a in enumerate(args)])
        k = _vector_size(ts[:2])
        p = vector(_float_base(ts), k)
        return [p, p, NumericType(p.base)], p, ()
    if name == "faceforward":
        want(3)
        ts = _no_matrix(name, [_num(a, i) for i, a in enumerate(args)])
        k = _vector_size(ts)
        p = vector(_float_base(ts), k)
        return [p, p, p], p, ()
    if name == "mul":
        want(2)
        return _resolve_mul(_num(args[0], 0), _num(args[1], 1))
    if name == "transpose":
        want(1)
        t = _num(args[0], 0)
        if t.is_scalar:  # fxc: a scalar is its own 1x1 transpose
            return [t], t, ()
        if not t.is_matrix:
            raise LookupError(f"'transpose' needs a matrix, not '{t}'")
        return [t], matrix(t.base, t.cols, t.rows), ()
    if name == "determinant":
        want(1)
        t = _num(args[0], 0)
        if t.is_scalar and t.spelled == "vector":  # a float1 is a vector to fxc
            raise LookupError(f"'determinant' needs a matrix, not '{t.base}1'")
        if t.is_scalar:  # fxc: a scalar is its own 1x1 determinant
            return [t.with_base("float")], FLOAT, ()
        if not t.is_matrix:
            raise LookupError(f"'determinant' needs a matrix, not '{t}'")
        k = min(t.rows, t.cols)  # fxc truncates a non-square matrix to its leading square
        return [matrix("float", k, k)], FLOAT, ()
    if name == "lit":
        want(3)
        for i, a in enumerate(args):
            if _num(a, i).components != 1 or a.is_matrix:
                raise LookupError(f"argument {i + 1} of 'lit' must be a scalar, not '{a}'")
        return [FLOAT] * 3, FLOAT4, ()
    if name == "dst":
        want(2)
        for i, t in enumerate(_no_matrix(name, [_num(a, i) for i, a in enumerate(args)])):
            if t.spelled == "vector" or t.is_vector and t.cols < 4:  # float4 parameters: no shorter vector
                raise LookupError(f"argument {i + 1} of 'dst' must be a scalar or float4, not '{t}'")
        return [FLOAT4, FLOAT4], FLOAT4, ()
    if name == "sincos":
        want(3)
        t = _num(args[0], 0).with_base("float")
        return [t, t, t], VOID, (1, 2)
    if name in ("modf", "frexp"):
        want(2)
        t = _num(args[0], 0).with_base("float")
        return [t, t], t, (1,)
    if name == "D3DCOLORtoUBYTE4":
        want(1)
        return [FLOAT4], vector("int", 4), ()
    if name == "noise":
        want(1)
        t = _vec(_num(args[0], 0))
        return [t], FLOAT, ()
    if name == "clip":
        want(1)
        t = _num(args[0], 0)
        return [t.with_base("float")], VOID, ()
    if name in ("asfloat", "asint", "asuint"):
        want(1)
        t = _num(args[0], 0)
        return [t], t.with_base(name[2:]), ()
    if name in TEXTURE_FUNCS:
        dim, size, extra = TEXTURE_FUNCS[name]
        if n == 4 and not extra and name == "tex" + dim:  # tex2D(s, t, ddx, ddy) form
            extra = (size, size)
        want(2 + len(extra))
        s = args[0]
        if not isinstance(s, SamplerType):
            raise LookupError(f"argument 1 of '{name}' must be a sampler, not '{s}'")
        if s.kind != "sampler" and s.dim != dim:
            raise LookupError(f"'{name}' needs a sampler{dim}, not '{s}'")
        _num(args[1], 1)
        params = [s, vector("float", size)] + [vector("float", k) for k in extra]
        return params, FLOAT4, ()
    raise LookupError(f"unknown intrinsic '{name}'")


def _resolve_mul(a: NumericType, b: NumericType):
    """The nine forms of `mul` (row-vector convention): scalar*any, vector.vector, vector*matrix, matrix*vector,
    matrix*matrix; inner dimensions are truncated to the smaller one as fxc does."""
    base = _any_base([a, b])
    if a.is_scalar or b.is_scalar:
        t = b if a.is_scalar else a
        return [a.with_base(base), b.with_base(base)], t.with_base(base), ()
    if a.is_vector and b.is_vector:
        k = min(a.cols, b.cols)
        v = vector(base, k)
        return [v, v], NumericType(base), ()
    if a.is_vector and b.is_matrix:
        k = min(a.cols, b.rows)
        return [vector(base, k), matrix(base, k, b.cols)], vector(base, b.cols), ()
    if a.is_matrix and b.is_vector:
        k = min(a.cols, b.cols)
        return [matrix(base, a.rows, k), vector(base, k)], vector(base, a.rows), ()
    k = min(a.cols, b.rows)
    return [matrix(base, a.rows, k), matrix(base, k, b.cols)], matrix(base, a.rows, b.cols), ()

