"""`fxtool preview` without a browser: the page it writes (self-contained, the data the viewer needs, widgets from
annotations), its options and its bad-input diagnostics."""
import json
import re
import subprocess
import sys

import pytest

import fxtool
from fxtool.preview import page_data
from fxtool.preview.page import widget
from helpers import REPO, run_cli

ORON = str(REPO / "samples" / "oren_nayar.fx")


def page_json(html: str) -> dict:
    m = re.search(r'<script type="application/json" id="fx-data">(.*?)</script>', html, re.S)
    return json.loads(m.group(1))


def test_default_output_is_the_effect_name_in_the_current_folder(tmp_path):
    r = subprocess.run([sys.executable, "-m", "fxtool", "preview", ORON], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "wrote oren_nayar.html"
    html = (tmp_path / "oren_nayar.html").read_text()
    data = page_json(html)
    assert data["effect"] == "oren_nayar.fx"
    assert data["camera"]["eye_world"] == [0.0, 0.0, 3.0]
    # self-contained: no URL the browser would fetch, no external script or style
    assert not re.search(r'(src|href)\s*=\s*["\']?(https?:|//)', html)
    assert "<script src" not in html and "<link" not in html
    programs = data["techniques"][0]["passes"][0]["programs"]
    assert programs["300es"]["vertex"].startswith("#version 300 es")
    assert programs["100es"]["vertex"].startswith("#version 100")


def test_bindings_follow_the_semantics_and_annotations():
    data = page_data(fxtool.load(ORON))
    b = data["bindings"]
    assert b["object_to_clip"] == {"semantic": "WORLDVIEWPROJECTION"}
    assert b["object_to_world"] == {"semantic": "WORLD"}
    assert b["eye_pos_world"] == {"camera": "position"}
    names = {w["name"]: w for w in data["widgets"]}
    assert names["roughness"]["kind"] == "slider" and (names["roughness"]["min"], names["roughness"]["max"]) == (0, 1)
    assert names["albedo"]["kind"] == "color" and names["albedo"]["value"] == [0.8, 0.8, 0.8]
    assert "object_to_clip" not in names and "eye_pos_world" not in names  # fed by the scene


WIDGETS = r"""
float s < string UIWidget = "slider"; float UIMin = 1; float UIMax = 3; float UIStep = 0.5; string UIName = "S"; > = 2;
float3 c < string UIWidget = "Color"; > = {1, 0, 0};
bool b < string UIName = "Flag"; > = true;
int l < string UIList = "one;two;three"; > = 1;
float4 v = {1, 2, 3, 4};
float h < string UIWidget = "None"; > = 1;
float sas < string SasUiControl = "Slider"; float SasUiMin = 0; float SasUiMax = 10; int SasUiSteps = 5; > = 1;
float hidden2 < bool SasUiVisible = false; > = 1;
float4 ps() : COLOR { return float4(b ? c : v.xyz, s + l + h + sas + hidden2); }
technique t { pass p { PixelShader = compile ps_3_0 ps(); } }
"""


def test_one_widget_per_parameter_from_its_annotations():
    effect = fxtool.loads(WIDGETS, filename="w.fx")
    got = {g.name: widget(g, None) for g in effect.uniforms}
    assert got["s"]["kind"] == "slider" and (got["s"]["min"], got["s"]["max"], got["s"]["step"]) == (1, 3, 0.5)
    assert got["s"]["label"] == "S"
    assert got["c"]["kind"] == "color"
    assert got["b"]["kind"] == "checkbox" and got["b"]["label"] == "Flag"
    assert got["l"]["kind"] == "list" and got["l"]["items"] == ["one", "two", "three"]
    assert got["v"]["kind"] == "numbers" and got["v"]["components"] == 4
    assert got["h"] is None and got["hidden2"] is None
    assert got["sas"]["kind"] == "slider" and got["sas"]["step"] == 2


LIGHTS = r"""
float3 lamp : Position < string Object = "PointLight0"; string Space = "World"; > = {-0.5, 2.0, 1.25};
float3 dir : Direction < string Object = "DirectionalLight0"; string Space = "View"; > = {0.0, 0.0, 1.0};
float4x4 wvp : WorldViewProjection;
float time : Time;
float2 vp : ViewportPixelSize;
float4 vs(float4 p : POSITION) : POSITION { return mul(p, wvp); }
float4 ps() : COLOR { return float4(lamp + dir, time + vp.x); }
technique t { pass p { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps(); } }
"""


def test_lights_from_object_annotations_in_their_space():
    import numpy as np

    from fxtool.run.conventions import Camera, uniform_bindings, uniform_values
    effect = fxtool.loads(LIGHTS, filename="l.fx")
    b = uniform_bindings(effect)
    assert b["lamp"] == {"light": "PointLight0", "kind": "point", "space": "world", "value_world": [-0.5, 2.0, 1.25]}
    assert b["dir"]["kind"] == "directional" and b["dir"]["space"] == "view"
    assert b["time"] == {"time": True} and b["vp"] == {"viewport": "pixel_size"}
    values = uniform_values(effect, width=64, height=32, camera=Camera((3.0, 0.0, 0.0)), time=2.5)
    np.testing.assert_allclose(values["lamp"], [-0.5, 2.0, 1.25])
    # from an eye on +x looking at the origin (left-handed, +y up) the camera's right, view +x, is world
    # cross(up, forward) = cross((0, 1, 0), (-1, 0, 0)) = +z: the world direction +z is view +x
    np.testing.assert_allclose(values["dir"], [1.0, 0.0, 0.0], atol=1e-12)
    assert values["time"] == 2.5 and list(values["vp"]) == [64, 32]


def test_bad_input_is_a_diagnostic(tmp_path):
    bad = tmp_path / "bad.fx"
    bad.write_text("float4 ps() : COLOR { return 1 +; }\n")
    status, out, tb = run_cli(["preview", str(bad), "-o", str(tmp_path / "p.html")])
    assert (status, tb) == (2, "")
    assert re.search(r"bad\.fx:1:\d+: error\[E\d+\]", out) and "^" in out
    assert not (tmp_path / "p.html").exists()


@pytest.mark.parametrize("argv,message", [
    (["--camera", "1,2"], "invalid --camera"),
    (["--serve", "-o", "x.html"], "exclude each other"),
    (["--set", "nothing=1"], "no uniform 'nothing'"),
    (["--technique", "nope"], "no such technique"),
    (["-o", "/no/such/folder/p.html"], "does not exist"),
])
def test_bad_options_exit_2(argv, message):
    status, out, tb = run_cli(["preview", ORON, *argv])
    assert (status, tb) == (2, ""), out
    assert message in out


def test_the_wheel_ships_the_page_and_the_viewer(tmp_path):
    """The page template and every viewer part are package data: an installed fxtool builds pages."""
    import zipfile

    from fxtool.preview.page import VIEWER_PARTS
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                        "-w", str(tmp_path), str(REPO)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    (wheel,) = tmp_path.glob("fxtool-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for name in ("page.html", *VIEWER_PARTS):
        assert f"fxtool/preview/{name}" in names
