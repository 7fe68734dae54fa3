"""SAS / FX Composer scripts parsed in order (proc/script.py, the reflection's `script`), and C001 counting
what the host application uses: the STANDARDSGLOBAL parameter, script-named parameters, state- and
annotation-named ones."""
from __future__ import annotations

import json

from helpers import REPO
from test_lint import run_cli

import fxtool
from fxtool.lint import engine
from fxtool.lint.config import Config
from fxtool.proc import script

NVIDIA = REPO / "tests" / "corpus" / "nvidia"
SDK = REPO / "tests" / "corpus" / "dxsdk9"

POST = """float Script : STANDARDSGLOBAL < string ScriptClass = "scene"; string Script = "Technique=Main;"; > = 0.8;
texture gSceneTexture : RENDERCOLORTARGET < float2 ViewPortRatio = {1.0, 1.0}; >;
texture gDepthBuffer : RENDERDEPTHSTENCILTARGET;
float4 gClearColor = {0, 0, 0, 0};
float gClearDepth = 1.0;
int gLoops = 2;
float gIndex;
float4 gUnused;
sampler2D gSceneSampler = sampler_state { Texture = <gSceneTexture>; };
float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR { return tex2D(gSceneSampler, uv_texture); }
technique Main < string Script =
    "RenderColorTarget0=gSceneTexture;"
    "RenderDepthStencilTarget=gDepthBuffer;"
    "ClearSetColor=gClearColor; ClearSetDepth=gClearDepth;"
    "Clear=Color; Clear=Depth;"
    "LoopByCount=gLoops; LoopGetIndex=gIndex;"
        "Pass=p0;"
    "LoopEnd=;"
    "ScriptExternal=color;"; >
{
    pass p0 < string Script = "RenderColorTarget0=; Draw=Buffer;"; > { PixelShader = compile ps_2_0 ps_main(); }
}
"""


def _c001(text: str, path: str = "e.fx") -> list:
    res = engine.lint_text(text, path, Config(), engine.Options(select=["C001"]))
    return [d.message.split("'")[1] for d in res.diagnostics if d.code == "C001"]


def test_scripts_parse_in_order_with_spans():
    e = fxtool.loads(POST, "post.fx")
    assert [c.as_json() for c in script.effect_script(e)] == [{"command": "Technique", "value": "Main"}]
    commands = script.annotation_script(e, e.techniques[0].annotations)
    assert [(c.command, c.value) for c in commands] == [
        ("RenderColorTarget0", "gSceneTexture"), ("RenderDepthStencilTarget", "gDepthBuffer"),
        ("ClearSetColor", "gClearColor"), ("ClearSetDepth", "gClearDepth"), ("Clear", "Color"), ("Clear", "Depth"),
        ("LoopByCount", "gLoops"), ("LoopGetIndex", "gIndex"), ("Pass", "p0"), ("LoopEnd", ""),
        ("ScriptExternal", "color")]
    lines = POST.splitlines()
    for c in commands:  # each span covers its command as written in the literals
        sp = c.span
        assert lines[sp.line - 1][sp.col - 1:sp.end_col - 1] == f"{c.command}={c.value}", c
    assert [c.as_json() for c in script.annotation_script(e, e.techniques[0].passes[0].annotations)] == [
        {"command": "RenderColorTarget0", "value": ""}, {"command": "Draw", "value": "Buffer"}]
    assert script.named_parameters(e) == {"gSceneTexture", "gDepthBuffer", "gClearColor", "gClearDepth", "gLoops",
                                          "gIndex"}


def test_a_script_through_a_macro_keeps_the_annotations_span():
    src = '#define SCRIPT "Pass=p0;"\ntechnique t < string Script = SCRIPT; > { pass p0 { } }\n'
    e = fxtool.loads(src, "m.fx")
    (c,) = script.annotation_script(e, e.techniques[0].annotations)
    assert (c.command, c.value) == ("Pass", "p0") and (c.span.line, c.span.col) == (2, 22)


