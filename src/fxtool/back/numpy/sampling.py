"""Texture sampling of the NumPy backend: sampler states, addressing, point and linear filtering, and the mip
level D3D9 selects (tex2Dlod, tex2Dgrad, tex2Dbias on a MipChain); generated code reads it through runtime."""
from __future__ import annotations

import itertools

import numpy as np


_ADDRESS = {"wrap": "wrap", "clamp": "clamp", "mirror": "mirror", "border": "border", "mirroronce": "mirroronce"}


class SamplerState(tuple):
    """(linear filtering, address per axis, border colour) of a sampler, the magnification filter's; the
    attributes say how mip levels are chosen: `min_linear` (the minification filter), `mip` ("none", "point"
    or "linear": D3D9's MipFilter), `lod_bias` (MipMapLodBias) and `max_level` (MaxMipLevel, the most detailed
    level used)."""
    min_linear: bool
    mip: str
    lod_bias: float
    max_level: int


_FILTERS = {0: "none", 1: "point", 2: "linear", 3: "anisotropic"}  # D3DTEXTUREFILTERTYPE values


def _is_linear(name) -> bool:
    return any(w in name for w in ("linear", "anisotropic", "gaussian", "pyramidal"))


def _filter_name(v) -> str:
    return _FILTERS.get(v, "point") if isinstance(v, int) and not isinstance(v, bool) else str(v).lower()


def sampler_state(states):
    """Normalise sampler_state entries {name: value} to a SamplerState: (filter, address per axis, border
    color), and how mip levels are chosen."""
    s = {k.lower(): v for k, v in states.items()}
    mag = _filter_name(s.get("magfilter", s.get("minfilter", s.get("filter", "point"))))
    linear = _is_linear(mag)
    addr = tuple(_ADDRESS.get(str(s.get("address" + a, "wrap")).lower(), "wrap") for a in "uvw")
    border = s.get("bordercolor", 0)
    if isinstance(border, (int, float)) and not isinstance(border, bool):
        b = int(border)  # D3DCOLOR 0xAARRGGBB
        border = (((b >> 16) & 255) / 255.0, ((b >> 8) & 255) / 255.0, (b & 255) / 255.0, ((b >> 24) & 255) / 255.0)
    out = SamplerState((linear, addr, np.asarray(border, dtype=np.float64).reshape(-1)[:4] if np.size(border) >= 4
                        else np.zeros(4)))
    out.min_linear = _is_linear(_filter_name(s.get("minfilter", s.get("filter", mag))))
    if "mipfilter" in s:
        mip = _filter_name(s["mipfilter"])
    elif "filter" in s:  # D3D10's Filter names the mip filter last (MIN_MAG_MIP_LINEAR, ANISOTROPIC)
        f = _filter_name(s["filter"])
        mip = "linear" if f.endswith("mip_linear") or "anisotropic" in f else "point"
    else:
        mip = "none"  # D3D9's default
    out.mip = "linear" if _is_linear(mip) else "none" if mip in ("none", "0") else "point"
    out.lod_bias = float(s.get("mipmaplodbias", 0.0))
    out.max_level = int(s.get("maxmiplevel", 0))
    return out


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


_FAR = float(1 << 20)  # texture coordinates beyond this are taken as this (whole texels, exact in float64)


def sample(tex, coords, state, dtype):
    """Sample a 1D/2D/3D texture (…, W, 4) (one mip level) at coordinates (…, d) in [0, 1] units.
    Texture axis order: the last spatial axis is u, the one before v, then w (row 0 = v 0)."""
    linear, addr, border = state[:3]
    coords = np.asarray(coords, dtype=np.float64)
    d = coords.shape[-1]
    spatial = tex.shape[:-1]
    if len(spatial) < d:
        tex = tex.reshape((1,) * (d - len(spatial)) + tex.shape)
        spatial = tex.shape[:-1]
    sizes = spatial[::-1][:d]  # size along u, v, w
    batch = coords.shape[:-1]
    # an infinite coordinate (tex2Dproj by w = 0) is far outside: clamping reaches the last texel, not NaN
    flat = np.nan_to_num(coords.reshape(-1, d), nan=0.0, posinf=_FAR, neginf=-_FAR)
    corners = []
    for a in range(d):
        x = flat[:, a] * sizes[a]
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
    linear, _addr, border = state[:3]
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


def _sample_level(tex, c, state, dim, dtype):
    if dim == "CUBE":
        return sample_cube(tex, c, state, dtype)
    return sample(tex, c, state, dtype)


def tex(s, coords, dtype):
    """Sample a sampler value (texture or MipChain, SamplerState, dimension) at coordinates (d, lanes): a (4,
    lanes) colour, from mip level 0 (the implicit level of tex2D is not computed). The samplers work lanes
    first."""
    return np.moveaxis(_sample_level(_levels(s[0])[0], _coords(s, coords), s[1], s[2], dtype), -1, 0)


class MipChain(tuple):
    """A texture's mip levels, level 0 (the largest) first, each an array of the dimension's shape: a texture
    value of the NumPy backend where the shader selects levels (tex2Dlod, tex2Dgrad, tex2Dbias)."""


