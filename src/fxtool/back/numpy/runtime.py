"""Runtime of generated NumPy modules (`_rt`): values, structs, indexing, per-call state and the block runner; it
re-exports the arithmetic and intrinsics (.arith), the argument binders (.arguments) and sampling (.sampling).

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
from .arith import (to_int,  # noqa: F401
                    to_float, to_bool, idiv, imod, bitwise, bitwise_not, fdiv, fmod, frac, round_,
                    saturate, clamp, select, rsqrt, rcp, sign, step, atan2, lerp, smoothstep, exp2, ldexp,
                    degrees, radians, dot, length, distance, normalize, cross, reflect, refract, faceforward,
                    mul_vm, mul_mv, mul_mm, transpose, determinant, lit, dst, modf, frexp,
                    d3dcolor_to_ubyte4, asfloat, asint, asuint, isnan, any_, all_, ddx, ddy, ddx_fine,
                    ddy_fine, fwidth, clip_mask)
from .sampling import MipChain, sampler_state, sample, sample_cube, tex, tex_bias, tex_grad, tex_lod  # noqa: F401

MAX_LOOP_ITERATIONS = 65536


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
    if d == ("o",):
        return None  # a texture's value: nothing a lookup reads (those go through samplers bound by name)
    return d()


def copy(d, v):
    if isinstance(d, tuple) and d[0] == "n":
        return v  # numeric arrays are never written in place: sharing is safe
    if isinstance(d, tuple) and d[0] == "a":
        return [copy(d[2], x) for x in v]
    if d == ("o",):
        return v
    return v._copy()


def sel(mask, new, old, d):
    """`new` where `mask` (a lanes-shaped bool array) else `old`, for any value kind."""
    if mask is None:
        return copy(d, new)
    if isinstance(d, tuple) and d[0] == "n":
        return select(mask, new, old)  # the lane axis is last: the mask broadcasts
    if isinstance(d, tuple) and d[0] == "a":
        return [sel(mask, a, b, d[2]) for a, b in zip(new, old)]
    if d == ("o",):
        return _sel_object(mask, new, old)
    out = object.__new__(type(old))
    for f, fd in zip(old._fields, old._descs):
        setattr(out, f, sel(mask, getattr(new, f), getattr(old, f), fd))
    return out


def _sel_object(mask, new, old):
    """`sel` of object values (textures, samplers): one value for every lane, as they cannot differ per lane."""
    if new is old or np.all(mask):
        return new
    if not np.any(mask):
        return old
    raise ValueError("a texture or sampler chosen per pixel (a varying condition) is not supported by the NumPy "
                     "backend")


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


def _store(out, v):
    """Write a components-first value (components..., lanes) into lanes-first `out` (lanes, components...),
    one component at a time: contiguous reads and one strided write each, several times faster than
    assigning the transposed view."""
    if v.ndim == 1:
        out[...] = v
    elif v.ndim == 2:
        for c in range(v.shape[0]):
            out[:, c] = v[c]
    else:  # a matrix: its components flattened, as a vector's (out is a fresh C-contiguous array or rows of one)
        _store(out.reshape(len(out), -1), v.reshape(-1, v.shape[-1]))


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


def reshape_comp(x, from_rank, shape):
    """float4 <-> float2x2 reinterpretation, row by row."""
    x = np.asarray(x)
    return x.reshape(shape + x.shape[from_rank:])
