"""The DX9 SDK corpus (tests/corpus/dxsdk9): every effect loads and lints; every pass becomes GLSL 330 that
glslangValidator accepts and Mesa links with gl_Position written; every pass is tried on 100es; the reflection
carries evaluated annotations and states (checked by hand against the files)."""
from __future__ import annotations

import shutil
import subprocess

import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.diagnostics import FxError
from fxtool.proc.select import select_shaders
from gl_util import egl_context
from helpers import CORPUS, corpus_defines, corpus_effects, corpus_plain

GLSLANG = shutil.which("glslangValidator")
EFFECTS = [p.relative_to(CORPUS).as_posix() for p, _ in corpus_effects()]
# Passes with no programmable stage at all: D3D9's fixed function, diagnosed (G0107), not linked.
FIXED_FUNCTION_ONLY = {("ConfigSystem/main.fx", "FFRenderScene", "P0")}


@pytest.fixture(scope="module")
def effects():
    """Each corpus effect loaded once for the module (the FxError if it does not load)."""
    out = {}
    for rel in EFFECTS:
        try:
            out[rel] = fxtool.load(CORPUS / rel, defines=corpus_defines(rel))
        except FxError as e:
            out[rel] = e
    return out


def _passes(effect):
    return [(t.name, p.name) for t in effect.techniques for p in t.passes]


def _validate(tmp_path, source: str, stage: str) -> str:
    path = tmp_path / f"s.{stage}"
    path.write_text(source)
    r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
    return "" if r.returncode == 0 else r.stdout + r.stderr


@pytest.mark.parametrize("rel", EFFECTS)
def test_effect_loads_and_lints(effects, rel):
    effect = effects[rel]
    assert not isinstance(effect, FxError), f"{rel}: {effect}"
    from fxtool.lint import check
    for d in check(effect):
        assert d.code and d.span.line >= 1


def test_corpus_counts(effects):
    """The corpus as its README describes it: 64 effects, 202 passes."""
    assert len(effects) == 64
    assert sum(len(_passes(e)) for e in effects.values() if not isinstance(e, FxError)) == 202


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("rel", EFFECTS)
def test_every_pass_links_on_330(effects, tmp_path, rel):
    effect = effects[rel]
    ctx = egl_context()
    for tech, pass_name in _passes(effect):
        if (rel, tech, pass_name) in FIXED_FUNCTION_ONLY:
            with pytest.raises(FxError) as err:
                emit_pass(effect, tech, pass_name, "330")
            assert err.value.diagnostics[0].code == "G0107" and err.value.diagnostics[0].span.line > 1
            continue
        prog = emit_pass(effect, tech, pass_name, "330")
        for stage, src in (("vert", prog.vertex), ("frag", prog.fragment)):
            errors = _validate(tmp_path, src, stage)
            assert not errors, f"{tech}.{pass_name}.{stage}:\n{errors}\n{src}"
        assert "gl_Position =" in prog.vertex
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("rel", EFFECTS)
def test_every_pass_tried_on_100es(effects, tmp_path, rel):
    """Written, valid and linked in Mesa, or diagnosed with a code and a location: one pass never costs the
    others."""
    effect = effects[rel]
    ctx = egl_context()
    for tech, pass_name in _passes(effect):
        try:
            prog = emit_pass(effect, tech, pass_name, "100es")
        except FxError as e:
            d = e.diagnostics[0]
            assert d.code.startswith("G") and d.span.line >= 1, d
            continue
        for stage, src in (("vert", prog.vertex), ("frag", prog.fragment)):
            errors = _validate(tmp_path, src, stage)
            assert not errors, f"{tech}.{pass_name}.{stage} (100es):\n{errors}\n{src}"
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()


