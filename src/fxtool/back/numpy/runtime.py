"""Runtime helpers for generated NumPy modules: HLSL semantics (mul, fmod, round, saturate...), binding, sampling.

Representation (components first, docs/numpy.md): a vector is (n, lanes), a matrix (rows, cols, lanes), a
scalar (lanes,); a value that is the same for every lane has a lane axis of 1 (a scalar may be 0-d), so it
broadcasts. `v[0]` is a contiguous row, and a scalar broadcasts against a vector as it is. min/max/clamp/saturate
follow the D3D10+ IEEE 754-2008 rules: a NaN operand yields the other operand, saturate(NaN) = 0.
"""
from __future__ import annotations

import math

import numpy as np

from ...codes import E_LOOP_LIMIT
from ...diagnostics import Diagnostic, FxError, Span
# the generated code reads every runtime name as `_rt.x`: the argument binders live in .arguments
from .arguments import (D3D9Inputs, batch_size, bind_input, check_inputs, check_uniforms, convert_static,  # noqa: F401
                        convert_uniform, missing_uniform, texture, uniform, bound_given, unset,
                        bind_matrix_input)

MAX_LOOP_ITERATIONS = 65536
_MANY = 2048  # elements: from here on per-element work outweighs a NumPy call's overhead (about 1 us)


class ShaderError(FxError):
    """A shader failed at run time (for example a loop that never ends)."""


def loop_limit(file, line, col):
    raise ShaderError([Diagnostic(E_LOOP_LIMIT, f"loop ran more than {MAX_LOOP_ITERATIONS} iterations",
                                  Span(file, line, col))])


# --------------------------------------------------------------------------- values and structs
class Struct:
    """Base of generated struct classes: `_fields` names, `_descs` value descriptors (see `zero`); `_hlsl_names`,
    where a field was renamed for Python, the HLSL names a caller's dict uses."""
    __slots__ = ()
    _fields: tuple = ()
    _descs: tuple = ()
    _hlsl_names: tuple = ()

    def __init__(self, *values):
        if values:
            for f, v in zip(self._fields, values):
                setattr(self, f, v)
        else:
            for f, d in zip(self._fields, self._descs):
                setattr(self, f, zero(d))

    def _copy(self):
        new = object.__new__(type(self))
        for f, d in zip(self._fields, self._descs):
            setattr(new, f, copy(d, getattr(self, f)))
        return new

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(f'{f}={getattr(self, f)!r}' for f in self._fields)})"


# Descriptors: ('n', shape, dtype) numeric; a Struct subclass; ('a', size, desc) array (a Python list).
def zero(d):
    if isinstance(d, tuple) and d[0] == "n":
        return np.zeros(d[1] + (1,) if d[1] else (), d[2])
    if isinstance(d, tuple) and d[0] == "a":
        return [zero(d[2]) for _ in range(d[1])]
    return d()


def copy(d, v):
    if isinstance(d, tuple) and d[0] == "n":
        return v  # numeric arrays are never written in place: sharing is safe
    if isinstance(d, tuple) and d[0] == "a":
        return [copy(d[2], x) for x in v]
    return v._copy()


def sel(mask, new, old, d):
    """`new` where `mask` (a lanes-shaped bool array) else `old`, for any value kind."""
    if mask is None:
        return copy(d, new)
    if isinstance(d, tuple) and d[0] == "n":
        return select(mask, new, old)  # the lane axis is last: the mask broadcasts
    if isinstance(d, tuple) and d[0] == "a":
        return [sel(mask, a, b, d[2]) for a, b in zip(new, old)]
    out = object.__new__(type(old))
    for f, fd in zip(old._fields, old._descs):
        setattr(out, f, sel(mask, getattr(new, f), getattr(old, f), fd))
    return out


def as_mask(c):
    return np.asarray(c, dtype=bool)


def ones(n):
    return np.ones(n, dtype=bool)


def full(v, n, rank):
    """An output value broadcast to n lanes, still components first (components..., n): run_blocked writes it
    into the (N, components...) output array."""
    if type(v) is not np.ndarray:
        v = np.asarray(v)
    if v.shape[rank:] == (n,):
        return v
    return np.broadcast_to(v, v.shape[:rank] + (n,))


def _store(dst, v):
    """Write a components-first value (components..., lanes) into lanes-first `dst` (lanes, components...),
    one component at a time: contiguous reads and one strided write each, several times faster than
    assigning the transposed view."""
    if v.ndim == 1:
        dst[...] = v
    elif v.ndim == 2:
        for c in range(v.shape[0]):
            dst[:, c] = v[c]
    else:  # a matrix: its components flattened, as a vector's (dst is a fresh C-contiguous array or rows of one)
        _store(dst.reshape(len(dst), -1), v.reshape(-1, v.shape[-1]))


