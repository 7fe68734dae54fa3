"""HLSL arithmetic and intrinsics as the generated NumPy code computes them (read as `_rt.<name>` through runtime,
which re-exports them): conversions, integer and float division, select, the math intrinsics, mul,
derivatives. Values are laid out components first, lanes last (runtime's docstring, docs/numpy.md)."""
from __future__ import annotations

import numpy as np

_MANY = 2048  # elements: from here on per-element work outweighs a NumPy call's overhead (about 1 us)


# --------------------------------------------------------------------------- conversions and arithmetic
def to_int(x, dtype):
    """float -> int as SM 2/3 converts: truncation toward zero, the result still a float (NaN reads 0)."""
    x = np.asarray(x)
    if x.dtype.kind == "f":
        return np.trunc(np.nan_to_num(x, nan=0.0, posinf=np.inf, neginf=-np.inf)).astype(dtype)
    return x.astype(dtype)


def to_float(x, dtype):
    return np.asarray(x).astype(dtype)


def to_bool(x):
    return np.asarray(x) != 0


def idiv(a, b):
    """Integer division as SM 2/3 computes it: a float division truncated toward zero; x / 0 gives 0 here
    (undefined in HLSL)."""
    a, b = np.asarray(a), np.asarray(b)
    safe = np.where(b == 0, 1, b)
    return np.where(b == 0, 0, np.trunc(a / safe)).astype(np.result_type(a, b))


def imod(a, b):
    """Integer % with the sign of the dividend (C semantics), computed in floats as SM 2/3 does."""
    a, b = np.asarray(a), np.asarray(b)
    safe = np.where(b == 0, 1, b)
    return np.where(b == 0, 0, np.fmod(a, safe)).astype(np.result_type(a, b))


_BITWISE = {"&": np.bitwise_and, "|": np.bitwise_or, "^": np.bitwise_xor, "<<": np.left_shift,
            ">>": np.right_shift}


def bitwise(op, a, b):
    """A bitwise operator on ints held as whole-number floats: computed on int32 values, returned as floats."""
    a, b = np.asarray(a), np.asarray(b)
    dt = np.result_type(a, b)
    ia = np.trunc(np.nan_to_num(a)).astype(np.int64).astype(np.int32)
    ib = np.trunc(np.nan_to_num(b)).astype(np.int64).astype(np.int32)
    if op in ("<<", ">>"):
        ib = ib & 31
    return _BITWISE[op](ia, ib).astype(dt)


def bitwise_not(a):
    a = np.asarray(a)
    return (~np.trunc(np.nan_to_num(a)).astype(np.int64).astype(np.int32)).astype(a.dtype)


def fdiv(a, b, dtype):
    return np.divide(np.asarray(a, dtype), np.asarray(b, dtype))


def fmod(a, b):
    """HLSL's float % and fmod as SM 2/3 code computes them, in the values' precision: x - y * trunc(x / y) (the
    sign of x; 0.15 % 0.05 is 0 in float32, where the exact remainder of the float32 values is 3.7e-9)."""
    return a - b * np.trunc(a / b)


def frac(x):
    return x - np.floor(x)


def round_(x):
    """HLSL round: half away from zero."""
    t = np.trunc(x)
    return np.where(np.abs(x - t) >= 0.5, t + np.sign(x), t)


def saturate(x):
    t = np.fmax(x, 0.0)  # fmax/fmin drop NaN: saturate(NaN) = 0
    return np.fmin(t, 1.0, out=t) if type(t) is np.ndarray else np.fmin(t, 1.0)  # in place: a fresh array


def clamp(x, lo, hi):
    return np.fmin(np.fmax(x, lo), hi)


# np.where branches per element (4-5 ns each on a mask that is not coherent, still 1.4x a bitwise blend on one
# that is): for many lanes the operands' bits are blended under an all-ones/all-zeros mask instead, which picks
# exactly the chosen operand's bits as np.where does (bench_numpy.py's masked-if shader: 1.9x faster at 10^6 lanes).
_BITS = {4: np.int32, 8: np.int64}