# --------------------------------------------------------------------------- plain shader files
PLAIN = [str(p.relative_to(CORPUS)) for p in corpus_plain()]
ASSEMBLY = {f"SkinnedMesh/skinmesh{i}.vsh" for i in range(1, 5)}
INCLUDES = {"MultiAnimation/skin.vsh"}  # used through #include by MultiAnimation.fx: no entry of its own


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("rel", PLAIN)
def test_plain_shader_files(tmp_path, rel):
    """Every stage entry of the HLSL files transpiles, validates and links with the pass-through stage; the
    vs.1.1 assembly files are diagnosed (E0007) at their version line."""
    from fxtool.back.glsl import emit_stages
    from fxtool.proc.entries import stage_entries
    if rel in ASSEMBLY:
        with pytest.raises(FxError) as err:
            fxtool.load(CORPUS / rel)
        d = err.value.diagnostics[0]
        assert (d.code, d.span.line, d.span.col) == ("E0007", 2, 1) and "vs.1.1" in d.message
        return
    effect = fxtool.load(CORPUS / rel, defines=corpus_defines(rel))
    entries = stage_entries(effect)
    assert (not entries) == (rel in INCLUDES)
    expected = "vertex" if rel.endswith(".vsh") else "pixel"
    ctx = egl_context()
    for fn, stage in entries:
        assert stage == expected
        prog = emit_stages(effect, **{"vs" if stage == "vertex" else "ps": fn.name})
        for st, src in (("vert", prog.vertex), ("frag", prog.fragment)):
            errors = _validate(tmp_path, src, st)
            assert not errors, f"{fn.name}.{st}:\n{errors}\n{src}"
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()