def _lanes_first(v):
    out = np.empty(v.shape[-1:] + v.shape[:-1], v.dtype)
    _store(out, v)
    return out


def splat(x, shape):
    """A scalar repeated to a vector/matrix shape (a full array, so components can be read)."""
    x = np.asarray(x)
    return np.broadcast_to(x, shape + (x.shape or (1,)))


def as_vector(x):
    """A scalar as a 1-component vector (1, lanes), for the vector intrinsics HLSL also takes scalars to."""
    x = np.asarray(x)
    return x.reshape((1,) + (x.shape or (1,)))


def vec(dtype, *parts):
    """Constructor `float4(v.xyz, 1)`: parts are (value, rank); components lead, the lane axis is last."""
    # plain Python: this runs per block, and every part's lane shape is (), (1,) or (lanes,)
    lanes, rows, shaped = 1, 0, []
    for p, r in parts:
        s = p.shape if type(p) is np.ndarray else np.shape(p)
        k = 1 if r == 0 else s[0] if r == 1 else math.prod(s[:r])
        if len(s) > r and s[r] > lanes:
            lanes = s[r]
        shaped.append((p, r, k, s))
        rows += k
    out = np.empty((rows, lanes), dtype)
    i = 0
    for p, r, k, s in shaped:
        if r == 0:
            out[i] = p
        else:
            out[i:i + k] = p if r == 1 else np.reshape(p, (k,) + s[r:])
        i += k
    return out


def mat(dtype, rows, cols, *parts):
    v = vec(dtype, *parts)
    return v.reshape((rows, cols) + v.shape[1:])


def swz_set(v, idx, x):
    """`v.xz = x`: a new vector with components `idx` replaced."""
    v = np.asarray(v)
    x = np.asarray(x)
    batch = np.broadcast_shapes(v.shape[1:], x.shape[1:] if len(idx) > 1 else x.shape)
    out = np.array(np.broadcast_to(v, v.shape[:1] + batch))
    if len(idx) == 1:
        out[idx[0]] = x
    else:
        out[list(idx)] = x
    return out


def mswz(m, elements):
    """Matrix swizzle read `M._m00_m11`."""
    if len(elements) == 1:
        r, c = elements[0]
        return m[r, c]
    return m[[r for r, _ in elements], [c for _, c in elements]]


def mswz_set(m, elements, x):
    m = np.asarray(m)
    x = np.asarray(x)
    xb = x.shape if len(elements) == 1 else x.shape[1:]
    out = np.array(np.broadcast_to(m, m.shape[:2] + np.broadcast_shapes(m.shape[2:], xb)))
    for k, (r, c) in enumerate(elements):
        out[r, c] = x if len(elements) == 1 else x[k]
    return out


def ci(i, n):
    """A uniform index clamped into range (out-of-range reads are undefined in HLSL)."""
    i = np.asarray(i)
    i = int(i.reshape(-1)[0]) if i.ndim else int(i)  # a uniform value may carry a lane axis of 1
    return 0 if i < 0 else n - 1 if i >= n else i


def vindex(v, i):
    """`v[i]` on a vector (rank 1) or a matrix row (rank 2), with a uniform or a varying index."""
    v = np.asarray(v)
    n = v.shape[0]
    if np.ndim(i) == 0:
        return v[ci(i, n)]
    i = np.clip(np.asarray(i), 0, n - 1)
    out = v[0]
    for k in range(1, n):
        out = np.where(i == k, v[k], out)
    return out


def vindex_set(v, i, x, rank):
    """`v[i] = x` on a vector or matrix row, uniform or varying index: a new value."""
    v = np.asarray(v)
    x = np.asarray(x)
    n = v.shape[0]
    batch = np.broadcast_shapes(v.shape[rank:], x.shape[rank - 1:], np.shape(i))
    out = np.array(np.broadcast_to(v, v.shape[:rank] + batch))
    if np.ndim(i) == 0:
        out[ci(i, n)] = x
        return out
    i = np.clip(np.asarray(i), 0, n - 1)
    for k in range(n):
        out[k] = np.where(i == k, x, out[k])
    return out


def gather(lst, i, d):
    """`a[i]` on a local array (a Python list) with a varying index."""
    n = len(lst)
    if np.ndim(i) == 0:
        return lst[ci(i, n)]
    i = np.clip(np.asarray(i), 0, n - 1)
    out = lst[0]
    for k in range(1, n):
        out = sel(i == k, lst[k], out, d)
    return out


def uindex(arr, i):
    """`a[i]` on a uniform array (an ndarray (count, components..., 1)), uniform or varying index."""
    n = arr.shape[0]
    if np.ndim(i) == 0:
        return arr[ci(i, n)]
    picked = arr[np.clip(np.asarray(i), 0, n - 1).astype(np.intp)]  # (lanes, components..., 1)
    return np.moveaxis(picked[..., 0], 0, -1)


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
    return np.fmod(a, b)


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


