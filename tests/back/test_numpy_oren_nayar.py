"""NumPy backend on the Oren-Nayar samples: generated code against hand-written NumPy and hand-derived numbers."""
import numpy as np
import pytest

import fxtool
from fxtool.back.numpy import compile_entry

from helpers import SAMPLES

ALBEDO = np.array([0.8, 0.8, 0.8])


def unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def sat(x):
    return np.where(np.isnan(x), 0.0, np.clip(x, 0.0, 1.0))  # HLSL saturate: NaN -> 0


def rewrite_reference(n, light, v, roughness):
    """van Ouwerkerk's rewrite as listed in the seed, in float64 NumPy."""
    n, light, v = unit(n), unit(light), unit(v)
    r2 = roughness * roughness
    a = 1 - 0.5 * r2 / (r2 + 0.33)
    b = 0.45 * r2 / (r2 + 0.09)
    cos_i = sat((n * light).sum(-1))
    cos_r = sat((n * v).sum(-1))
    sin_theta = np.sqrt((1 - cos_i ** 2) * (1 - cos_r ** 2))
    lp = unit(light - cos_i[:, None] * n)
    vp = unit(v - cos_r[:, None] * n)
    cos_phi = sat((lp * vp).sum(-1))
    term = cos_phi * sin_theta / np.fmax(cos_i, cos_r)
    return cos_i * (a + b * term)


def angle_reference(n, light, v, roughness):
    """The textbook angle form (samples/oren_nayar_angle.fx), in float64 NumPy."""
    n, light, v = unit(n), unit(light), unit(v)
    r2 = roughness * roughness
    a = 1 - 0.5 * r2 / (r2 + 0.33)
    b = 0.45 * r2 / (r2 + 0.09)
    cos_i = sat((n * light).sum(-1))
    cos_r = sat((n * v).sum(-1))
    ti, tr = np.arccos(cos_i), np.arccos(cos_r)
    lp = unit(light - cos_i[:, None] * n)
    vp = unit(v - cos_r[:, None] * n)
    cos_phi = (lp * vp).sum(-1)
    alpha, beta = np.fmax(ti, tr), np.fmin(ti, tr)
    return cos_i * (a + b * np.fmax(0, cos_phi) * np.sin(alpha) * np.tan(beta))


def random_directions(count, seed):
    rng = np.random.default_rng(seed)
    n = unit(rng.normal(size=(count, 3)))

    def hemi():
        d = unit(rng.normal(size=(count, 3)))
        d = np.where(((d * n).sum(-1) < 0)[:, None], -d, d)
        return d
    light, v = hemi(), hemi()
    keep = ((light * n).sum(-1) > 0.02) & ((v * n).sum(-1) > 0.02)  # away from grazing, where the forms blow up
    return n[keep], light[keep] * 3.0, v[keep] * 0.5  # unnormalised inputs: the shader normalises


@pytest.fixture(scope="module")
def effects():
    return {"rewrite": fxtool.load(SAMPLES / "oren_nayar.fx"), "angle": fxtool.load(SAMPLES / "oren_nayar_angle.fx")}


def run(effect, n, light, v, roughness, dtype="float32"):
    ps = compile_entry(effect, "ps_main", dtype=dtype)
    out = ps({"TEXCOORD0": n, "TEXCOORD1": light, "TEXCOORD2": v}, {"roughness": roughness})["COLOR0"]
    assert out.dtype == np.dtype(dtype)
    assert np.all(out[:, 3] == 1)
    return out[:, :3].astype(np.float64) / ALBEDO  # light_color = 1


