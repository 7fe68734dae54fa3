"""Cross-check: every sample pass drawn by the NumPy backend (float32) and by its GLSL in Mesa gives the same pixels.

Both draws use the same mesh, camera, uniforms and textures, fed to GL through the reflection only; pixels on
coverage edges are left out (the two rasterizers may break ties differently). Textures are smooth functions
(periodic in u and v, continuous across cube faces), so a lookup turns the last-bit differences of the two
paths' texture coordinates into equally small colour differences; a point-sampled lookup (or a cube lookup near a face edge:
D3D9 filters each face on its own) can still land on the neighbouring texel where a coordinate sits on a
boundary, and is allowed that on a few pixels.
VPOS: the GLSL backend keeps GL's lower-left origin (documented in the reflection), so the NumPy side is
rendered with the same origin; VFACE keeps D3D's clockwise front faces on both sides.
"""
import numpy as np
import pytest

import fxtool

from helpers import all_samples

SIZE = (48, 48)
RTOL, ATOL = 1e-5, 1e-6
# Passes within float32 accuracy but not within 1e-5: Mesa's acos/tan/pow are not correctly rounded and the
# angle forms amplify it (docs/design.md: the angle form's float32 error against float64). Bound: absolute.
LOOSER = {("oren_nayar.fx", "on_angle"): 3e-4, ("oren_nayar_angle.fx", "oren_nayar_angle"): 3e-4,
          ("oren_nayar.fx", "eon_exact"): 5e-5,
          # the detail map is read at uv * DETAIL_SCALE (8): the coordinates' rounding difference grows with it
          ("textured.fx", "textured"): 1e-5,
          # sqrt(b * b - c) cancels near each impostor's silhouette: input rounding grows about a thousandfold
          ("sphere_impostor.fx", "sphere_impostors"): 3e-4}
TEXELS = 32
POINT_FLIP_PIXELS = 0.02  # fraction of pixels where jumping lookups (env_map has two a pixel) may differ, by <= one texel step
TEXEL_STEP = 2 * np.pi * 0.4 / TEXELS  # largest difference between neighbouring texels of the smooth textures
# Uniforms without a standard semantic that must put the mesh in front of the camera (D3D clips z < 0, GL
# clips z < -w: with an identity light matrix half the sphere would be drawn by one path only).
EXTRA = {("shadow_map.fx", "shadow_depth"): "object_to_light_clip"}


def _smooth(u, v, w=0.0):
    """Four channels of smooth periodic functions of texture coordinates in [0, 1]."""
    k = 2 * np.pi
    return np.stack([0.5 + 0.4 * np.sin(k * u) * np.cos(k * v), 0.5 + 0.4 * np.cos(k * (u + w)),
                     0.5 + 0.4 * np.sin(k * (v + w)), 0.75 + 0.2 * np.cos(k * (u - v))], -1)


def smooth_textures(effect):
    """A smooth texture per sampler of the effect, in the NumPy backend's layout (row 0 = v 0)."""
    from fxtool.ir.types import SamplerType
    c = (np.arange(TEXELS) + 0.5) / TEXELS
    out = {}
    for g in effect.globals:
        if not isinstance(g.type, SamplerType):
            continue
        if g.type.dim == "1D":
            out[g.name] = _smooth(c, 0.25 * c)
        elif g.type.dim == "3D":
            w, v, u = np.meshgrid(c, c, c, indexing="ij")
            out[g.name] = _smooth(u, v, w)
        elif g.type.dim == "CUBE":
            # each texel holds a smooth function of its direction, so neighbouring faces meet continuously
            v, u = np.meshgrid(2 * c - 1, 2 * c - 1, indexing="ij")
            one = np.ones_like(u)
            dirs = [(one, -v, -u), (-one, -v, u), (u, one, v), (u, -one, -v), (u, -v, one), (-u, -v, -one)]
            faces = []
            for x, y, z in dirs:
                n = np.sqrt(x * x + y * y + z * z)
                faces.append(np.stack([0.5 + 0.4 * x / n, 0.5 + 0.4 * y / n, 0.5 + 0.4 * z / n, one], -1))
            out[g.name] = np.stack(faces)
        else:
            v, u = np.meshgrid(c, c, indexing="ij")
            out[g.name] = _smooth(u, v)
    return out


