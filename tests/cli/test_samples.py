"""Every sample loads and reflects; the seed's verbatim Part 3 fails with the documented diagnostic."""
import json
import os
import subprocess
import sys

import pytest

import fxtool
from helpers import REPO, SAMPLES, all_samples


@pytest.mark.parametrize("path", all_samples(), ids=lambda p: str(p.relative_to(SAMPLES)))
def test_sample_loads_with_passes(path):
    e = fxtool.load(str(path), include_dirs=[str(SAMPLES)])
    if path.name == "part1_naming.fx":
        return
    assert e.techniques, "every sample has a technique"
    for t in e.techniques:
        for p in t.passes:
            assert p.vertex_shader is not None and p.pixel_shader is not None, (t.name, p.name)
            assert p.vertex_shader.function.body is not None


def test_verbatim_part3_listing_fails_with_undeclared_light_world():
    path = SAMPLES / "seed" / "part3_verbatim_broken.fx"
    with pytest.raises(fxtool.FxError) as ei:
        fxtool.load(str(path))
    d = ei.value.diagnostics
    assert [(x.code, x.line, x.column, x.message) for x in d] == [
        ("E0200", 34, 20, "undeclared identifier 'light_world'")]
    # the listing is byte-for-byte the seed's: that line is the PS's first statement
    assert path.read_text().splitlines()[33].strip() == "float3 result = light_world;"


def test_reflect_json_of_part3_fixed():
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-m", "fxtool", "reflect", "--output-format", "json",
                        str(SAMPLES / "seed" / "part3_diffuse.fx")],
                       capture_output=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [t["name"] for t in d["techniques"]] == ["main"]
    p = d["techniques"][0]["passes"][0]
    assert p["vertex_shader"] == {"profile": "vs_3_0", "entry": "vs_main", "args": []}
    assert p["pixel_shader"]["entry"] == "ps_main"
    u = {x["name"]: x for x in d["uniforms"]}
    assert u["object_to_clip"]["semantic"] == "WORLDVIEWPROJECTION0" and u["object_to_clip"]["type"] == "float4x4"
    assert u["object_to_world3x3"]["default"] == {"preshader": True, "reads": ["object_to_world"]}
    f = {x["name"]: x for x in d["functions"]}
    assert f["ps_main"]["return_semantic"] == "COLOR0"
    assert f["vs_main"]["params"][0]["type"] == "vs_in"


def test_reflect_text_lists_samplers_states_and_compile_args():
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-m", "fxtool", "reflect", str(SAMPLES / "textured.fx")],
                       capture_output=True, env=env, timeout=60, text=True)
    assert r.returncode == 0, r.stderr
    assert "samplers" in r.stdout and "texture=" in r.stdout
    assert "technique " in r.stdout and "vertex shader:" in r.stdout
