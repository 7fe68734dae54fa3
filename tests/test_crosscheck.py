"""Cross-check: every sample pass drawn by the NumPy backend (float32) and by its GLSL in Mesa gives the same pixels.

Both draws use the same mesh, camera and uniforms (fxtool render's defaults); pixels on coverage edges are
left out (the two rasterizers may break ties differently). Passes whose pictures depend on conventions the
two paths do not share (textures, whose sampler states the GL path does not set up; VPOS, whose y origin
differs by design; discard/depth) are not compared here: their pixel shaders are compared against
references in tests/test_numpy*.py.
"""
import numpy as np
import pytest

import fxtool
from fxtool.ir import nodes as N
from fxtool.ir.types import SamplerType
from fxtool.proc.reach import reach

from conftest import all_samples

SIZE = (48, 48)
RTOL, ATOL = 1e-5, 1e-6
# Passes within float32 accuracy but not within 1e-5: Mesa's acos/tan/pow are not correctly rounded and the
# angle forms amplify it (GUIDE section 7 measures 6e-5 for the angle form against float64). Bound: absolute.
LOOSER = {("oren_nayar.fx", "on_angle"): 3e-4, ("oren_nayar_angle.fx", "oren_nayar_angle"): 3e-4,
          ("oren_nayar.fx", "eon_exact"): 5e-5}
# Uniforms without a standard semantic that must put the mesh in front of the camera (D3D clips z < 0, GL
# clips z < -w: with an identity light matrix half the sphere would be drawn by one path only).
EXTRA = {("shadow_map.fx", "shadow_depth"): "object_to_light_clip"}


def _gl_available():
    try:
        import moderngl
        moderngl.create_standalone_context(backend="egl", require=330).release()
        return True
    except Exception:
        return False


def _comparable(effect, p):
    if p.pixel_shader is None:
        return False
    r = reach(effect, [b.function for b in (p.vertex_shader, p.pixel_shader) if b is not None])
    if r.samplers or r.discards:
        return False
    for fn in r.functions:
        for prm in fn.params:
            sem = prm.semantic.name if prm.semantic else ""
            if sem in ("VPOS", "DEPTH", "VFACE") or (sem == "POSITION" and fn is p.pixel_shader.function):
                return False
        if fn.return_semantic is not None and fn.return_semantic.name == "DEPTH":
            return False
        for n in N.walk(fn.body):
            if isinstance(n, N.VarRef) and isinstance(n.var.type, SamplerType):
                return False
    st = p.pixel_shader.function.return_type
    if hasattr(st, "fields") and any(f.semantic and f.semantic.name in ("VPOS", "DEPTH") for f in st.fields):
        return False
    for fn in r.functions:
        for prm in fn.params:
            t = prm.type
            if hasattr(t, "fields") and any(f.semantic and f.semantic.name in ("VPOS", "VFACE", "DEPTH")
                                            for f in t.fields):
                return False
    return True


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
    if not _gl_available():
        pytest.skip("no headless GL (moderngl + Mesa EGL) on this machine")
    return True


def _interior(mask):
    m = mask.copy()
    m[1:, :] &= mask[:-1, :]
    m[:-1, :] &= mask[1:, :]
    m[:, 1:] &= mask[:, :-1]
    m[:, :-1] &= mask[:, 1:]
    return m


@pytest.mark.parametrize("path,technique,pass_", _cases())
def test_numpy_and_mesa_draw_the_same_pixels(gl, path, technique, pass_):
    from fxtool.back.numpy.render_command import render
    from fxtool.back.numpy.render import standard_matrices
    e = fxtool.load(path)
    sets = {}
    if (path.name, technique) in EXTRA:
        sets[EXTRA[(path.name, technique)]] = standard_matrices("sphere", *SIZE)["WORLDVIEWPROJECTION"]
    a = render(e, technique, pass_, size=SIZE, sets=sets)
    b = render(e, technique, pass_, size=SIZE, sets=sets, backend="gl")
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
    else:
        np.testing.assert_allclose(x[finite], y[finite], rtol=RTOL, atol=ATOL)
