"""GLSL backend: every sample and target through glslangValidator, diagnostics for what a target cannot express,
reflection contents, renaming, dead-code removal and the `fxtool glsl` command."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess

import pytest

import fxtool
from fxtool.back.glsl import TARGET_NAMES, emit_effect, emit_pass, emit_stages
from fxtool.cli import main as cli_main
from fxtool.diagnostics import FxError, Span
from fxtool.proc.select import set_values
from helpers import SAMPLES as _SAMPLES

SAMPLES = str(_SAMPLES)
GLSLANG = shutil.which("glslangValidator")

# (sample, target) pairs a target cannot express, with the construct the diagnostic must name.
UNSUPPORTED = {
    ("blur_post.fx", "100es"): "tex2Dlod() in a fragment shader",
    ("parallax_occlusion.fx", "100es"): "tex2Dlod() in a fragment shader",
    ("color_grade.fx", "100es"): "3D textures",
    ("gbuffer_mrt.fx", "100es"): "output COLOR1 (multiple render targets)",
    ("sphere_impostor.fx", "100es"): "output DEPTH",
}


def _samples():
    out = []
    for root, _, files in os.walk(SAMPLES):
        for f in files:
            if f.endswith(".fx") and f != "part3_verbatim_broken.fx":
                out.append(os.path.relpath(os.path.join(root, f), SAMPLES))
    return sorted(out)


def validate(tmp_path, source: str, stage: str) -> str:
    """Run glslangValidator on one stage; return its output if it fails, '' if it passes."""
    path = tmp_path / f"shader.{stage}"
    path.write_text(source)
    r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
    return "" if r.returncode == 0 else r.stdout + r.stderr


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("target", TARGET_NAMES)
@pytest.mark.parametrize("sample", _samples())
def test_every_sample_stage_passes_glslang(tmp_path, sample, target):
    effect = fxtool.load(os.path.join(SAMPLES, sample))
    key = (os.path.basename(sample), target)
    if key in UNSUPPORTED:
        with pytest.raises(FxError) as err:
            emit_effect(effect, target)
        d = err.value.diagnostics[0]
        assert d.code == "G0102" and UNSUPPORTED[key] in d.message
        assert d.span.file.endswith(os.path.basename(sample)) and d.span.line > 1
        return
    programs = emit_effect(effect, target)
    assert len(programs) == sum(len(t.passes) for t in effect.techniques)
    for p in programs:
        assert p.vertex.startswith(f"#version {p.reflection['version'].split()[1]}")
        for stage, src in (("vert", p.vertex), ("frag", p.fragment)):
            errors = validate(tmp_path, src, stage)
            assert not errors, f"{p.technique}.{p.pass_name}.{stage} ({target}):\n{errors}\n{src}"


# --------------------------------------------------------------------------- reflection and structure
def _part3(target="330"):
    return emit_pass(fxtool.load(os.path.join(SAMPLES, "seed", "part3_diffuse.fx")), "main", "p0", target)


def test_reflection_of_part3():
    refl = _part3().reflection
    assert [(a["semantic"], a["name"], a["type"], a["location"]) for a in refl["attributes"]] == [
        ("POSITION0", "a_POSITION0", "vec4", 0), ("NORMAL0", "a_NORMAL0", "vec3", 1)]
    assert [(v["semantic"], v["name"]) for v in refl["varyings"]] == [
        ("TEXCOORD0", "v_TEXCOORD0"), ("TEXCOORD1", "v_TEXCOORD1")]
    assert refl["outputs"] == [{"semantic": "COLOR0", "name": "o_COLOR0", "location": 0}]
    by_name = {u["name"]: u for u in refl["uniforms"]}
    assert by_name["object_to_clip"]["semantic"] == "WORLDVIEWPROJECTION0"
    assert by_name["object_to_clip"]["type"] == "mat4" and by_name["object_to_clip"]["upload"]
    pre = by_name["object_to_world3x3"]
    assert pre["upload"] is False and pre["computed_from"] == ["object_to_world"]
    assert "transpose = GL_FALSE" in refl["matrix_convention"]
    json.dumps(refl)  # plain JSON


def test_preshader_is_computed_in_main():
    p = _part3()
    assert "uniform mat3 object_to_world3x3" not in p.vertex
    assert "object_to_world3x3 = mat3(object_to_world);" in p.vertex


def test_unused_uniforms_are_listed_but_not_emitted():
    text = """float4x4 object_to_clip; float unused_gain = 2; float3 tint = float3(1, 0, 0);
    float4 vs_main(float4 pos : POSITION) : POSITION { return mul(pos, object_to_clip); }
    float4 ps_main() : COLOR { return float4(tint, 1); }
    technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }"""
    p = emit_pass(fxtool.loads(text), "t", "p")
    used = {u["name"]: u["used"] for u in p.reflection["uniforms"]}
    assert used == {"object_to_clip": True, "unused_gain": False, "tint": True}
    assert "unused_gain" not in p.vertex + p.fragment
    assert "tint" not in p.vertex and "object_to_clip" not in p.fragment


def test_unread_vertex_output_is_dropped():
    text = """struct vs_out { float4 pos : POSITION; float2 uv : TEXCOORD0; float3 extra : TEXCOORD5; };
    vs_out vs_main(float4 pos : POSITION) { vs_out o; o.pos = pos; o.uv = pos.xy; o.extra = 1; return o; }
    float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }
    float helper_never_called(float x) { return x; }
    technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }"""
    p = emit_pass(fxtool.loads(text), "t", "p")
    assert [v["semantic"] for v in p.reflection["varyings"]] == ["TEXCOORD0"]
    assert "TEXCOORD5" not in p.vertex and "helper_never_called" not in p.vertex + p.fragment


def test_renaming_is_deterministic_and_reflected():
    text = """float input = 1; float sample = 2;
    float mix(float filter, float smooth) { return filter + smooth; }
    float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
    float4 ps_main() : COLOR { float common = mix(input, sample); return common; }
    technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }"""
    a = emit_pass(fxtool.loads(text), "t", "p")
    b = emit_pass(fxtool.loads(text), "t", "p")
    assert a.fragment == b.fragment
    ren = a.reflection["renamed"]
    assert set(ren) == {"input", "sample", "mix", "filter", "smooth", "common"}
    assert all(v != k and "__" not in v for k, v in ren.items())
    glsl_names = {u["name"]: u["glsl_name"] for u in a.reflection["uniforms"]}
    assert glsl_names == {"input": ren["input"], "sample": ren["sample"]}
    assert f"uniform float {ren['input']}" in a.fragment


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("fname", ["gl_scale", "my__scale"])
def test_int_float_overloads_with_an_illegal_glsl_name_get_distinct_names(tmp_path, fname):
    """`f(int)` and `f(float)` are one GLSL signature (ints are floats): the second is numbered even when the
    HLSL name must itself be renamed (a gl_ prefix, a `__`)."""
    text = f"""float {fname}(int x) {{ return x * 2; }}
    float {fname}(float x) {{ return x * 3; }}
    float4 vs_main(float4 pos : POSITION) : POSITION {{ return pos; }}
    float4 ps_main(float u : TEXCOORD0) : COLOR {{ int i = 2; return {fname}(i) + {fname}(u); }}
    technique t {{ pass p {{ VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); }} }}"""
    for target in TARGET_NAMES:
        p = emit_pass(fxtool.loads(text), "t", "p", target)
        for stage, src in (("vert", p.vertex), ("frag", p.fragment)):
            errors = validate(tmp_path, src, stage)
            assert not errors, f"{stage} ({target}):\n{errors}\n{src}"
        assert not re.search(rf"\b{fname}\b", p.fragment)


def test_compile_arguments_specialize_the_entry():
    p = emit_pass(fxtool.load(os.path.join(SAMPLES, "point_lights.fx")), "vertex_lit_1", "p0")
    assert "const float light_count = 1.0;" in p.vertex  # SM 2/3 ints are floats
    assert "const bool use_specular = true;" in p.vertex


def test_sampler_units_and_states():
    p = emit_pass(fxtool.load(os.path.join(SAMPLES, "textured.fx")), "textured", "p0")
    s = p.reflection["samplers"]
    assert [(x["name"], x["unit"], x["texture"]) for x in s] == [
        ("diffuse_sampler", 0, "diffuse_map"), ("detail_sampler", 1, "detail_map")]
    assert s[0]["states"]["AddressU"] == "Wrap" and s[1]["states"]["AddressU"] == "Mirror"


def test_old_targets_use_builtin_outputs():
    p = _part3("110")
    assert p.vertex.startswith("#version 110") and "attribute vec4 a_POSITION0;" in p.vertex
    assert "varying vec3 v_TEXCOORD0;" in p.fragment and "gl_FragColor = " in p.fragment
    es = _part3("300es").fragment
    assert es.startswith("#version 300 es\n") and "\nprecision highp float;\n" in es


# --------------------------------------------------------------------------- diagnostics
def _diag(text, target="330", tech="t", pass_="p"):
    with pytest.raises(FxError) as err:
        emit_pass(fxtool.loads(text, filename="bad.fx"), tech, pass_, target)
    return err.value.diagnostics[0]


VS = "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
TECH = "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }"


def test_diagnostic_array_out_parameter_on_110():
    # non-square matrices are emulated there now (tests/back/test_glsl_non_square.py); array out parameters,
    # which LocalDeformablePRT.fx uses, need GLSL 1.20 or ES 1.00
    text = (VS + "void fill(out float4 v[2]) { v[0] = 1; v[1] = 0; }\n"
            "float4 ps_main() : COLOR { float4 v[2]; fill(v); return v[0]; }\n" + TECH)
    d = _diag(text, "110")
    assert (d.code, d.span.line) == ("G0102", 2) and "array out parameter 'v'" in d.message
    emit_pass(fxtool.loads(text, filename="ok.fx"), "t", "p", "100es")


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("target", ["110", "100es"])
def test_diagnostic_struct_with_array_returned_on_110_and_100es(tmp_path, target):
    # post_bloom.fx's VS_Downsample returns a struct holding `float2 TexCoord[4]`: GLSL 1.10 and ES 1.00 take no
    # array in a function's return type; 120 and 300es do, and what they get validates
    text = ("struct o { float4 pos : POSITION; float2 uv[2] : TEXCOORD0; };\n"
            "o vs_main(float4 pos : POSITION) { o r; r.pos = pos; r.uv[0] = 0; r.uv[1] = 1; return r; }\n"
            "float4 ps_main(float2 uv[2] : TEXCOORD0) : COLOR { return uv[1].xyxy; }\n" + TECH)
    d = _diag(text, target)
    assert (d.code, d.span.line) == ("G0102", 2) and "a struct holding an array" in d.message
    prog = emit_pass(fxtool.loads(text, filename="ok.fx"), "t", "p", "120" if target == "110" else "300es")
    for stage, src in (("vert", prog.vertex), ("frag", prog.fragment)):
        assert not validate(tmp_path, src, stage)


def test_diagnostic_tex2dlod_in_100es_fragment():
    d = _diag("sampler2D s;\n" + VS + "float4 ps_main(float2 uv : TEXCOORD0) : COLOR {\n"
              "  return tex2Dlod(s, float4(uv, 0, 2)); }\n" + TECH, "100es")
    assert d.code == "G0102" and d.span.line == 4 and "GL_EXT_shader_texture_lod" in d.message


def test_diagnostic_missing_semantic():
    d = _diag("float4 vs_main(float4 pos) : POSITION { return pos; }\n"
              "float4 ps_main() : COLOR { return 1; }\n" + TECH)
    assert d.code == "G0103" and "parameter 'pos'" in d.message and d.span.line == 1


def test_diagnostic_unknown_technique_pass_target():
    e = fxtool.load(os.path.join(SAMPLES, "seed", "part3_diffuse.fx"))
    for args, code in ((("nope", "p0", "330"), "G0101"), (("main", "p9", "330"), "G0101"),
                       (("main", "p0", "450"), "G0100")):
        with pytest.raises(FxError) as err:
            emit_pass(e, *args)
        assert err.value.diagnostics[0].code == code


# --------------------------------------------------------------------------- command line
def test_cli_writes_files(tmp_path, capsys):
    out = tmp_path / "out"
    rc = cli_main(["glsl", os.path.join(SAMPLES, "toon.fx"), "--target", "120", "-o", str(out)])
    assert rc == 0
    names = sorted(os.listdir(out))
    assert names == sorted(f"{t}.{ext}" for t in ("toon.outline", "toon.shade", "toon_ramp.shade")
                           for ext in ("vert", "frag", "json"))
    refl = json.loads((out / "toon.shade.json").read_text())
    assert refl["target"] == "120"
    assert (out / "toon.shade.vert").read_text().startswith("#version 120")


def test_cli_stdout_and_selection(capsys):
    rc = cli_main(["glsl", os.path.join(SAMPLES, "toon.fx"), "--technique", "toon", "--pass", "outline"])
    text = capsys.readouterr().out
    assert rc == 0 and "// ===== toon.outline.vert" in text and "toon.shade" not in text


def test_cli_error_is_a_diagnostic(tmp_path, capsys):
    rc = cli_main(["glsl", os.path.join(SAMPLES, "gbuffer_mrt.fx"), "--target", "100es", "-o", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert rc == 2 and "error[G0102]" in err and "gbuffer_mrt.fx:38:18" in err
    assert not (tmp_path / "o").exists() or not os.listdir(tmp_path / "o")


def test_cli_write_is_atomic(tmp_path, monkeypatch):
    from fxtool.cli import glsl as command
    out = tmp_path / "o"
    out.mkdir()
    (out / "main.p0.vert").write_text("old")

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(command.os, "replace", broken_replace)
    rc = cli_main(["glsl", os.path.join(SAMPLES, "seed", "part3_diffuse.fx"), "-o", str(out)])
    assert rc == 2
    assert (out / "main.p0.vert").read_text() == "old"  # never half-written
    assert sorted(os.listdir(out)) == ["main.p0.vert"]  # no temporary files left behind


def test_cli_outputs_get_ordinary_file_modes(tmp_path):
    """New outputs get 0666 less the umask, as open() gives (the atomic temporary is 0600); a rewritten
    output keeps its mode."""
    out = tmp_path / "o"
    old_umask = os.umask(0o022)
    try:
        assert cli_main(["glsl", os.path.join(SAMPLES, "seed", "part3_diffuse.fx"), "-o", str(out)]) == 0
        assert {oct(p.stat().st_mode & 0o777) for p in out.iterdir()} == {oct(0o644)}
        vert = next(out.glob("*.vert"))
        vert.chmod(0o640)
        assert cli_main(["glsl", os.path.join(SAMPLES, "seed", "part3_diffuse.fx"), "-o", str(out)]) == 0
        assert vert.stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(old_umask)


def test_cli_writes_every_pass_the_target_can_express(tmp_path, capsys):
    """A pass 100es cannot express is a diagnostic; the other passes are still written (exit 1). When no
    requested pass can be expressed, nothing is written (exit 2)."""
    src = tmp_path / "two.fx"
    src.write_text("""
