"""The bench `gl` backend: GLSL of each BRDF entry drawn in Mesa with per-pixel inputs from float textures,
checked against the hand-written float64 references (pixels, not strings)."""

import numpy as np
import pytest

import fxtool
from brdf_reference import eon, fujii_on, lambert, qualitative_on
from fxtool.bench import domains as D
from fxtool.bench.adversarial import random_inputs
from fxtool.bench.entry import entry_inputs, find_entry
from fxtool.diagnostics import FxError
from helpers import SAMPLES

FX = str(SAMPLES / "brdf" / "oren_nayar.fx")
DOMAINS = {"TEXCOORD0": D.Domain("unit"), "TEXCOORD1": D.Domain("hemisphere", "TEXCOORD0"),
           "TEXCOORD2": D.Domain("hemisphere", "TEXCOORD0")}


@pytest.fixture(scope="module")
def ctx():
    from fxtool.bench.gl import shared_context
    try:
        return shared_context()
    except FxError as e:
        pytest.skip(f"no headless GL: {e}")


@pytest.fixture(scope="module")
def effect():
    return fxtool.load(FX)


def _runner(effect, entry, ctx, size=64):
    from fxtool.bench.gl import GLRunner
    return GLRunner(effect, entry, "COLOR0", 3, ports=entry_inputs(find_entry(effect, entry)), size=size, context=ctx)


@pytest.mark.parametrize("entry, model, tol", [
    ("ps_on_dot", "on", 2e-6), ("ps_on_rewrite", "on", 1e-4), ("ps_on_angle", "on", 1e-3),
    ("ps_on_fujii", "fujii", 2e-6), ("ps_eon_exact", "eon", 1e-4), ("ps_eon_approx", "eon", 2e-3),
    ("ps_lambert", "lambert", 1e-6)])
def test_gl_matches_hand_float64_reference(effect, ctx, entry, model, tol):
    rng = np.random.default_rng(7)
    inputs = random_inputs(DOMAINS, {}, 5000, rng)  # 5000 lanes: not a multiple of the 64-wide target
    n, light, v = (inputs[k].astype(np.float64) for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
    albedo = np.array([0.8, 0.6, 0.4])
    for rough in (0.0, 0.5, 1.0):
        out = _runner(effect, entry, ctx).evaluate(inputs, {"roughness": rough, "albedo": albedo})
        assert out.shape == (5000, 3)
        if model == "on":
            ref = qualitative_on(n, light, v, rough)[:, None] * albedo
        elif model == "fujii":
            ref = fujii_on(n, light, v, rough)[:, None] * albedo
        elif model == "eon":
            ref = eon(n, light, v, rough, albedo)
        else:
            ref = lambert(n, light)[:, None] * albedo
        err = np.abs(out - ref).max()
        assert err < tol, (entry, rough, err)
        assert err > 0 or model == "lambert" or rough == 0.0  # float32 really ran (not the float64 values)


def test_gl_time_draws_full_targets(effect, ctx):
    r = _runner(effect, "ps_lambert", ctx, size=128)
    inputs = random_inputs(DOMAINS, {}, 1000, np.random.default_rng(1))
    times, lanes = r.time([(inputs, {"roughness": 0.5, "albedo": [1, 1, 1]})] * 2, 3)
    assert lanes == 2 * 128 * 128 and len(times) == 3 and all(t > 0 for t in times)


def test_gl_rejects_an_entry_without_a_pass(effect, ctx):
    from fxtool.bench.gl import GLRunner
    with pytest.raises(FxError, match="no technique pass"):
        GLRunner(effect, "safe_normalize", context=ctx)