def _discontinuous_lookups(reflection) -> bool:
    """Point filtering, and D3D9's per-face cube filtering, make a lookup jump where a coordinate crosses a
    texel boundary or a cube face edge."""
    return any(s["type"] == "samplerCube" or any(str(v).lower() in ("point", "none") for k, v in s["states"].items()
                                                  if k.lower() in ("magfilter", "minfilter"))
               for s in reflection["samplers"])


def _comparable(effect, p):
    """Every pass with a pixel shader, except one that takes POSITION as a direct parameter (D3D9 pixel
    shaders cannot read it; the GLSL backend maps it to gl_FragCoord, the NumPy renderer to the pixel centre)."""
    if p.pixel_shader is None:
        return False
    return not any(prm.semantic is not None and prm.semantic.name == "POSITION"
                   for prm in p.pixel_shader.function.params)


def _cases():
    out = []
    for path in all_samples():
        try:
            e = fxtool.load(path)
        except fxtool.FxError:
            continue
        for t in e.techniques:
            for p in t.passes:
                if _comparable(e, p):
                    out.append(pytest.param(path, t.name, p.name, id=f"{path.name}:{t.name}:{p.name}"))
    return out


@pytest.fixture(scope="module")
def gl():
    from gl_util import egl_context
    return egl_context()


def _interior(mask):
    m = mask.copy()
    m[1:, :] &= mask[:-1, :]
    m[:-1, :] &= mask[1:, :]
    m[:, 1:] &= mask[:, :-1]
    m[:, :-1] &= mask[:, 1:]
    return m


@pytest.mark.parametrize("path,technique,pass_", _cases())
def test_numpy_and_mesa_draw_the_same_pixels(gl, path, technique, pass_):
    from fxtool.run.render import render
    from fxtool.run.render import standard_matrices
    e = fxtool.load(path)
    sets = {}
    if (path.name, technique) in EXTRA:
        sets[EXTRA[(path.name, technique)]] = standard_matrices("sphere", *SIZE)["WORLDVIEWPROJECTION"]
    textures = smooth_textures(e)
    # VPOS: the GLSL backend keeps GL's lower-left origin (documented); the NumPy side is asked for the same
    a = render(e, technique, pass_, size=SIZE, sets=sets, textures=textures, vpos_origin="lower-left")
    b = render(e, technique, pass_, size=SIZE, sets=sets, backend="gl", textures=textures)
    cov_a = np.abs(a).sum(-1) > 0
    cov_b = np.abs(b).sum(-1) > 0
    both = _interior(cov_a) & _interior(cov_b)
    assert both.sum() > 100, "the pass draws (almost) nothing"
    assert (cov_a != cov_b).sum() <= 0.05 * cov_a.sum()  # coverage differs only along edges
    x, y = a[both], b[both]
    finite = np.isfinite(x) & np.isfinite(y)
    assert np.array_equal(np.isnan(x), np.isnan(y))
    bound = LOOSER.get((path.name, technique))
    if bound is not None:
        assert np.abs(x - y)[finite].max() <= bound
        return
    from fxtool.back.glsl import emit_pass
    if _discontinuous_lookups(emit_pass(e, technique, pass_).reflection):
        off = ~np.isclose(x, y, rtol=RTOL, atol=ATOL).all(-1)
        assert off.mean() <= POINT_FLIP_PIXELS, f"{off.mean():.2%} of pixels differ"
        assert np.abs(x - y)[finite].max() <= TEXEL_STEP
        x, y = x[~off], y[~off]
        finite = np.isfinite(x) & np.isfinite(y)
    np.testing.assert_allclose(x[finite], y[finite], rtol=RTOL, atol=ATOL)
