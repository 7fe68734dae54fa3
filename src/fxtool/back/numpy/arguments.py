"""How a generated shader's call arguments are bound: varying inputs, uniforms and textures, each by name.

The one calling convention of every entry (docs/numpy.md): inputs by semantic (`TEXCOORD0`) or by parameter or
field name (`uv`, `IN.uv`); uniforms by name (globals and `uniform` parameters; a pass's compile arguments and
initializers are the defaults); textures by sampler, texture or sampler-parameter name, float32 `(H, W, 4)` for
2D (row 0 is v = 0), `(6, S, S, 4)` for cubes, `(D, H, W, 4)` for volumes, `(W, 4)` for 1D. A missing or
mis-shaped value is a ValueError naming it, the shape and dtype expected and the names accepted.
"""
from __future__ import annotations

import numpy as np

from .sampling import MipChain, MissingTexture

_D3D9_DEFAULT = np.array([0.0, 0.0, 0.0, 1.0])  # an input register's value where the vertex data has no component


class _Missing:
    """A uniform given no value that only a pass's compile argument reads: an error only if the entry's parameter
    it feeds is not given by its own name either (`bound_uniform`)."""
    __slots__ = ()

    def __repr__(self):
        return "MISSING"


MISSING = _Missing()


def unset(name):
    """The value of uniform `name` when it is not given and only a compile argument reads it: MISSING."""
    return MISSING


def _names(names) -> str:
    return ", ".join(repr(n) for n in names if n)


def _dtype_name(dtype) -> str:
    return np.dtype(dtype).name


def check_inputs(inputs, ambiguous):
    """A key of `inputs` that names different inputs (a semantic of one, the name of another) is an error."""
    for key, meanings in ambiguous.items():
        if key in inputs:
            raise ValueError(f"input key '{key}' is ambiguous: it names {meanings}; use a key that names one input")


def check_uniforms(uniforms, samplers):
    """A sampler or texture passed among the uniforms: it belongs in `textures`, named there."""
    for key in samplers:
        if key in uniforms:
            raise ValueError(f"'{key}' is a {samplers[key]}: pass its texture in textures= (float32 (H, W, 4) for "
                             "2D, (6, S, S, 4) for a cube, (D, H, W, 4) for a volume), not among the uniforms")


def bind_input(inputs, key, comps, rank, dtype, optional=False, names=(), what=""):
    """Fetch a varying input by semantic key (`TEXCOORD0`; `NORMAL` accepted for index 0) or by one of `names`
    (the parameter or field name, its dotted path), given as (N, k), as the components-first (k, N) array the
    generated code works on (one contiguous row per component). Missing trailing components take D3D's
    defaults (0, 0, 0, 1); extra ones are dropped."""
    v, found = None, None
    for k in key_variants(key):
        if _has(inputs, k):
            v, found = inputs[k], k
            break
    for k in names:
        if k != found and _has(inputs, k):
            if found is not None and inputs[k] is not v:
                raise ValueError(f"input {what or key} is given twice, as '{found}' and as '{k}'")
            v, found = inputs[k], k
    if found is None and isinstance(inputs, D3D9Inputs):
        v, found = inputs[key], key  # D3D9's default register value
    want = f"(N, {', '.join(map(str, comps))})" if comps else "(N,)"
    about = f"{what + ': ' if what else ''}shape {want}, {_dtype_name(dtype)}; accepted keys: " \
            f"{_names((key,) + tuple(names))}"
    if v is None and optional:
        return np.zeros(comps + (1,), dtype)
    if v is None:
        raise ValueError(f"missing shader input '{key}' ({about}; given: {', '.join(sorted(inputs)) or 'none'})")
    a = np.asarray(v, dtype=dtype)
    if rank == 0:
        if a.ndim == 2 and a.shape[1] >= 1:
            a = a[:, 0]
        if a.ndim != 1:
            raise ValueError(f"input '{found}' must have shape (N,), not {a.shape} ({about})")
        return a
    if rank == 2:
        if a.ndim < 1 or a[0].size != int(np.prod(comps)):
            raise ValueError(f"input '{found}' must have shape {want}, not {a.shape} ({about})")
        return np.ascontiguousarray(np.moveaxis(a.reshape(a.shape[0], *comps), 0, -1))
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2:
        raise ValueError(f"input '{found}' must have shape (N, {comps[0]}), not {a.shape} ({about})")
    k = comps[0]
    out = np.empty((k, a.shape[0]), dtype)
    have = min(k, a.shape[1])
    out[:have] = a[:, :have].T  # the transpose, once per block
    if have < k:
        out[have:] = _D3D9_DEFAULT[have:k, None]
    return out


