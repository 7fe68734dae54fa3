"""Cross-check: every sample pass drawn by the NumPy backend (float32) and by its GLSL in Mesa gives the same pixels.

Both draws use the same mesh, camera, uniforms and textures, fed to GL through the reflection only; the
textures and the comparison (coverage edges left out, a few texel flips allowed for point and cube lookups)
are gl_util.smooth_textures and gl_util.assert_same_pixels, shared with tests/run/test_crosscheck_corpus.py.
VPOS: the GLSL backend keeps GL's lower-left origin (documented in the reflection), so the NumPy side is
rendered with the same origin; VFACE keeps D3D's clockwise front faces on both sides.
"""
import pytest

import fxtool

from gl_util import assert_same_pixels, smooth_textures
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
# Uniforms without a standard semantic that must put the mesh in front of the camera (D3D clips z < 0, GL
# clips z < -w: with an identity light matrix half the sphere would be drawn by one path only).
EXTRA = {("shadow_map.fx", "shadow_depth"): "object_to_light_clip"}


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


@pytest.mark.parametrize("path,technique,pass_", _cases())
def test_numpy_and_mesa_draw_the_same_pixels(gl_ctx, path, technique, pass_):
    from fxtool.back.glsl import emit_pass
    from fxtool.run.render import render, standard_matrices
    e = fxtool.load(path)
    sets = {}
    if (path.name, technique) in EXTRA:
        sets[EXTRA[(path.name, technique)]] = standard_matrices("sphere", *SIZE)["WORLDVIEWPROJECTION"]
    textures = smooth_textures(e)
    # VPOS: the GLSL backend keeps GL's lower-left origin (documented); the NumPy side is asked for the same
    a = render(e, technique, pass_, size=SIZE, sets=sets, textures=textures, vpos_origin="lower-left")
    b = render(e, technique, pass_, size=SIZE, sets=sets, backend="gl", textures=textures)
    assert_same_pixels(a, b, emit_pass(e, technique, pass_).reflection, LOOSER.get((path.name, technique)),
                       RTOL, ATOL)