class MissingTexture:
    """The texture of a sampler array's element that the call does not give: an error only when sampled."""

    def __init__(self, message: str):
        self.message = message


def _levels(t) -> tuple:
    if isinstance(t, MissingTexture):
        raise ValueError(t.message)
    return t if isinstance(t, MipChain) else (t,)


def _coords(s, coords):
    """The coordinates of a lookup's argument (components first; a 1D lookup's may be a scalar), lanes first:
    1D one, 2D two, 3D and cube three (a float4 argument carries the level or bias in w)."""
    c = np.asarray(coords)
    if c.ndim <= 1 and s[2] == "1D":
        c = c.reshape((1,) + (c.shape or (1,)))
    return np.moveaxis(c[:{"1D": 1, "2D": 2, "3D": 3, "CUBE": 3}[s[2]]], 0, -1)


def _texel_sizes(s):
    """Level 0's size along u, v, w (a cube face's side along each)."""
    t = _levels(s[0])[0]
    if s[2] == "CUBE":
        return (t.shape[1],) * 3
    spatial = t.shape[:-1]
    return spatial[::-1][:{"1D": 1, "2D": 2, "3D": 3}[s[2]]]


def _rho(s, c, dx, dy):
    """D3D's scale factor of a lookup from the coordinates' derivatives (k, lanes): the longer of the two
    derivative vectors in texels of level 0 (a cube's over twice the major axis, the face's projection)."""
    sizes = np.asarray(_texel_sizes(s), dtype=np.float64)
    dx, dy = _coords(s, dx).astype(np.float64), _coords(s, dy).astype(np.float64)
    if s[2] == "CUBE":
        major = 2.0 * np.max(np.abs(c), axis=-1, keepdims=True)
        major = np.where(major == 0, 1.0, major)
        dx, dy = dx / major, dy / major
    return np.maximum(np.sqrt(np.sum((dx * sizes) ** 2, -1)), np.sqrt(np.sum((dy * sizes) ** 2, -1)))


def _lookup(s, c, lod, dtype):
    """Sample at coordinates c (lanes, k) with the level of detail `lod` (lanes,) as D3D9 selects levels: the
    minification filter where lod > 0, else the magnification one (a texture without mip levels takes the
    magnification filter throughout, as tex does); MipFilter none: level MaxMipLevel; point: the nearest level;
    linear: the two levels around lod, blended. Levels below MaxMipLevel are not used and the last level holds
    beyond the chain."""
    state = s[1]
    levels = _levels(s[0])
    lod = np.asarray(lod, dtype=np.float64).reshape(-1)  # a value the same in every lane has one
    lanes = max(c.shape[0], lod.shape[0])
    c = np.broadcast_to(c, (lanes, c.shape[1]))
    lod = np.broadcast_to(lod, (lanes,)) + state.lod_bias
    lod = np.nan_to_num(lod, nan=0.0, posinf=64.0, neginf=-64.0)
    top, last = min(state.max_level, len(levels) - 1), len(levels) - 1
    if state.mip == "none":
        weights = {top: np.ones(lanes)}
    elif state.mip == "point":
        nearest = np.clip(np.floor(lod + 0.5), top, last).astype(int)
        weights = {int(i): (nearest == i).astype(np.float64) for i in np.unique(nearest)}
    else:
        x = np.clip(lod, top, last)
        lo = np.floor(x).astype(int)
        frac = x - lo
        weights = {}
        for i in np.unique(lo):
            at = lo == i
            weights[int(i)] = weights.get(int(i), 0.0) + np.where(at, 1.0 - frac, 0.0)
            if i + 1 <= last:
                weights[int(i) + 1] = weights.get(int(i) + 1, 0.0) + np.where(at, frac, 0.0)
    minifying = lod > 0
    out = np.zeros((lanes, 4))
    for level, w in weights.items():
        if not np.any(w):
            continue
        mag = _sample_level(levels[level], c, state, s[2], np.float64)
        if len(levels) > 1 and state.min_linear != state[0] and minifying.any():
            mins = _sample_level(levels[level], c, SamplerState((state.min_linear,) + tuple(state[1:3])), s[2],
                                 np.float64)
            mag = np.where(minifying[:, None], mins, mag)
        out += w[:, None] * mag
    return np.moveaxis(out.astype(dtype), -1, 0)


def tex_lod(s, coords, dtype):
    """tex2Dlod (SampleLevel): the level of detail is the coordinates' w."""
    c = np.asarray(coords, dtype=np.float64)
    return _lookup(s, _coords(s, c), c[3], dtype)


def tex_grad(s, coords, dx, dy, dtype, bias=0.0):
    """tex2Dgrad (SampleGrad, tex2D(s, t, ddx, ddy)): the level of detail from the coordinates' derivatives dx
    and dy (components first), plus `bias`."""
    c = _coords(s, coords)
    with np.errstate(divide="ignore"):
        return _lookup(s, c, np.log2(_rho(s, c, dx, dy)) + bias, dtype)


def tex_bias(s, coords, dx, dy, dtype):
    """tex2Dbias (SampleBias): tex_grad with the implicit derivatives across the pixel quad, biased by the
    coordinates' w."""
    return tex_grad(s, coords, dx, dy, dtype, np.asarray(coords, dtype=np.float64)[3])