def bind_matrix_input(inputs, keys, shape, packing, dtype, names=(), what=""):
    """A matrix input (R, C, N) from its D3D9 registers `keys` (SEMn, SEMn+1, ...; each (N, k): the matrix's
    columns, or rows when `packing` is row_major), as the GLSL backend's attributes take it. The whole matrix
    under the first key or one of `names`, (N, R, C) or (N, R*C) in HLSL row order, is taken too."""
    rows, cols = shape
    first = next((inputs[k] for k in (*key_variants(keys[0]), *names) if _has(inputs, k)), None)
    if first is not None and np.ndim(first) >= 2 and np.size(first) == len(first) * rows * cols:
        return bind_input(inputs, keys[0], shape, 2, dtype, names=names, what=what)
    size = cols if packing == "row_major" else rows
    regs = np.stack([bind_input(inputs, k, (size,), 1, dtype, what=what) for k in keys])  # (registers, size, N)
    return np.ascontiguousarray(regs if packing == "row_major" else regs.transpose(1, 0, 2))


class D3D9Inputs(dict):
    """Inputs where a missing semantic reads D3D9's default register value (0, 0, 0, 1)."""

    def __init__(self, inputs, n=None):
        super().__init__(inputs)
        self.n = batch_size(inputs, n)

    def __contains__(self, key):
        return True

    def __bool__(self):  # `inputs or {}` must keep the defaults even when nothing is given
        return True

    def __getitem__(self, key):
        for k in key_variants(key):
            if dict.__contains__(self, k):
                return dict.__getitem__(self, k)
        return np.tile(np.array([0.0, 0.0, 0.0, 1.0]), (self.n, 1))


def _has(inputs, key) -> bool:
    """Is `key` given (a D3D9Inputs holds every key: only those really given count here)?"""
    return dict.__contains__(inputs, key) if isinstance(inputs, D3D9Inputs) else key in inputs


def key_variants(key):
    yield key
    base = key.rstrip("0123456789")
    if key[len(base):] == "0":
        yield base
    if key.startswith("VPOS"):
        yield "POSITION" + key[4:]
        if key == "VPOS0":
            yield "POSITION"


def batch_size(inputs, n=None):
    for v in inputs.values():
        s = np.shape(v)
        if s:
            return s[0]
    return 1 if n is None else n


# --------------------------------------------------------------------------- uniforms
def uniform(uniforms, name, desc):
    """Convert a uniform value from its HLSL shape (scalar (), vector (n,), matrix (R, C), arrays lead) to the
    generated code's: components first, then a lane axis of 1 (scalars stay 0-d)."""
    v = uniforms[name]
    return convert_uniform(v, desc, name)


def bound_given(value, name, names) -> bool:
    """True when the uniform a pass's compile argument binds to the entry's parameter `name` has a value; else
    the error naming both (the parameter was not given by its own name either)."""
    if value is MISSING:
        raise ValueError(f"missing uniform '{name}' (no value given for it or for what the pass binds to it; "
                         f"accepted names: {_names(names)})")
    return True


def convert_static(v, d, name):
    """A value the generated code computed (an initializer, a preshader) to its HLSL shape: one already in the
    lane-last layout (components..., lanes) is kept as it is, per field and element; others as a uniform."""
    if isinstance(d, tuple) and d[0] == "n":
        a = np.asarray(v, dtype=d[2])
        if a.ndim == len(d[1]) + 1 and a.shape[:-1] == d[1]:
            return a
        return convert_uniform(a, d, name)
    if isinstance(d, tuple) and d[0] == "u":
        a = np.asarray(v, dtype=d[3])
        if a.ndim == len(d[2]) + 2 and a.shape[:-1] == (d[1],) + d[2]:
            return a
        return convert_uniform(a, d, name)
    if isinstance(d, tuple) and d[0] == "a":
        return [convert_static(x, d[2], f"{name}[{i}]") for i, x in enumerate(v)]
    if isinstance(v, dict):
        return convert_uniform(v, d, name)
    obj = object.__new__(d)
    for f, fd in zip(d._fields, d._descs):
        setattr(obj, f, convert_static(getattr(v, f), fd, f"{name}.{f}"))
    return obj


def _as_array(v, dtype, name, shape):
    try:
        return np.asarray(v, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"uniform '{name}' must be numbers of shape {shape}, {_dtype_name(dtype)}, not "
                         f"{type(v).__name__}") from None


