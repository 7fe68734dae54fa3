"""Passes with a fixed-function stage: the reflection (`fxtool reflect` and the GLSL reflection) says, per stage
without a shader, why (`cause`), what the application supplies (`application_supplies`, `outputs`) and which of
the pass's states drive it (`states`, grouped); a pass with no programmable stage is G0107 while the file's
other passes are written. Checked against the SDK's ConfigSystem/main.fx (FFRenderScene.P0, lines 254-330),
HDRLighting.fx and skinnedmesh.fx, and minimal reproductions."""
import json

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.cli import main
from fxtool.proc.reflect import effect_to_dict, fixed_function
from gl_util import draw, quad
from helpers import CORPUS, corpus_defines


def _load(rel):
    return fxtool.load(CORPUS / rel, defines=corpus_defines(rel))


def _pass(effect, tech, name="P0"):
    t = next(t for t in effect.techniques if t.name == tech)
    return next(p for p in t.passes if p.name == name)


@pytest.fixture(scope="module")
def config_system():
    return _load("ConfigSystem/main.fx")


def test_sdk_pass_without_any_shader(config_system):
    ff = fixed_function(_pass(config_system, "FFRenderScene"))
    vs, ps = ff["vertex"], ff["pixel"]
    assert vs["cause"] == "VertexShader = NULL in the pass" and ps["cause"] == "PixelShader = NULL in the pass"
    # main.fx:259-261: the three transforms, by reference
    assert vs["states"]["transforms"] == {"WorldTransform[0]": {"ref": "g_mWorld"},
                                          "ViewTransform": {"ref": "g_mView"},
                                          "ProjectionTransform": {"ref": "g_mProj"}}
    light = vs["states"]["lighting"]
    assert light["Lighting"] is True and light["LightType[2]"] == "Point" and light["LightRange[0]"] == 100.0
    assert light["LightPosition[3]"] == {"ref": "g_vLightPos", "index": 3}
    assert light["SpecularEnable"] == {"ref": "g_bUseSpecular"} and light["DiffuseMaterialSource"] == "Material"
    assert sum(k.startswith("LightEnable[") for k in light) == 4
    # main.fx:263-274: stage 0 modulates the texture with the current colour
    assert ps["states"]["texture_stages"] == {"ColorArg1[0]": "Texture", "ColorArg2[0]": "Current",
                                              "ColorOp[0]": "Modulate"}
    tex = ps["states"]["textures"]
    assert tex["Texture[0]"] == {"ref": "g_txScene"} and tex["MagFilter[0]"] == "Linear"
    assert tex["AddressU[0]"] == "Wrap" and tex["MinFilter[0]"] == {"ref": "g_MinFilter"}
    # what the fixed-function vertex stage hands to texture blending: the lit colours, stage 0's coordinates
    assert vs["outputs"] == ["POSITION0", "COLOR0", "COLOR1", "TEXCOORD0"] and ps["outputs"] == ["COLOR0"]
    # every state of the pass but the shader states is in a group of one stage or the other
    grouped = {k for st in (vs, ps) for g in st["states"].values() for k in g}
    d = effect_to_dict(config_system)
    refl = next(p for t in d["techniques"] if t["name"] == "FFRenderScene" for p in t["passes"])
    assert set(refl["states"]) == grouped and refl["fixed_function"] == ff
    # the passes with shaders have no fixed-function stage
    assert all("fixed_function" not in p for t in d["techniques"] if t["name"] != "FFRenderScene"
               for p in t["passes"])


