"""scene build on the samples: outputs equal to `fxtool glsl`, folded uniforms, merges, --verify, failures."""
import json
import re
import shutil
import subprocess
import textwrap

import numpy as np
import pytest
from helpers import SAMPLES

from fxtool.cli import main

GLSLANG = shutil.which("glslangValidator")

FOLD_FX = """\
int g_NumLights = 4;
float g_Gain = 1;
float3 g_LightColor[4];
float4 tint;
float4 ps_main(float2 uv : TEXCOORD0) : COLOR
{
   float4 c = tint;
   if (g_NumLights > 2) {
      c.rgb += g_LightColor[2] * g_Gain;
   } else {
      c.rgb -= uv.x * g_Gain;
   }
   for (int i = 0; i < g_NumLights; i++) {
      c.rgb += g_LightColor[i] * uv.y;
   }
   c.a = g_NumLights % 3 == 1 ? 0.5 : 0.25;
   return c;
}
float4 vs_main(float4 pos : POSITION, inout float2 uv : TEXCOORD0) : POSITION { return pos; }
technique lit { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def build(tmp_path, *extra, manifest="scene.toml"):
    return main(["scene", "build", str(tmp_path / manifest), "-j", "1", *extra])


def report(tmp_path, out="build"):
    return json.loads((tmp_path / out / "scene-report.json").read_text())


@pytest.fixture(scope="module")
def samples_build(tmp_path_factory):
    root = tmp_path_factory.mktemp("samples_scene")
    shutil.copytree(SAMPLES, root / "samples")
    (root / "scene.toml").write_text(textwrap.dedent("""\
        [scene]
        targets = ["330"]
        out = "build"
        [[effect]]
        path = "samples/**/*.fx"
        [[effect]]
        path = "samples/point_lights.fx"
        techniques = ["pixel_lit"]
        uniforms = { light_count_active = 0, specular_power = 8 }
    """))
    status = main(["scene", "build", str(root / "scene.toml"), "-j", "2", "--verify"])
    return root, status, report(root)


def test_samples_build_diagnoses_the_broken_sample_and_writes_the_rest(samples_build):
    root, status, rep = samples_build
    assert status == 1
    assert rep["schema"] == "fxtool.scene/1"
    codes = {(d["file"], d["code"]) for d in rep["diagnostics"] if d["severity"] == "error"}
    assert codes == {("samples/seed/part3_verbatim_broken.fx", "E0200")}
    c = rep["counts"]
    assert c["failed"] >= 1 and c["emitted"] > 40
    assert c["requested"] == c["excluded"] + c["merged"] + c["unique"] + c["failed"]
    for o in rep["outputs"]:
        if not o.get("failed"):
            assert all((root / f).is_file() for f in o["files"])
    assert not list(root.rglob(".fxtool-*.tmp*"))  # no temporary file left behind


def test_a_pass_with_nothing_fixed_is_exactly_what_fxtool_glsl_writes(samples_build, tmp_path):
    root, _, rep = samples_build
    checked = 0
    for name in ("oren_nayar.fx", "point_lights.fx", "textured.fx", "glass_multipass.fx"):
        out = tmp_path / name
        assert main(["glsl", str(root / "samples" / name), "-o", str(out)]) == 0
        for o in rep["outputs"]:
            if o["effect"] == f"samples/{name}" and not o["uniforms"]:
                for f in o["files"]:
                    expected = out / f.rsplit("/", 1)[1]
                    assert (root / f).read_bytes() == expected.read_bytes(), f
                    checked += 1
        assert checked and {p.name for p in out.iterdir()} <= {f.rsplit("/", 1)[1] for o in rep["outputs"]
                                                               for f in o["files"] if o["effect"] == f"samples/{name}"}


def test_fixed_uniforms_vanish_from_code_and_uploads(samples_build):
    root, _, rep = samples_build
    fixed = [o for o in rep["outputs"] if o["uniforms"] and o["effect"] == "samples/point_lights.fx"]
    assert [o["technique"] for o in fixed] == ["pixel_lit"]
    o = fixed[0]
    assert o["ops_after"] < o["ops_before"]
    frag = next(root / f for f in o["files"] if f.endswith(".frag"))
    refl = json.loads(next(root / f for f in o["files"] if f.endswith(".json")).read_text())
    text = frag.read_text()
    assert "light_count_active" not in text and "specular_power" not in text
    uploads = {u["name"] for u in refl["uniforms"] if u["upload"]}
    assert "light_count_active" not in uploads and "specular_power" not in uploads and "albedo" in uploads
    assert refl["fixed_uniforms"] == {"light_count_active": 0, "specular_power": 8}
    plain = next(x for x in rep["outputs"] if x["effect"] == o["effect"] and x["technique"] == "pixel_lit"
                 and not x["uniforms"])
    plain_refl = json.loads(next(root / f for f in plain["files"] if f.endswith(".json")).read_text())
    assert "light_count_active" in {u["name"] for u in plain_refl["uniforms"] if u["upload"]}


def fold_scene(tmp_path, uniforms="{ g_NumLights = 0, g_Gain = 2.5 }", targets='["330"]'):
    (tmp_path / "fold.fx").write_text(FOLD_FX)
    (tmp_path / "scene.toml").write_text(textwrap.dedent(f"""\
        [scene]
        targets = {targets}
        out = "build"
        [[effect]]
        path = "fold.fx"
        uniforms = {uniforms}
    """))


def _files(tmp_path, rec):
    return {f.rsplit(".", 1)[1]: (tmp_path / f) for f in rec["files"]}


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed")
def test_folded_branches_and_loops_are_gone_and_the_glsl_draws_the_same_pixels(tmp_path):
    from gl_util import draw, egl_context

    import fxtool
    from fxtool.back.glsl import GlslProgram, emit_pass
    fold_scene(tmp_path, "{ g_NumLights = 0, g_Gain = 2.5 }")
    assert build(tmp_path) == 0
    rec = report(tmp_path)["outputs"][0]
    files = _files(tmp_path, rec)
    frag = files["frag"].read_text()
    assert not re.search(r"\b(for|if|g_NumLights|g_Gain)\b", frag), frag
    assert "2.5" in frag
    assert rec["ops_after"] < rec["ops_before"]
    for stage in ("vert", "frag"):
        r = subprocess.run([GLSLANG, str(files[stage])], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout
    # Drawn in Mesa: the specialised program with the other uniforms, the original with all of them.
    ctx = egl_context()
    refl = json.loads(files["json"].read_text())
    spec = GlslProgram("lit", "p0", "330", files["vert"].read_text(), frag, refl)
    orig = emit_pass(fxtool.load(str(tmp_path / "fold.fx")), "lit", "p0", "330")
    tri = np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], dtype=np.float32)
    uv = np.array([[0.1, 0.2], [0.9, 0.3], [0.2, 0.8]], dtype=np.float32)
    colors = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9], [0.2, 0.1, 0.0]])
    base = {"tint": np.array([0.1, 0.2, 0.3, 0.4]), "g_LightColor": colors}
    got = draw(ctx, spec, {"POSITION0": tri, "TEXCOORD0": uv}, base)[0]
    want = draw(ctx, orig, {"POSITION0": tri, "TEXCOORD0": uv}, dict(base, g_NumLights=0, g_Gain=2.5))[0]
    assert np.abs(got - want).max() < 1e-6
    assert np.abs(want[..., :3] - np.array([0.1, 0.2, 0.3])).max() > 0.05  # the uv term did something


def test_verify_passes_on_a_correct_fold_and_catches_a_wrong_one(tmp_path, monkeypatch, capsys):
    fold_scene(tmp_path, "{ g_NumLights = 3, g_Gain = 0.5 }", targets='["330", "numpy"]')
    assert build(tmp_path, "--verify") == 0
    capsys.readouterr()
    from fxtool.proc import constfold, specialize

    def wrong(e):  # off by one on every integer fold: `i < 3` runs as `i < 4`
        v = constfold.const_value(e)
        return v + 1 if type(v) is int else v
    monkeypatch.setattr(specialize, "const_value", wrong)
    assert build(tmp_path, "--verify", "--cache", str(tmp_path / "other-cache")) == 2
    err = capsys.readouterr().err
    assert "error[E0909]" in err and "differs from the unspecialised pass" in err
    rep = report(tmp_path)
    assert rep["counts"]["failed"] == 2 and all(o.get("failed") for o in rep["outputs"])


def test_numpy_target_writes_the_generated_modules(tmp_path):
    fold_scene(tmp_path, "{ g_NumLights = 1 }", targets='["numpy"]')
    assert build(tmp_path) == 0
    rec = report(tmp_path)["outputs"][0]
    assert [f.rsplit("/", 1)[1] for f in rec["files"]] == ["ps_main.py", "vs_main.py"]
    ns = {}
    exec(compile((tmp_path / rec["files"][0]).read_text(), "ps_main.py", "exec"), ns)
    out = ns["shader"]({"TEXCOORD0": np.array([[0.5, 1.0]])},
                       {"tint": np.zeros(4), "g_LightColor": np.ones((4, 3)), "g_Gain": 1.0})
    # one light: g_NumLights > 2 is false (rgb -= 0.5 * gain), the loop adds light 0 * uv.y once, a = 0.5
    assert np.allclose(out["COLOR0"], [[0.5, 0.5, 0.5, 0.5]])


def test_a_define_the_pass_never_tests_is_built_once_and_says_same_as(tmp_path):
    (tmp_path / "m.fx").write_text(textwrap.dedent("""\
        float4 tint;
        float4 ps_a() : COLOR { return tint; }
        float4 ps_b() : COLOR {
        #if DETAIL
           return tint * 2;
        #else
           return tint;
        #endif
        }
        technique a { pass p0 { PixelShader = compile ps_2_0 ps_a(); } }
        technique b { pass p0 { PixelShader = compile ps_2_0 ps_b(); } }
    """))
    (tmp_path / "scene.toml").write_text(textwrap.dedent("""\
        [scene]
        out = "build"
        [[effect]]
        path = "m.fx"
        defines = { DETAIL = [false, "1"] }
    """))
    assert build(tmp_path) == 0
    rep = report(tmp_path)
    by = {(o["technique"], o["variant"]): o for o in rep["outputs"]}
    assert by[("a", "DETAIL=1")]["same_as"] == by[("a", "default")]["key"]
    assert by[("a", "DETAIL=1")]["files"] == by[("a", "default")]["files"]
    assert by[("b", "DETAIL=1")]["same_as"] is None
    assert not (tmp_path / "build" / "m" / "DETAIL=1" / "a.p0.frag").exists()
    assert rep["counts"]["unique"] == 3 and rep["counts"]["merged"] == 1


def test_a_fixed_value_that_does_not_fit_fails_that_variant(tmp_path, capsys):
    fold_scene(tmp_path, "{ g_LightColor = [1, 2] }")
    assert build(tmp_path) == 2
    err = capsys.readouterr().err
    assert "error[E0906]" in err and "scene.toml:6:" in err and "Traceback" not in err


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed")
@pytest.mark.parametrize("lights, unrolled", [(1, True), (2, True), (3, False)])
def test_a_loop_with_a_small_constant_trip_count_is_unrolled_when_that_does_not_grow_it(tmp_path, lights, unrolled):
    from gl_util import draw, egl_context

    import fxtool
    from fxtool.back.glsl import GlslProgram, emit_pass
    fold_scene(tmp_path, f"{{ g_NumLights = {lights} }}")
    assert build(tmp_path, "--verify") == 0  # NumPy: the unrolled pass against the loop, random inputs
    rec = report(tmp_path)["outputs"][0]
    files = _files(tmp_path, rec)
    frag = files["frag"].read_text()
    # the loop body is 2 operations (+=, *), its condition and step 1 each: n copies never exceed 4
    assert (re.search(r"\bfor\b", frag) is None) == unrolled, frag
    if unrolled:
        assert all(f"g_LightColor[{i}]" in frag for i in range(lights)) and f"g_LightColor[{lights}]" not in frag
    r = subprocess.run([GLSLANG, str(files["frag"])], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout
    ctx = egl_context()
    spec = GlslProgram("lit", "p0", "330", files["vert"].read_text(), frag, json.loads(files["json"].read_text()))
    orig = emit_pass(fxtool.load(str(tmp_path / "fold.fx")), "lit", "p0", "330")
    tri = np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], dtype=np.float32)
    uv = np.array([[0.1, 0.2], [0.9, 0.3], [0.2, 0.8]], dtype=np.float32)
    colors = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9], [0.2, 0.1, 0.0]])
    base = {"tint": np.array([0.1, 0.2, 0.3, 0.4]), "g_LightColor": colors, "g_Gain": 0.5}
    got = draw(ctx, spec, {"POSITION0": tri, "TEXCOORD0": uv}, base)[0]
    want = draw(ctx, orig, {"POSITION0": tri, "TEXCOORD0": uv}, dict(base, g_NumLights=lights))[0]
    assert np.abs(got - want).max() < 1e-6


def test_unrolling_keeps_loops_it_cannot_unroll():
    from fxtool.front.pipeline import compile_effect
    from fxtool.ir import nodes as N
    from fxtool.proc.specialize import operation_count, specialize
    src = """\
        int n = 4;
        float4 tint;
        float4 ps_main(float2 uv : TEXCOORD0) : COLOR
        {
           float4 c = 0;
           for (int i = 0; i < n; i++) { c += tint; }
           [loop] for (int j = 0; j < n; j++) { c.x += j; }
           for (int k = 0; k < n; k++) { if (c.x > 2) break; c += uv.x; }
           for (int m = 0; m < n; m++) { c += m; m += 0; }
           for (int q = 0; q < n; q += 2) { c.y -= q; }
           return c;
        }
        technique t { pass p0 { PixelShader = compile ps_3_0 ps_main(); } }
    """
    effect = compile_effect(textwrap.dedent(src))
    for value, loops in ((4, 4), (2, 3), (0, 0)):
        spec = specialize(effect, {"n": value})
        body = spec.function("ps_main").body
        fors = [s for s in N.walk(body) if isinstance(s, N.For)]
        # n = 4: the first loop would grow (4 x 1 > 1 + 2), [loop], break and a write to the index keep theirs,
        # the step-2 loop has 2 trips of 1 operation (<= 3): unrolled. n = 2: the first unrolls too.
        assert len(fors) == loops, (value, [f.init.vars[0].name for f in fors])
        p = spec.techniques[0].passes[0]
        assert operation_count(spec, p) <= operation_count(effect, effect.techniques[0].passes[0])


def test_a_fixed_shader_array_index_builds_the_element_it_selects(tmp_path):
    """`uniforms = { CurNumBones = 0 }` means what --set CurNumBones=0 means: vsArray[0] = VShade(1) is built."""
    import shutil
    from helpers import CORPUS
    shutil.copy(CORPUS / "SkinnedMesh" / "skinnedmesh.fx", tmp_path / "skinned.fx")
    for n, uniforms in ((0, "{ CurNumBones = 0 }"), (2, "{}")):  # fixed; the initial value 2
        (tmp_path / "scene.toml").write_text(textwrap.dedent(f"""\
            [scene]
            targets = ["330"]
            out = "build{n}"
            defines = {{ MATRIX_PALETTE_SIZE_DEFAULT = "35" }}
            [[effect]]
            path = "skinned.fx"
            uniforms = {uniforms}
        """))
        assert build(tmp_path) == 0
        files = _files(tmp_path, report(tmp_path, f"build{n}")["outputs"][0])
        assert f"NumBones = {n + 1}.0;" in files["vert"].read_text()  # an SM 2/3 int is a GLSL float
        refl = json.loads(files["json"].read_text())
        ch = refl["shader_choices"]["vertex_shader"]
        assert (ch["chosen"], ch["chosen_by"]) == ((0, "set") if uniforms != "{}" else (2, "initial value"))
        assert refl.get("fixed_uniforms") == ({"CurNumBones": 0} if uniforms != "{}" else None)