def test_reflection_lists_the_scripts(tmp_path):
    p = tmp_path / "post.fx"
    p.write_text(POST)
    rc, out, _ = run_cli("reflect", "--output-format", "json", str(p))
    d = json.loads(out)
    assert rc == 0 and d["script"] == [{"command": "Technique", "value": "Main"}]
    assert d["techniques"][0]["script"][0] == {"command": "RenderColorTarget0", "value": "gSceneTexture"}
    assert d["techniques"][0]["passes"][0]["script"][1] == {"command": "Draw", "value": "Buffer"}


def test_reflection_of_a_real_render_target_chain():
    from fxtool.proc.reflect import effect_to_dict
    d = effect_to_dict(fxtool.load(str(NVIDIA / "paint_brush.fx")))
    assert [(c["command"], c["value"]) for c in d["techniques"][0]["script"]] == [
        ("RenderColorTarget0", ""), ("RenderDepthStencilTarget", ""), ("LoopByCount", "bReset"),
        ("Pass", "revert"), ("LoopEnd", ""), ("Pass", "splat")]
    assert [p["script"] for p in d["techniques"][0]["passes"]] == [[{"command": "Draw", "value": "Buffer"}]] * 2


def test_c001_script_named_and_standards_global_parameters_are_used():
    assert _c001(POST) == ["gUnused"]
    # the same effect without its scripts: each of them is reported
    bare = POST.replace("string Script =", "string Remark =").replace("STANDARDSGLOBAL", "TIME")
    assert _c001(bare) == ["Script", "gDepthBuffer", "gClearColor", "gClearDepth", "gLoops", "gIndex", "gUnused"]


def test_c001_parameters_read_by_states_are_used():
    src = """bool gBlend = true;
int gCull = 1;
texture gTex;
sampler gSampler = sampler_state { Texture = <gTex>; };
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return tex2D(gSampler, uv); }
technique t { pass p { AlphaBlendEnable = <gBlend>; CullMode = (gCull); PixelShader = compile ps_2_0 ps_main(); } }
float4 gNever;
"""
    assert _c001(src) == ["gNever"]


def test_c001_parameters_named_by_annotations_are_used():
    # the SDK's post-processing framework: the host converts PixelKernel into TexelKernel
    src = """float2 PixelKernel[2] = { {-1, 0}, {1, 0} };
float2 TexelKernel[2] < string ConvertPixelsToTexels = "PixelKernel"; >;
float BloomScale = 1.5;
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return float4(TexelKernel[0] * uv, 0, 1); }
technique PostProcess < string Parameter0 = "BloomScale"; > { pass p { PixelShader = compile ps_2_0 ps_main(); } }
float Lonely < string UIName = "Lonely"; >;
"""
    assert _c001(src) == ["Lonely"]
    res = engine.lint_file(str(SDK / "Direct3D" / "PostProcess" / "PP_ColorBloomH.fx"), Config(),
                           engine.Options(select=["C001"]))
    assert not any("'PixelKernel'" in d.message or "'BloomScale'" in d.message for d in res.diagnostics)


def test_c001_on_the_nvidia_library_reports_no_host_used_parameter():
    reported = 0
    for f in sorted(NVIDIA.glob("*.fx")):
        try:
            e = fxtool.load(str(f))
        except fxtool.FxError:
            continue
        host = script.named_parameters(e) | {g.name for g in e.globals if g.semantic is not None
                                             and g.semantic.name == script.STANDARDS_GLOBAL}
        res = engine.lint_file(str(f), Config(), engine.Options(select=["C001"]))
        names = [d.message.split("'")[1] for d in res.diagnostics if d.code == "C001"]
        reported += len(names)
        assert not host & set(names), (f.name, host & set(names))
    # of the 392 C001 findings before scripts counted, what is left is parameters no one uses
    assert 0 < reported < 60, reported