# --------------------------------------------------------------------------- state of one invocation
class State:
    """Per-call state shared by the generated functions: discarded lanes and NaN sites."""
    __slots__ = ("n", "discarded", "nan_line", "quads")

    def __init__(self, n, nan_checks=False, quads=False):
        self.n = n
        if quads and n % 4:
            raise ValueError(f"quads=True needs a lane count divisible by 4, not {n}")
        self.quads = quads
        self.discarded = np.zeros(n, dtype=bool)
        self.nan_line = np.zeros(n, dtype=np.int32) if nan_checks else None

    def discard(self, mask):
        if mask is None:
            self.discarded[:] = True
        else:
            self.discarded |= np.broadcast_to(mask, self.discarded.shape)


def check(st, v, site, rank, mask):
    """Record `site` for lanes (active under `mask`) whose value `v` is NaN/Inf and that have none yet."""
    a = np.asarray(v)
    if a.dtype.kind != "f":
        return v
    bad = ~np.isfinite(a)
    if rank:
        bad = bad.any(axis=tuple(range(rank)))
    if not bad.any():
        return v
    bad = np.broadcast_to(bad, (st.n,))
    if mask is not None:
        bad = bad & mask
    new = bad & (st.nan_line == 0)
    st.nan_line[new] = site
    return v


BLOCK_LANES = 65536  # lanes per block: measured with benchmarks/bench_numpy.py --blocks (docs/numpy.md)


def run_blocked(run, inputs, uniforms, textures, n, quads, nan_checks, block=None):
    """Run a generated `_run` over the batch in blocks of lanes, each block's outputs written into arrays
    allocated once. Blocks are multiples of 4 lanes, so 2x2 quads stay whole; lanes see nothing of each other
    outside a quad, so every lane computes exactly what one call over the whole batch computes."""
    total = batch_size(inputs, n)
    block = BLOCK_LANES if block is None else max(4, int(block) - int(block) % 4)
    per_lane = {}
    for k, v in inputs.items():
        a = v if isinstance(v, np.ndarray) else np.asarray(v)
        if a.ndim == 0 or a.shape[0] != total:
            per_lane = None  # not a plain batch: one call, which reports the problem as it always has
            break
        per_lane[k] = a
    if per_lane is None or total <= block or (quads and total % 4):
        part = run(inputs, uniforms, textures, total, State(total, nan_checks, quads))
        return {k: _lanes_first(v) for k, v in part.items()}
    out = None
    for lo in range(0, total, block):
        hi = min(lo + block, total)
        sliced = {k: a[lo:hi] for k, a in per_lane.items()}
        if isinstance(inputs, D3D9Inputs):  # missing inputs keep their D3D9 defaults in every block
            sliced = D3D9Inputs(sliced, hi - lo)
        part = run(sliced, uniforms, textures, hi - lo, State(hi - lo, nan_checks, quads))
        if out is None:
            out = {k: np.empty((total,) + v.shape[:-1], v.dtype) for k, v in part.items()}
        for k, v in part.items():
            _store(out[k][lo:hi], v)
    return out


_ADDRESS = {"wrap": "wrap", "clamp": "clamp", "mirror": "mirror", "border": "border", "mirroronce": "mirroronce"}


def sampler_state(states):
    """Normalise sampler_state entries {name: value} to (filter, address per axis, border color)."""
    s = {k.lower(): v for k, v in states.items()}
    mag = str(s.get("magfilter", s.get("minfilter", s.get("filter", "point")))).lower()
    linear = any(w in mag for w in ("linear", "anisotropic", "gaussian", "pyramidal"))
    addr = tuple(_ADDRESS.get(str(s.get("address" + a, "wrap")).lower(), "wrap") for a in "uvw")
    border = s.get("bordercolor", 0)
    if isinstance(border, (int, float)) and not isinstance(border, bool):
        b = int(border)  # D3DCOLOR 0xAARRGGBB
        border = (((b >> 16) & 255) / 255.0, ((b >> 8) & 255) / 255.0, (b & 255) / 255.0, ((b >> 24) & 255) / 255.0)
    return linear, addr, np.asarray(border, dtype=np.float64).reshape(-1)[:4] if np.size(border) >= 4 else np.zeros(4)