def select(mask, a, b):
    """np.where(mask, a, b) for numeric operands."""
    if np.size(mask) < _MANY:
        return np.where(mask, a, b)
    dtype = np.result_type(a, b)
    ints = _BITS.get(dtype.itemsize) if dtype.kind in "fiu" else None
    if ints is None or np.result_type(mask) != np.bool_:
        return np.where(mask, a, b)
    ai = np.asarray(a, dtype).view(ints)
    bi = np.asarray(b, dtype).view(ints)
    m = np.negative(np.asarray(mask).view(np.int8), dtype=ints)  # True -> all ones, False -> 0
    r = np.bitwise_xor(ai, bi)
    r = np.bitwise_and(r, m, out=r) if r.shape == np.broadcast_shapes(r.shape, m.shape) else r & m
    r ^= bi
    return r.view(dtype)


def rsqrt(x):
    t = np.sqrt(x)
    return np.divide(1.0, t, out=t) if type(t) is np.ndarray and t.dtype.kind == "f" else 1.0 / t


def rcp(x):
    return 1.0 / x


def sign(x):
    return np.sign(x)


def step(y, x):
    return (x >= y).astype(np.result_type(x, y))


def atan2(y, x):
    """atan2 as D3D9 computes it: a zero y is +0 whatever its sign (atan2(-0, -1) is pi, not -pi)."""
    return np.arctan2(y + 0.0, x)


def lerp(a, b, t):
    return a + (b - a) * t


def smoothstep(a, b, x):
    t = saturate((x - a) / (b - a))
    return t * t * (3.0 - 2.0 * t)


def exp2(x):
    return np.exp2(x)


def ldexp(x, e):
    return x * np.exp2(e)


def degrees(x):
    return x * (180.0 / np.pi)


def radians(x):
    return x * (np.pi / 180.0)


def dot(a, b):
    """dot of (n, lanes...) vectors as a sum of products of contiguous component rows, added in order."""
    out = a[0] * b[0]
    inplace = type(out) is np.ndarray  # every product has out's shape and dtype, so += rounds as + does
    for k in range(1, len(a)):
        if inplace:
            out += a[k] * b[k]
        else:
            out = out + a[k] * b[k]
    return out


def length(v):
    return np.sqrt(dot(v, v))


def distance(a, b):
    return length(a - b)


def normalize(v):
    d = dot(v, v)
    d = np.sqrt(d, out=d) if type(d) is np.ndarray else np.sqrt(d)
    return v / d