def convert_uniform(v, d, name):
    if isinstance(d, tuple) and d[0] == "n":
        a = _as_array(v, d[2], name, d[1])
        if a.shape != d[1]:
            if a.ndim == 1 and a.size == int(np.prod(d[1])):  # flat values, row by row
                a = a.reshape(d[1])
            elif a.ndim == 0:
                a = np.broadcast_to(a, d[1]).copy()
            else:
                raise ValueError(f"uniform '{name}' must have shape {d[1]}, not {a.shape} ({_dtype_name(d[2])})")
        return a[..., None] if d[1] else a
    if isinstance(d, tuple) and d[0] == "u":  # uniform numeric array: (count, ...) ndarray
        want = (d[1],) + d[2]
        a = _as_array(v, d[3], name, want)
        if a.shape != want:
            if a.ndim == 1 and a.size == int(np.prod(want)):
                return a.reshape(want)[..., None]
            if a.ndim >= 1 and a.shape[0] < d[1] and a.shape[1:] == d[2]:  # fewer elements given: zero-fill
                out = np.zeros(want, d[3])
                out[:a.shape[0]] = a
                return out[..., None]
            raise ValueError(f"uniform '{name}' must have shape {want}, not {a.shape} ({_dtype_name(d[3])})")
        return a[..., None]  # (count, components..., 1): an element is a value of the lane-last layout
    if isinstance(d, tuple) and d[0] == "a":
        if not isinstance(v, (list, tuple, np.ndarray)) or len(v) != d[1]:
            raise ValueError(f"uniform '{name}' must be a sequence of {d[1]} elements")
        return [convert_uniform(x, d[2], f"{name}[{i}]") for i, x in enumerate(v)]
    obj = object.__new__(d)
    for f, h, fd in zip(d._fields, d._hlsl_names or d._fields, d._descs):
        if isinstance(v, dict):
            if h not in v:
                raise ValueError(f"uniform '{name}' (struct) has no value for its field '{h}' (fields: "
                                 f"{_names(d._hlsl_names or d._fields)})")
            fv = v[h]
        elif hasattr(v, f):
            fv = getattr(v, f)
        else:
            raise ValueError(f"uniform '{name}' is a struct: give a dict by field name, not {type(v).__name__}")
        setattr(obj, f, convert_uniform(fv, fd, f"{name}.{h}"))
    return obj


def missing_uniform(name, about=""):
    raise ValueError(f"missing uniform '{name}' ({about + '; ' if about else ''}no value given and no initializer)")


# --------------------------------------------------------------------------- textures
_TEXTURE_SHAPES = {"1D": "(W, 4)", "2D": "(H, W, 4), row 0 is v = 0", "3D": "(D, H, W, 4)",
                   "CUBE": "(6, S, S, 4), faces +X -X +Y -Y +Z -Z"}
_TEXTURE_NDIM = {"1D": (2, 3), "2D": (3,), "3D": (4,), "CUBE": (4,)}


def texture(textures, names, dim, optional=False):
    """The texture array for a sampler, looked up by sampler name, then texture name, then the names of the
    entry parameters a pass binds the sampler to (a sampling.MipChain: each level so). Integer data is scaled
    to [0, 1] (uint8 by 255) and 1 to 3 channels are widened to RGBA (missing ones 0, alpha 1). `optional`
    (a sampler array's element): a missing one is an error only where it is sampled."""
    for n in names:
        if n is not None and n in textures:
            given = textures[n]
            if isinstance(given, MipChain):
                if not given:
                    raise ValueError(f"texture '{n}' for sampler '{names[0]}' is a MipChain without levels")
                return MipChain(_texture_level(level, n, names, dim) for level in given)
            return _texture_level(given, n, names, dim)
    expected = f"{dim} texture: shape {_TEXTURE_SHAPES.get(dim, '(..., 4)')}, float32"
    message = f"missing texture for sampler '{names[0]}' ({expected}; accepted names: {_names(names)})"
    if optional:
        return MissingTexture(message)
    raise ValueError(message)


def _texture_level(given, n, names, dim):
    """One texture array (or mip level) given for sampler names[0] under the name n, checked and converted."""
    expected = f"{dim} texture: shape {_TEXTURE_SHAPES.get(dim, '(..., 4)')}, float32"
    t = np.asarray(given)
    if t.dtype.kind not in "fiub":
        raise ValueError(f"texture '{n}' must be numbers ({expected}), not {t.dtype}")
    if t.dtype.kind != "f":
        t = t.astype(np.float32) / (255.0 if t.dtype == np.uint8 else 1.0)
    if t.ndim and t.shape[-1] != 4:
        t = _to_rgba(t)
    ok = t.ndim in _TEXTURE_NDIM.get(dim, (t.ndim,))
    if dim == "CUBE" and ok:
        ok = t.shape[0] == 6 and t.shape[1] == t.shape[2]
    if not ok or 0 in t.shape:
        raise ValueError(f"texture '{n}' for sampler '{names[0]}' must have {expected}, not "
                         f"{np.shape(given)}")
    return t


def _to_rgba(t):
    if t.shape[-1] in (1, 2, 3):
        c = t.shape[-1]
        fill = np.array([0, 0, 0, 1], t.dtype)[c:]
        return np.concatenate([t, np.broadcast_to(fill, t.shape[:-1] + (4 - c,))], axis=-1)
    return np.broadcast_to(t[..., None], t.shape + (4,))
