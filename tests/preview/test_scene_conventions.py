"""The scene conventions render and preview share (run/conventions.py): the default camera at eye (0, 0, +3), +y up,
`render --camera` (orbit angles and distance, or an eye position), and FX Composer's light defaults lighting the
side the camera sees."""
import numpy as np
import pytest

import fxtool
from fxtool.run.conventions import Camera, parse_camera, standard_matrices
from fxtool.run.render import render
from helpers import CORPORA, REPO, run_cli

SIZE = (48, 48)


def test_default_camera_looks_from_plus_z_at_the_origin():
    m = standard_matrices("sphere", 64, 64)
    eye = np.linalg.inv(m["VIEW"])[3, :3]
    np.testing.assert_allclose(eye, [0, 0, 3], atol=1e-12)
    # the origin projects to the centre, +y up on the screen, and the sphere's +z pole is nearest
    clip = np.array([0, 0, 0, 1.0]) @ m["VIEWPROJECTION"]
    np.testing.assert_allclose(clip[:2] / clip[3], [0, 0], atol=1e-12)
    up = np.array([0, 1, 0, 1.0]) @ m["VIEWPROJECTION"]
    assert up[1] / up[3] > 0
    near, far = (np.array([0, 0, z, 1.0]) @ m["VIEWPROJECTION"] for z in (1, -1))
    assert near[2] / near[3] < far[2] / far[3]


@pytest.mark.parametrize("text,eye", [("0,0,3", (0, 0, 3)), ("90,0,2", (2, 0, 0)), ("0,90,1e-9", None),
                                      ("eye=1,2,3", (1, 2, 3)), ("180,0,3", (0, 0, -3))])
def test_parse_camera(text, eye):
    if eye is None:
        with pytest.raises(ValueError):
            parse_camera(text)
        return
    np.testing.assert_allclose(parse_camera(text).eye_world, eye, atol=1e-12)


@pytest.mark.parametrize("bad", ["1,2", "a,b,c", "eye=0,0,0", "0,90,3", "nan,0,3"])
def test_bad_camera_is_a_usage_error(tmp_path, bad):
    status, out, tb = run_cli(["render", str(REPO / "samples" / "oren_nayar.fx"), "--camera", bad,
                               "-o", str(tmp_path / "x.npy")])
    assert (status, tb) == (2, "")
    assert "error[E" in out and "--camera" in out
    assert not (tmp_path / "x.npy").exists()


def test_render_camera_option_and_what_it_prints(tmp_path):
    fx = str(REPO / "samples" / "textured.fx")
    out = {}
    for name, cam in (("default", []), ("same", ["--camera", "eye=0,0,3"]), ("orbit", ["--camera", "60,20,3"])):
        path = tmp_path / f"{name}.npy"
        status, text, tb = run_cli(["render", fx, "--size", "32x32", *cam, "-o", str(path)])
        assert (status, tb) == (0, "")
        assert text.strip().startswith(f"wrote {path} (32x32, sphere, camera eye (")
        out[name] = np.load(path)
    np.testing.assert_array_equal(out["default"], out["same"])
    assert np.abs(out["default"] - out["orbit"]).max() > 0.05


# NVIDIA effects whose lights are `Object = "PointLight0"` / "DirectionalLight0" parameters at FX Composer's +z
LIT = ["AnisotropicHilight.fx", "BumpReflect.fx", "lambSkin.fx", "lambert.fx", "phong.fx"]


@pytest.mark.parametrize("name", LIT)
def test_fx_composer_lights_light_the_visible_side(name):
    effect = fxtool.load(CORPORA / "nvidia" / name)
    seen = render(effect, size=SIZE)
    behind = render(effect, size=SIZE, camera=Camera((0.0, 0.0, -3.0)))  # where render's camera used to be
    covered = seen[..., 3] > 0
    assert covered.mean() > 0.2
    assert seen[..., :3][covered].mean() > behind[..., :3][covered].mean() + 0.02