def _address(i, n, mode):
    """Integer texel indices after addressing; returns (indices, inside-mask for border)."""
    if mode == "wrap":
        return np.mod(i, n), None
    if mode == "mirror":
        p = np.mod(i, 2 * n)
        return np.where(p >= n, 2 * n - 1 - p, p), None
    if mode == "mirroronce":
        a = np.where(i < 0, -i - 1, i)
        return np.clip(a, 0, n - 1), None
    if mode == "border":
        inside = (i >= 0) & (i < n)
        return np.clip(i, 0, n - 1), inside
    return np.clip(i, 0, n - 1), None


def sample(tex, coords, state, dtype):
    """Sample a 1D/2D/3D texture (…, W, 4) at coordinates (…, d) in [0, 1] units, mip level 0.
    Texture axis order: the last spatial axis is u, the one before v, then w (row 0 = v 0)."""
    linear, addr, border = state
    coords = np.asarray(coords, dtype=np.float64)
    d = coords.shape[-1]
    spatial = tex.shape[:-1]
    if len(spatial) < d:
        tex = tex.reshape((1,) * (d - len(spatial)) + tex.shape)
        spatial = tex.shape[:-1]
    sizes = spatial[::-1][:d]  # size along u, v, w
    batch = coords.shape[:-1]
    flat = coords.reshape(-1, d)
    corners = []
    for a in range(d):
        x = np.clip(flat[:, a] * sizes[a], -2.0 ** 24, 2.0 ** 24)  # infinite (tex2Dproj, w = 0): the edge texel
        mode = addr[a] if a < 3 else "wrap"
        if linear:
            x = x - 0.5
            i0 = np.floor(x)
            w = x - i0
            i0 = np.nan_to_num(i0, nan=0.0, posinf=0.0, neginf=0.0).astype(np.int64)
            corners.append([(_address(i0, sizes[a], mode), 1.0 - w), (_address(i0 + 1, sizes[a], mode), w)])
        else:
            i0 = np.nan_to_num(np.floor(x), nan=0.0, posinf=0.0, neginf=0.0).astype(np.int64)
            corners.append([(_address(i0, sizes[a], mode), 1.0)])
    out = np.zeros((flat.shape[0], 4), dtype=np.float64)
    import itertools
    for combo in itertools.product(*corners):
        weight = 1.0
        idx = []
        inside = None
        for (ix, ins), w in combo:
            weight = weight * w
            idx.append(ix)
            if ins is not None:
                inside = ins if inside is None else inside & ins
        at = tuple(reversed(idx))
        texel = tex[at] if len(spatial) == d else tex[(0,) * (len(spatial) - d) + at]
        if inside is not None:
            texel = np.where(inside[:, None], texel, border)
        out += np.asarray(weight)[..., None] * texel if np.ndim(weight) else weight * texel
    return out.reshape(batch + (4,)).astype(dtype)


def sample_cube(tex, direction, state, dtype):
    """Sample a cube texture (6, S, S, 4), faces +X, -X, +Y, -Y, +Z, -Z (D3D order and orientation)."""
    linear, _addr, border = state
    d = np.asarray(direction, dtype=np.float64)
    batch = d.shape[:-1]
    d = d.reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    face = np.where((ax >= ay) & (ax >= az), np.where(x >= 0, 0, 1),
                    np.where(ay >= az, np.where(y >= 0, 2, 3), np.where(z >= 0, 4, 5)))
    # (sc, tc, ma) per face, from the D3D cube map face table
    sc = np.select([face == 0, face == 1, face == 2, face == 3, face == 4], [-z, z, x, x, x], -x)
    tc = np.select([face == 0, face == 1, face == 2, face == 3, face == 4], [-y, -y, z, -z, -y], -y)
    ma = np.select([face <= 1, face <= 3], [ax, ay], az)
    ma = np.where(ma == 0, 1.0, ma)
    u = 0.5 * (sc / ma + 1.0)
    v = 0.5 * (tc / ma + 1.0)
    out = np.zeros((d.shape[0], 4))
    st = (linear, ("clamp", "clamp", "clamp"), border)
    for f in range(6):
        m = face == f
        if m.any():
            out[m] = sample(tex[f], np.stack([u[m], v[m]], axis=-1), st, np.float64)
    return out.reshape(batch + (4,)).astype(dtype)


def tex(s, coords, dtype):
    """Sample a sampler value (texture array, normalised state, dimension) at coordinates (d, lanes): a
    (4, lanes) colour. The samplers work lanes first."""
    c = as_vector(coords) if s[2] == "1D" else np.asarray(coords)
    c = np.moveaxis(c, 0, -1)
    if s[2] == "CUBE":
        return np.moveaxis(sample_cube(s[0], c, s[1], dtype), -1, 0)
    return np.moveaxis(sample(s[0], c, s[1], dtype), -1, 0)


def reshape_comp(x, from_rank, shape):
    """float4 <-> float2x2 reinterpretation, row by row."""
    x = np.asarray(x)
    return x.reshape(shape + x.shape[from_rank:])