def test_sdk_pass_without_any_shader_is_g0107_and_the_others_are_written(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["glsl", str(CORPUS / "ConfigSystem/main.fx"), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "error[G0107]" in err and "FFRenderScene" in err and "main.fx:254:" in err
    names = {p.name for p in out.iterdir()}
    passes = sum(len(t.passes) for t in _load("ConfigSystem/main.fx").techniques)
    assert "FFRenderScene.P0.vert" not in names and len(names) == 3 * (passes - 1) == 3 * 8  # the other eight


def test_sdk_pass_with_only_a_pixel_shader():
    # HDRLighting.fx technique Bloom: `PixelShader = compile ps_2_0 Bloom();` and no VertexShader state
    effect = _load("HDRLighting/HDRLighting.fx")
    prog = emit_pass(effect, "Bloom", "P0", "330")
    ff = prog.reflection["fixed_function"]
    assert list(ff) == ["vertex"] and ff["vertex"]["cause"].startswith("the pass sets no VertexShader")
    assert ff["vertex"]["outputs"] == ["POSITION0", "TEXCOORD0"] and ff["vertex"]["states"] == {}
    # the pass-through vertex shader takes exactly those as attributes
    assert [a["semantic"] for a in prog.reflection["attributes"]] == ff["vertex"]["outputs"]
    assert "glsl_stand_in" in ff["vertex"]


def test_sdk_pass_with_only_a_vertex_shader():
    # skinnedmesh.fx t0.p0: `VertexShader = (vsArray[CurNumBones]);` only
    ff = emit_pass(_load("SkinnedMesh/skinnedmesh.fx"), "t0", "p0", "330").reflection["fixed_function"]
    assert list(ff) == ["pixel"] and ff["pixel"]["outputs"] == ["COLOR0"] and ff["pixel"]["states"] == {}


NULL_VS = """
float4x4 w;
texture tex;
float4 ps_main(float2 uv : TEXCOORD1, float4 tint : COLOR0) : COLOR { return float4(uv, 0.5, 1) * tint; }
float4 vs_main(float4 p : POSITION, out float4 c : COLOR0) : POSITION { c = p * 0.5 + 0.5; return p; }
technique t {
    pass vs_null {
        VertexShader = NULL; PixelShader = compile ps_2_0 ps_main();
        Lighting = false; WorldTransform[0] = <w>; TexCoordIndex[1] = 1; FogEnable = true; FogVertexMode = Linear;
        ZEnable = true;
    }
    pass ps_null {
        VertexShader = compile vs_2_0 vs_main(); PixelShader = NULL;
        ColorOp[0] = SelectArg1; ColorArg1[0] = Diffuse; AlphaOp[0] = Disable; Texture[0] = <tex>; ShadeMode = Flat;
    }
    pass neither { Lighting = true; ColorOp[0] = Modulate; }
}
"""


@pytest.fixture(scope="module")
def null_vs():
    return fxtool.loads(NULL_VS, "null.fx")


def test_reproduction_groups_states_by_the_stage_they_drive(null_vs):
    a, b, c = (fixed_function(p) for p in null_vs.techniques[0].passes)
    assert list(a) == ["vertex"] and a["vertex"]["states"] == {
        "lighting": {"Lighting": False}, "transforms": {"WorldTransform[0]": {"ref": "w"}},
        "texture_coordinates": {"TexCoordIndex[1]": 1}, "fog": {"FogEnable": True, "FogVertexMode": "Linear"}}
    assert a["vertex"]["outputs"] == ["POSITION0", "TEXCOORD1", "COLOR0"]  # what ps_main reads
    assert list(b) == ["pixel"] and b["pixel"]["states"] == {
        "texture_stages": {"ColorOp[0]": "SelectArg1", "ColorArg1[0]": "Diffuse", "AlphaOp[0]": "Disable"},
        "textures": {"Texture[0]": {"ref": "tex"}}, "shading": {"ShadeMode": "Flat"}}
    assert set(c) == {"vertex", "pixel"} and c["vertex"]["cause"].startswith("the pass sets no VertexShader")
    assert c["vertex"]["outputs"] == ["POSITION0", "COLOR0", "TEXCOORD0"]


def test_reproduction_reflect_text_and_glsl_exit_code(null_vs, tmp_path, capsys):
    path = tmp_path / "null.fx"
    path.write_text(NULL_VS)
    assert main(["reflect", str(path)]) == 0
    text = capsys.readouterr().out
    assert "vertex stage: fixed function (VertexShader = NULL in the pass); the application supplies " \
           "POSITION0, TEXCOORD1, COLOR0" in text
    assert "      texture_stages: ColorOp[0], ColorArg1[0], AlphaOp[0]" in text
    assert main(["glsl", str(path), "-o", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "null.fx:16:" in err and "error[G0107]" in err
    refl = json.loads((tmp_path / "o" / "t.vs_null.json").read_text())
    assert refl["fixed_function"]["vertex"]["states"]["fog"] == {"FogEnable": True, "FogVertexMode": "Linear"}


def test_stand_in_vertex_shader_draws_what_the_listed_outputs_feed(null_vs, gl_ctx):
    """Feeding the outputs the reflection lists as attributes, the pass draws ps_main of those values."""
    prog = emit_pass(null_vs, "t", "vs_null", "330")
    outputs = prog.reflection["fixed_function"]["vertex"]["outputs"]
    assert sorted(a["semantic"] for a in prog.reflection["attributes"]) == sorted(outputs)
    pos = quad()
    n = len(pos)
    attrs = {"POSITION0": pos, "TEXCOORD1": np.tile([0.25, 0.75], (n, 1)), "COLOR0": np.tile([1, 0.5, 2, 1], (n, 1))}
    out = draw(gl_ctx, prog, attrs, {}, size=(4, 4))[0]
    np.testing.assert_allclose(out, np.broadcast_to([0.25, 0.375, 1.0, 1.0], out.shape), rtol=1e-6)