def cross(a, b):
    a, b = np.broadcast_arrays(a, b)
    return np.stack([a[1] * b[2] - a[2] * b[1],
                     a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def reflect(i, n):
    return i - 2.0 * dot(n, i) * n


def refract(i, n, eta):
    cosi = dot(-i, n)
    k = 1.0 - eta * eta * (1.0 - cosi * cosi)
    r = eta * i + (eta * cosi - np.sqrt(np.fmax(k, 0.0))) * n
    return select(k < 0, 0.0, r).astype(np.result_type(i, n))


def faceforward(n, i, ng):
    return select(dot(i, ng) < 0, n, -n)


# mul as sums of products added in order, on rows of the lane-last layout. Not BLAS: its kernels round
# differently for different lane counts, and a lane's result must not depend on the size of its block.
def mul_vm(v, m):
    """mul(row vector, matrix): out[j] = sum_i v[i] m[i, j]."""
    out = v[0] * m[0]
    for i in range(1, len(v)):
        out = out + v[i] * m[i]
    return out


def mul_mv(m, v):
    """mul(matrix, column vector): out[i] = sum_j m[i, j] v[j]."""
    out = m[:, 0] * v[0]
    for j in range(1, len(v)):
        out = out + m[:, j] * v[j]
    return out


def mul_mm(a, b):
    """mul(matrix, matrix): out[i, j] = sum_k a[i, k] b[k, j]."""
    out = a[:, 0, None] * b[0][None]
    for k in range(1, np.shape(b)[0]):
        out = out + a[:, k, None] * b[k][None]
    return out


def transpose(m):
    return np.swapaxes(m, 0, 1)


def determinant(m):
    m = np.asarray(m)
    return np.linalg.det(np.moveaxis(m, -1, 0)).astype(m.dtype)


def lit(n_dot_l, n_dot_h, m):
    n_dot_l, n_dot_h, m = np.broadcast_arrays(n_dot_l, n_dot_h, m)
    spec = np.where((n_dot_l < 0) | (n_dot_h < 0), 0.0, np.power(np.fmax(n_dot_h, 0.0), m))
    one = np.ones_like(n_dot_l)
    out = np.stack([one, np.fmax(n_dot_l, 0.0), spec, one]).astype(n_dot_l.dtype)
    return out if out.ndim > 1 else out[:, None]


def dst(a, b):
    a, b = np.broadcast_arrays(a, b)
    return np.stack([np.ones_like(a[0]), a[1] * b[1], a[2], b[3]])


def modf(x):
    ip = np.trunc(x)
    return x - ip, ip


def frexp(x):
    m, e = np.frexp(x)
    return m, e.astype(np.asarray(x).dtype)


def d3dcolor_to_ubyte4(c):
    c = np.asarray(c)
    return to_int(c[[2, 1, 0, 3]] * 255.001953, c.dtype)


def asfloat(x, base):
    """Bit reinterpretation; `base` is the argument's HLSL base (ints are held as whole-number floats)."""
    x = np.asarray(x)
    if base in ("int", "uint"):
        return x.astype(np.int64).astype(np.uint32 if base == "uint" else np.int32).view(np.float32)
    return x.astype(np.float32)


def asint(x, base):
    x = np.asarray(x)
    return x.astype(np.float32).view(np.int32).astype(np.float64) if base not in ("int", "uint") else x


def asuint(x, base):
    x = np.asarray(x)
    if base == "int":
        return x.astype(np.int64).astype(np.int32).view(np.uint32).astype(np.float64)
    return x.astype(np.float32).view(np.uint32).astype(np.float64) if base != "uint" else x


def isnan(x):
    return np.isnan(x)


def any_(x, rank):
    return np.any(x != 0, axis=tuple(range(rank))) if rank else np.asarray(x) != 0


def all_(x, rank):
    return np.all(x != 0, axis=tuple(range(rank))) if rank else np.asarray(x) != 0


def _quad_diff(x, st, right, below, fine):
    """Difference across 2x2 quads of lanes (x, y), (x+1, y), (x, y+1), (x+1, y+1) along x (right) or y
    (below). Coarse by default: one value per quad, from its top row / left column; `fine` (ddx_fine, or a batch
    run with quads="fine", as Mesa's llvmpipe computes every derivative): each row / column its own."""
    x = np.asarray(x)
    if not st.quads:
        return np.zeros_like(x)  # lanes without a pixel layout have no neighbours
    fine = fine or st.quads == "fine"
    x = np.broadcast_to(x, x.shape[:-1] + (st.n,))  # a value the analysis calls varying may not vary
    q = x.reshape(x.shape[:-1] + (-1, 4))  # (components..., quads, 4)
    d = np.empty_like(q)
    if right:
        d[..., 0] = d[..., 1] = q[..., 1] - q[..., 0]
        d[..., 2] = d[..., 3] = (q[..., 3] - q[..., 2]) if fine else (q[..., 1] - q[..., 0])
    if below:
        d[..., 0] = d[..., 2] = q[..., 2] - q[..., 0]
        d[..., 1] = d[..., 3] = (q[..., 3] - q[..., 1]) if fine else (q[..., 2] - q[..., 0])
    return d.reshape(x.shape)


def ddx(x, st):
    return _quad_diff(x, st, True, False, False)


def ddy(x, st):
    """D3D's ddy: the pixel below minus this one (window y grows downward)."""
    return _quad_diff(x, st, False, True, False)


def ddx_fine(x, st):
    return _quad_diff(x, st, True, False, True)


def ddy_fine(x, st):
    return _quad_diff(x, st, False, True, True)


def fwidth(x, st):
    return np.abs(ddx(x, st)) + np.abs(ddy(x, st))


def clip_mask(x, rank):
    """Lanes that `clip(x)` discards: any component < 0."""
    x = np.asarray(x)
    return np.any(x < 0, axis=tuple(range(rank))) if rank else x < 0