def test_hand_picked_directions(effects):
    # Hand-derived at roughness 0.5: A = 1 - 0.125 / 0.58, B = 0.1125 / 0.34.
    a = 1 - 0.125 / 0.58
    b = 0.1125 / 0.34
    s60 = np.sqrt(3) / 2
    n = np.array([[0, 0, 1]] * 4, np.float64)
    light = np.array([[0, 0, 1], [s60, 0, 0.5], [s60, 0, 0.5], [s60, 0, 0.5]])
    v = np.array([[0, 0, 1], [0, 0, 1], [s60, 0, 0.5], [-s60, 0, 0.5]])
    # head-on: diffuse = A; light at 60 deg, view head-on: 0.5 A; both at 60 deg, same azimuth:
    # cos_phi = 1, sin_i sin_r / max(cos) = 0.75 / 0.5 = 1.5 -> 0.5 (A + 1.5 B); opposite azimuths: 0.5 A.
    expected = np.array([a, 0.5 * a, 0.5 * (a + 1.5 * b), 0.5 * a])
    for name in ("rewrite", "angle"):
        got = run(effects[name], n, light, v, 0.5)
        np.testing.assert_allclose(got, np.repeat(expected[:, None], 3, 1), rtol=2e-6, atol=2e-6, err_msg=name)
    # roughness 0 is Lambert: diffuse = cos(theta_i)
    got = run(effects["rewrite"], n, light, v, 0.0)
    np.testing.assert_allclose(got[:, 0], [1, 0.5, 0.5, 0.5], rtol=1e-6)


@pytest.mark.parametrize("roughness", [0.0, 0.3, 1.0])
def test_random_directions_against_float64_reference(effects, roughness):
    n, light, v = random_directions(4000, seed=int(roughness * 10) + 1)
    ref_rw = rewrite_reference(n, light, v, roughness)
    ref_an = angle_reference(n, light, v, roughness)
    # the two forms are the same model in real arithmetic
    np.testing.assert_allclose(ref_rw, ref_an, rtol=1e-9, atol=1e-9)
    got_rw = run(effects["rewrite"], n, light, v, roughness)
    got_an = run(effects["angle"], n, light, v, roughness)
    assert np.abs(got_rw[:, 0] - ref_rw).max() < 2e-5
    # acos/tan lose more in float32 (docs/design.md, Oren-Nayar accuracy)
    assert np.abs(got_an[:, 0] - ref_an).max() < 2e-4
    # float64 mode reproduces the float64 reference; float32 agrees with it within float32 accuracy
    got64 = run(effects["rewrite"], n, light, v, roughness, dtype="float64")
    np.testing.assert_allclose(got64[:, 0], ref_rw, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got_rw, got64, rtol=0, atol=2e-5)


def test_head_on_light_nan_is_hidden_by_saturate(effects):
    # l == n: normalize(0) is NaN, saturate(NaN) = 0 keeps the output finite (the D3D10+ rule).
    n = np.array([[0.0, 0.0, 1.0]])
    light = np.array([[0.0, 0.0, 2.0]])
    v = np.array([[0.6, 0.0, 0.8]])
    got = run(effects["rewrite"], n, light, v, 0.5)
    np.testing.assert_allclose(got[0, 0], 1 - 0.125 / 0.58, rtol=1e-6)


def test_vertex_shader_against_hand_written_transform(effects):
    rng = np.random.default_rng(11)
    world = rng.uniform(-1, 1, (4, 4))
    clip = rng.uniform(-1, 1, (4, 4))
    pos = np.concatenate([rng.uniform(-1, 1, (20, 3)), np.ones((20, 1))], axis=1)
    normal = rng.normal(size=(20, 3))
    U = {"object_to_world": world, "object_to_clip": clip, "eye_pos_world": [0, 1, 2]}
    vs = compile_entry(effects["rewrite"], "vs_main", dtype="float64")
    out = vs({"POSITION": pos, "NORMAL": normal}, U)
    np.testing.assert_allclose(out["POSITION0"], pos @ clip, rtol=1e-12)
    np.testing.assert_allclose(out["TEXCOORD0"], normal @ world[:3, :3], rtol=1e-12)
    np.testing.assert_allclose(out["TEXCOORD1"], np.array([0, 10, 10]) - (pos @ world)[:, :3], rtol=1e-12)
    np.testing.assert_allclose(out["TEXCOORD2"], np.array([0, 1, 2]) - (pos @ world)[:, :3], rtol=1e-12, atol=1e-12)
