"""Shader tests in pytest with fxtool's plugin (docs/testing.md): a BRDF against a float64 NumPy reference, a pass
against a golden image, NumPy against Mesa, hypothesis properties, and a test over every entry."""
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings

import fxtool
from fxtool.testing import assert_close, strategies

pytestmark = pytest.mark.fxtool("brdf.fx")
PS = fxtool.load(str(Path(__file__).with_name("brdf.fx"))).compile_numpy("ps_main")  # for the property tests
ALBEDO = np.array([0.8, 0.6, 0.4])  # the effect's defaults


def oren_nayar_reference(n, light, v, sigma):
    """The qualitative Oren-Nayar model in float64, from the angles: theta by arccos, phi by the azimuths."""
    n, light, v = (x / np.linalg.norm(x, axis=1, keepdims=True) for x in (n, light, v))
    theta_i = np.arccos(np.clip((n * light).sum(1), -1, 1))
    theta_r = np.arccos(np.clip((n * v).sum(1), -1, 1))
    alpha, beta = np.maximum(theta_i, theta_r), np.minimum(theta_i, theta_r)
    li = light - (n * light).sum(1, keepdims=True) * n
    vr = v - (n * v).sum(1, keepdims=True) * n
    cos_phi = (li * vr).sum(1) / (np.linalg.norm(li, axis=1) * np.linalg.norm(vr, axis=1))
    a = 1 - 0.5 * sigma ** 2 / (sigma ** 2 + 0.33)
    b = 0.45 * sigma ** 2 / (sigma ** 2 + 0.09)
    return np.cos(theta_i) * (a + b * np.maximum(0, cos_phi) * np.sin(alpha) * np.tan(beta))


def upper_hemisphere_directions(count=200, seed=1):
    """Normals, and light and view directions above them, away from grazing angles and from the normal."""
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    out = [n]
    for _ in range(2):
        d = rng.normal(size=(count, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        out.append(np.where(((d * n).sum(1) < 0)[:, None], -d, d))
    cos = [(d * n).sum(1) for d in out[1:]]
    keep = (cos[0] > 0.1) & (cos[1] > 0.1) & (cos[0] < 0.99) & (cos[1] < 0.99)
    return tuple(x[keep] for x in out)


@pytest.mark.parametrize("sigma", [0.0, 0.3, 1.0])
def test_ps_main_matches_the_float64_reference(fx_entry, sigma):
    n, light, v = upper_hemisphere_directions()
    inputs = {"normal_world": n, "light_world": light * 4.0, "view_world": v}  # inputs by name; the shader normalizes
    out = fx_entry("ps_main")(inputs, {"roughness": sigma})
    expected = np.concatenate([ALBEDO * oren_nayar_reference(n, light, v, sigma)[:, None], np.ones((len(n), 1))], 1)
    assert_close(out, {"COLOR0": expected}, rtol=2e-5, atol=2e-6, inputs=inputs)


def test_the_pass_draws_its_golden_image(fx_pass, fx_image_regression):
    images = fx_pass("lit", "p0")("sphere", size=(48, 48))
    assert set(images) == {"COLOR0"} and images["COLOR0"].shape == (48, 48, 4)
    fx_image_regression(images["COLOR0"])


def test_numpy_and_mesa_draw_the_pass_alike(fx_gpu_agree):
    cpu, gpu = fx_gpu_agree("lit", "p0", size=(48, 48))
    assert (cpu[..., 3] > 0).sum() > 500  # the sphere is drawn


@settings(max_examples=30, deadline=None)
@given(strategies.arguments(PS))
def test_never_nan_inside_the_domain(args):
    assert np.isfinite(PS(*args)["COLOR0"]).all()


@settings(max_examples=30, deadline=None)
@given(strategies.arguments(PS))
def test_reflected_light_stays_within_the_energy_bound(args):
    # cos(theta_i) * sin(alpha) * tan(beta) <= 1, so the diffuse factor is at most A + B
    inputs, uniforms = args
    s2 = np.float64(uniforms["roughness"]) ** 2
    bound = 1 - 0.5 * s2 / (s2 + 0.33) + 0.45 * s2 / (s2 + 0.09)
    rgb = PS(inputs, uniforms)["COLOR0"][:, :3]
    assert (rgb >= 0).all()
    assert (rgb <= uniforms["albedo"] * uniforms["light_color"] * bound * (1 + 1e-5) + 1e-6).all()


def test_every_entry_runs(fx_entry_name, fx_entry):
    shader = fx_entry()
    assert shader.entry == fx_entry_name and shader.stage in ("vertex", "pixel")