sampler2D s;
float4 vs(float4 p : POSITION) : POSITION { return p; }
float4 ps_lod(float2 uv : TEXCOORD0) : COLOR { return tex2Dlod(s, float4(uv, 0, 1)); }
float4 ps_plain(float2 uv : TEXCOORD0) : COLOR { return tex2D(s, uv); }
technique lod { pass p0 { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps_lod(); } }
technique plain { pass p0 { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps_plain(); } }
""")
    out = tmp_path / "o"
    rc = cli_main(["glsl", str(src), "--target", "100es", "-o", str(out)])
    assert rc == 1
    assert sorted(os.listdir(out)) == ["plain.p0.frag", "plain.p0.json", "plain.p0.vert"]
    err = capsys.readouterr().err
    assert err.count("error[G0102]") == 1 and f"{src}:4:55:" in err
    only = tmp_path / "only"
    assert cli_main(["glsl", str(src), "--target", "100es", "--technique", "lod", "--output", str(only)]) == 2
    assert not only.exists()
    assert "error[G0102]" in capsys.readouterr().err


FIXED_FX = """
float a = 1.0;
float b = 2.0;
float c = 3.0;
float4 ps_ab() : COLOR { float4 r = a; if (a > 0) r.y = b; return r; }
float4 ps_c() : COLOR { return c; }
technique t { pass pa { PixelShader = compile ps_2_0 ps_ab(); } pass pc { PixelShader = compile ps_2_0 ps_c(); } }
"""


def test_the_reflection_lists_the_fixed_uniforms_each_pass_reads():
    """Given the folded effect, what was fixed and the effect before folding, the backend writes fixed_uniforms
    itself: per pass, the values its code read before folding (b only in a branch that folding removed)."""
    loaded = fxtool.loads(FIXED_FX, "fixed.fx")
    fixed = {"a": 0.0, "b": 5.0, "c": (4.0,)}
    folded = set_values(loaded, fixed, Span("<test>", 1, 1))
    pa, pc = emit_effect(folded, "330", fixed=fixed, unspecialised=loaded)
    assert pa.reflection["fixed_uniforms"] == {"a": 0.0, "b": 5.0}
    assert re.search(r"\bb\b", pa.fragment) is None and list(pa.reflection)[-1] == "fixed_uniforms"
    assert pc.reflection["fixed_uniforms"] == {"c": [4.0]}
    assert emit_pass(folded, "t", "pc", "330", fixed=fixed, unspecialised=loaded).reflection == pc.reflection
    assert "fixed_uniforms" not in emit_pass(folded, "t", "pc", "330", fixed={"a": 0.0},
                                             unspecialised=loaded).reflection
    assert "fixed_uniforms" not in emit_pass(loaded, "t", "pa", "330").reflection
    plain = emit_stages(folded, ps="ps_c", fixed=fixed)  # a plain file's entries: every value fixed
    assert plain.reflection["fixed_uniforms"] == fixed