def test_glsl_cli_on_plain_files(tmp_path):
    from fxtool.cli import main
    src = str(CORPUS / "HDRPipeline/Shader Code/PostProcessing.psh")
    assert main(["glsl", src]) == 2  # no techniques and no entry named: usage error naming the entries
    assert main(["glsl", src, "--ps", "BrightPass", "-o", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["BrightPass.frag", "BrightPass.json"]
    vs = str(CORPUS / "HLSLwithoutEffects/HLSLwithoutEffects.vsh")
    out = tmp_path / "vs"
    assert main(["glsl", vs, "--vs", "Ripple", "--vs-profile", "vs_2_0", "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["Ripple.json", "Ripple.vert"]
    assert "(vs_2_0)" in (out / "Ripple.vert").read_text()


def test_plain_file_entries_in_reflection_and_lint():
    from fxtool.lint import check
    from fxtool.proc.reflect import effect_to_dict
    effect = fxtool.load(CORPUS / "HDRPipeline/Shader Code/Luminance.psh")
    assert effect_to_dict(effect)["entries"] == [{"name": "LuminanceDisplay", "stage": "pixel"},
                                                 {"name": "GreyScaleDownSample", "stage": "pixel"},
                                                 {"name": "DownSample", "stage": "pixel"}]
    assert not [d for d in check(effect) if d.code in ("C002", "C004")]  # entries are used, their inputs too


# --------------------------------------------------------------------------- reflection, checked by hand
def _reflect(effects, rel):
    from fxtool.proc.reflect import effect_to_dict
    return effect_to_dict(effects[rel])


def _pass(d, tech, name):
    t = next(t for t in d["techniques"] if t["name"] == tech)
    return next(p for p in t["passes"] if p["name"] == name)


def test_reflection_shadow_volume_states(effects):
    # ShadowVolume.fx:175-190 writes `CullMode = Ccw; SrcBlend = SrcAlpha; StencilMask = 0xFFFFFFFF;` ...
    st = _pass(_reflect(effects, "ShadowVolume/ShadowVolume.fx"), "ShowShadowVolume", "P0")["states"]
    assert st["CullMode"] == "CCW" and st["SrcBlend"] == "SrcAlpha" and st["DestBlend"] == "InvSrcAlpha"
    assert st["ZWriteEnable"] is False and st["StencilEnable"] is True and st["ZFunc"] == "Less"
    assert st["StencilMask"] == 0xFFFFFFFF and st["StencilRef"] == 1 and st["StencilZFail"] == "Decr"


def test_reflection_alpha_test_states(effects):
    # AlphaTest.fx:113-119: upper-case enum names
    st = _pass(_reflect(effects, "StateManager/AlphaTest.fx"), "tec0", "p0")["states"]
    assert st == {"ZEnable": True, "ZWriteEnable": True, "CullMode": "None", "AlphaBlendEnable": False,
                  "AlphaTestEnable": True, "AlphaRef": 156, "AlphaFunc": "Greater"}


def test_reflection_fixed_function_states(effects):
    # ConfigSystem/main.fx:254-300: texture-stage and light states with indices, references with an element
    st = _pass(_reflect(effects, "ConfigSystem/main.fx"), "FFRenderScene", "P0")["states"]
    assert st["WorldTransform[0]"] == {"ref": "g_mWorld"} and st["Texture[0]"] == {"ref": "g_txScene"}
    assert st["ColorArg1[0]"] == "Texture" and st["ColorArg2[0]"] == "Current" and st["ColorOp[0]"] == "Modulate"
    assert st["Lighting"] is True and st["LightType[0]"] == "Point" and st["LightRange[0]"] == 100.0
    assert st["LightPosition[1]"] == {"ref": "g_vLightPos", "index": 1}
    assert st["MinFilter[0]"] == {"ref": "g_MinFilter"} and st["MagFilter[0]"] == "Linear"


def test_reflection_annotation_expressions(effects):
    # DepthOfField.fx:294-301: `float MaxBlurFactor = 12.0f / 13.0f;` in a technique's annotations
    d = _reflect(effects, "DepthOfField/DepthOfField.fx")
    t = next(t for t in d["techniques"] if t["name"] == "UsePS20ThirteenLookups")
    assert t["annotations"]["MaxBlurFactor"] == pytest.approx(12 / 13)
    assert t["annotations"]["NumKernelEntries"] == 12 and t["annotations"]["KernelOutputArray"] == "TwelveKernel"
    # ... and its pixel shader takes the uniform array TwelveKernel as a compile argument
    assert _pass(d, "UsePS20ThirteenLookups", "P0")["pixel_shader"]["args"] == [{"ref": "TwelveKernel"}, 12]


def test_reflection_sas_annotations(effects):
    # EffectParam/reflect.fx: SAS annotations on uniforms
    u = {x["name"]: x for x in _reflect(effects, "EffectParam/reflect.fx")["uniforms"]}
    assert u["sas"]["annotations"] == {"SasUiVisible": False, "SasVersion": [1, 0, 1]}
    assert u["g_mView"]["annotations"]["SasBindAddress"] == "Sas.Camera.WorldToView"
    assert u["Power"]["annotations"] == {"SasUiLabel": "Material Specular Power", "SasUiControl": "Numeric"}


def test_reflection_shader_array_choice(effects):
    # MultiAnimation.fx:107-135: `int CurNumBones = 2;` selects vsArray20[2] = VertSkinning(3)
    p = _pass(_reflect(effects, "MultiAnimation/MultiAnimation.fx"), "Skinning20", "p0")
    assert p["vertex_shader"] == {"profile": "vs_2_0", "entry": "VertSkinning", "args": [3]}
    ch = p["shader_choices"]["vertex_shader"]
    assert ch["array"] == "vsArray20" and ch["index"] == {"ref": "CurNumBones"} and ch["chosen"] == 2
    assert [c["args"] for c in ch["choices"]] == [[1], [2], [3], [4]]


# --------------------------------------------------------------------------- minimal reproductions
ASM_EFFECT = """
float4 vs_main(float4 p : POSITION) : POSITION { return p; }
float4 ps_main() : COLOR { return 1; }
technique t {
    pass hlsl { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); }
    pass assembly { VertexShader = asm { vs.1.1
        dcl_position v0
        mov oPos, v0 }; PixelShader = compile ps_2_0 ps_main(); }
}
"""


def test_asm_pass_is_diagnosed_and_the_other_pass_written():
    from fxtool.back.glsl import emit_effect
    effect = fxtool.loads(ASM_EFFECT, "asm.fx")
    errors: list = []
    programs = emit_effect(effect, "330", errors=errors)
    assert [p.pass_name for p in programs] == ["hlsl"]
    assert [(d.code, d.span.line) for d in errors] == [("G0106", 6)]


SHADER_ARRAY = """
int n = 1;
float4 vs_main(float4 p : POSITION, uniform float k) : POSITION { return p * k; }
float4 ps_main() : COLOR { return 1; }
VertexShader shaders[2] = { compile vs_2_0 vs_main(1), compile vs_2_0 vs_main(2) };
VertexShader one = compile vs_2_0 vs_main(3);
technique t {
    pass a { VertexShader = (shaders[n]); PixelShader = compile ps_2_0 ps_main(); }
    pass b { VertexShader = (one); PixelShader = compile ps_2_0 ps_main(); }
}
"""


def test_shader_variables_and_array_selection():
    from fxtool.proc.constfold import const_value
    effect = fxtool.loads(SHADER_ARRAY, "arr.fx")
    a, b = effect.techniques[0].passes
    assert const_value(a.vertex_shader.args[0]) == 2.0 and const_value(b.vertex_shader.args[0]) == 3.0
    select_shaders(effect, {"n": 0})
    assert const_value(a.vertex_shader.args[0]) == 1.0
    select_shaders(effect, {"n": 5})  # out of range: no shader, diagnosed when the pass is built
    with pytest.raises(FxError) as err:
        emit_pass(effect, "t", "a", "330")
    assert err.value.diagnostics[0].code == "G0101"


# --------------------------------------------------------------------------- 110 / 100es emulation, drawn
def _array_input(p) -> bool:
    from fxtool.back.glsl.decls import has_array
    return any(has_array(prm.type) for b in (p.vertex_shader, p.pixel_shader) if b is not None
               for prm in b.function.params if "uniform" not in prm.storage)


def _non_square(effect, p) -> bool:
    """A value of a non-square matrix type anywhere in the code the pass runs."""
    from fxtool.ir import nodes as N
    from fxtool.ir.types import NumericType
    from fxtool.proc.reach import binding_reach
    for b in (p.vertex_shader, p.pixel_shader):
        if b is None:
            continue
        for f in binding_reach(effect, b).functions:
            for n in N.walk(f.body) if f.body else ():
                t = getattr(n, "type", None)
                if isinstance(n, N.Expr) and isinstance(t, NumericType) and t.is_matrix and t.rows != t.cols:
                    return True
    return False


def _emulated_passes(effect):
    """Passes written on 100es that use a non-square matrix or take an array shader input: what the emulation
    (back/glsl/matrices.py, element-by-element array inputs) made writable there."""
    out = []
    for t in effect.techniques:
        for p in t.passes:
            try:
                emit_pass(effect, t.name, p.name, "100es")
            except FxError:
                continue
            if _non_square(effect, p) or _array_input(p):
                out.append((t.name, p.name))
    return out


def test_emulated_passes_draw_as_on_330(effects):
    """Each pass of _emulated_passes drawn in Mesa on 110 and 100es gives the 330 pixels (the 330 program has
    mat4x3 and array constructors). Non-square uniforms get deterministic random values within 0.2 of the
    identity, float vectors without an initializer values in [0, 1) (the PRT coefficients are 0 by default:
    black), every sampler a random texture of the dimension it is used with."""
    checked = sum(_draw_on_every_target(effects[rel]) for rel in EFFECTS)
    assert checked >= 15  # the 10 non-square and 5 array-input passes of the corpus newly written on 100es


def _draw_on_every_target(effect) -> int:
    import numpy as np
    from fxtool.ir.types import ArrayType, NumericType
    from fxtool.run.render import render
    passes = _emulated_passes(effect)
    rng = np.random.default_rng(3)
    sets = {}
    for g in effect.uniforms:  # float vectors and non-square matrices without initializers; the rest defaults
        n = g.type.size if isinstance(g.type, ArrayType) else None
        base = g.type.elem if n else g.type
        if not isinstance(base, NumericType) or not base.is_float or g.init is not None:
            continue
        lead = (n,) if n else ()
        if base.is_matrix and base.rows != base.cols:
            sets[g.name] = np.eye(base.rows, base.cols) + rng.uniform(-0.2, 0.2, lead + (base.rows, base.cols))
        elif not base.is_matrix:
            sets[g.name] = rng.uniform(0, 1, lead + ((base.cols,) if base.cols else ()))
    for tech, pass_name in passes:
        # a texture of the dimension each sampler is used with (a generic `sampler` takes its lookups')
        shapes = {"samplerCube": (6, 8, 8, 4), "sampler3D": (4, 8, 8, 4), "sampler1D": (8, 4)}
        textures = {u["name"]: rng.uniform(0, 1, shapes.get(u["type"], (8, 8, 4)))
                    for u in emit_pass(effect, tech, pass_name, "330").reflection["samplers"]}
        ref = render(effect, tech, pass_name, size=(32, 32), sets=sets, backend="gl", target="330", textures=textures)
        assert (np.abs(ref).sum(-1) > 0).sum() > 20, f"{tech}.{pass_name} draws (almost) nothing"
        for target in ("100es", "110"):
            try:
                img = render(effect, tech, pass_name, size=(32, 32), sets=sets, backend="gl", target=target,
                             textures=textures)
            except FxError as e:  # 110 has no array out parameters (G0102), ES 1.00 has them
                assert target == "110" and e.diagnostics[0].code == "G0102", e
                continue
            np.testing.assert_allclose(img, ref, rtol=1e-4, atol=1e-5, err_msg=f"{tech}.{pass_name} {target}")
    return len(passes)
