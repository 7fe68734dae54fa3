"""`--set NAME=VALUE` on glsl, reflect, numpy and render: one meaning (proc.select.set_values). It selects the
element an indexed shader array builds and fixes the uniform's value (folded on glsl/reflect/numpy, uploaded
at draw time by render); bad values are E0012, exit 2, nothing written."""
import json
import shutil
import subprocess

import numpy as np
import pytest

import fxtool
from fxtool.cli import main
from fxtool.proc.select import set_values
from fxtool.diagnostics import FxError, Span
from gl_util import egl_context
from helpers import CORPUS, corpus_defines

GLSLANG = shutil.which("glslangValidator")
SKINNED = "SkinnedMesh/skinnedmesh.fx"  # int CurNumBones = 2; vsArray[4] = {VShade(1) .. VShade(4)}
MULTI = "MultiAnimation/MultiAnimation.fx"  # the same with vsArray20 = {VertSkinning(1) .. (4)}
SPAN = Span("<command line>", 1, 1)

# a pixel-shader array: the element drawn decides the colour, so pixels say which one was built
ARRAY_FX = """
int pick = 0;
float gain = 1.0;
float4 vs_main(float4 p : POSITION) : POSITION { return p; }
float4 ps_level(uniform float level) : COLOR { return float4(level * gain, 0.5, 0.25, 1); }
PixelShader shades[3] = { compile ps_2_0 ps_level(0.25), compile ps_2_0 ps_level(0.5), compile ps_2_0 ps_level(0.75) };
technique t { pass p0 { VertexShader = compile vs_2_0 vs_main(); PixelShader = (shades[pick]); } }
"""


def _corpus(rel):
    return [str(CORPUS / rel)] + [f"-D{k}={v}" for k, v in corpus_defines(rel).items()]


def _validate(tmp_path, source, stage):
    path = tmp_path / f"s.{stage}"
    path.write_text(source)
    r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
    return "" if r.returncode == 0 else r.stdout + r.stderr


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("rel", [SKINNED, MULTI])
def test_every_choice_of_a_corpus_shader_array_validates_and_links(tmp_path, rel):
    ctx = egl_context()
    built = set()
    for n in range(4):
        out = tmp_path / str(n)
        assert main(["glsl", *_corpus(rel), "--set", f"CurNumBones={n}", "-o", str(out)]) == 0
        tech = "t0" if rel == SKINNED else "Skinning20"
        vert, frag, js = ((out / f"{tech}.p0.{ext}").read_text() for ext in ("vert", "frag", "json"))
        for stage, src in (("vert", vert), ("frag", frag)):
            assert not _validate(tmp_path, src, stage)
        ctx.program(vertex_shader=vert, fragment_shader=frag).release()
        refl = json.loads(js)
        ch = refl["shader_choices"]["vertex_shader"]
        assert (ch["chosen"], ch["chosen_by"]) == (n, "set") and len(ch["choices"]) == 4
        assert refl["fixed_uniforms"] == {"CurNumBones": n}
        # element n compiles its entry with n + 1 bones: the loop bound the GLSL keeps (an SM 2/3 int is a float)
        assert f"NumBones = {n + 1}.0;" in vert or f"iNumBones = {n + 1}.0;" in vert, vert
        built.add(vert)
    assert len(built) == 4  # four different programs
    if rel == SKINNED:  # without --set: the initial value 2, said so
        assert main(["glsl", *_corpus(rel), "-o", str(tmp_path / "d")]) == 0
        ch = json.loads((tmp_path / "d" / "t0.p0.json").read_text())["shader_choices"]["vertex_shader"]
        assert (ch["chosen"], ch["chosen_by"]) == (2, "initial value")


def test_reflect_lists_every_choice_and_why(capsys):
    assert main(["reflect", *_corpus(MULTI), "--output-format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    p = next(t for t in d["techniques"] if t["name"] == "Skinning20")["passes"][0]
    assert p["vertex_shader"]["args"] == [3] and "fixed_uniforms" not in d
    assert (p["shader_choices"]["vertex_shader"]["chosen"], p["shader_choices"]["vertex_shader"]["chosen_by"]) \
        == (2, "initial value")
    assert main(["reflect", *_corpus(MULTI), "--set", "CurNumBones=0", "--output-format", "json"]) == 0
    d = json.loads(capsys.readouterr().out)
    p = next(t for t in d["techniques"] if t["name"] == "Skinning20")["passes"][0]
    ch = p["shader_choices"]["vertex_shader"]
    assert p["vertex_shader"]["args"] == [1] and (ch["chosen"], ch["chosen_by"]) == (0, "set")
    assert [c["args"] for c in ch["choices"]] == [[1], [2], [3], [4]]
    assert d["fixed_uniforms"] == {"CurNumBones": 0}
    assert "CurNumBones" not in {u["name"] for u in d["uniforms"]}  # folded: not a uniform any more
    assert main(["reflect", *_corpus(MULTI), "--set", "CurNumBones=1"]) == 0
    text = capsys.readouterr().out
    assert "vertex shader: VertSkinning(2)" in text and "vsArray20[CurNumBones], index 1 (set)" in text
    assert "fixed uniforms" in text and "CurNumBones = 1" in text


@pytest.mark.parametrize("sets, message", [
    (["CurNumBones=4"], "needs an index in 0..3"),
    (["CurNumBones=-1"], "needs an index in 0..3"),
    (["CurNumBones=1.5"], "is not an integer"),
    (["CurNumBones=1,2"], "(1 components), --set gives 2"),
    (["NoSuchUniform=1"], "the effect has no uniform 'NoSuchUniform'"),
    (["lhtDir=1,2"], "(4 components), --set gives 2"),
    (["CurNumBones"], "expected NAME=VALUE"),
    (["CurNumBones=two"], "invalid --set CurNumBones value"),
])
@pytest.mark.parametrize("command", ["glsl", "reflect", "numpy", "render"])
def test_bad_values_are_e0012_and_nothing_is_written(tmp_path, capsys, command, sets, message):
    out = tmp_path / ("out.npy" if command == "render" else "out")
    extra = {"glsl": ["-o", str(out)], "reflect": [], "numpy": ["--entry", "VShade"], "render": ["-o", str(out)]}
    argv = [command, *_corpus(SKINNED), *extra[command]]
    for s in sets:
        argv += ["--set", s]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "error[E0012]" in err and message in err and "Traceback" not in err, err
    assert not out.exists()


def test_a_static_cannot_be_set():
    effect = fxtool.loads("static float k = 1; float4 ps() : COLOR { return k; }\n"
                          "technique t { pass p { PixelShader = compile ps_2_0 ps(); } }", "s.fx")
    with pytest.raises(FxError) as err:
        set_values(effect, {"k": 2.0}, SPAN)
    assert err.value.diagnostics[0].code == "E0012" and "static" in err.value.diagnostics[0].message


def test_numpy_set_folds_the_uniform_and_gives_the_values_of_an_upload(capsys):
    """Folded with --set, the module has no uniform left and computes what the unfolded module computes when
    the value is uploaded."""
    src = "float gain = 1.0;\nfloat4 ps(float2 uv : TEXCOORD0) : COLOR { return float4(uv * gain, gain * gain, 1); }\n"
    effect = fxtool.loads(src, "f.fx")
    uv = np.array([[0.25, 0.5], [1.0, -2.0]])
    uploaded = effect.compile_numpy("ps")({"TEXCOORD0": uv}, {"gain": 3.0})["COLOR0"]
    folded = set_values(fxtool.loads(src, "f.fx"), {"gain": 3.0}, SPAN).compile_numpy("ps")
    np.testing.assert_array_equal(folded({"TEXCOORD0": uv}, {})["COLOR0"], uploaded)
    np.testing.assert_allclose(uploaded, [[0.75, 1.5, 9, 1], [3, -6, 9, 1]])
    assert "gain" not in folded.source


def test_numpy_cli_set(tmp_path, capsys):
    path = tmp_path / "gain.fx"
    path.write_text("float gain = 1.0;\nfloat4 ps(float2 uv : TEXCOORD0) : COLOR { return float4(uv * gain, 0, 1); }\n")
    assert main(["numpy", str(path), "--entry", "ps", "--set", "gain=0.5"]) == 0
    ns = {}
    exec(compile(capsys.readouterr().out, "printed.py", "exec"), ns)
    out = ns["shader"]({"TEXCOORD0": np.array([[1.0, 2.0]])}, {"gain": 100.0})  # an upload cannot change it
    np.testing.assert_allclose(out["COLOR0"], [[0.5, 1.0, 0, 1]])


@pytest.mark.parametrize("backend", ["numpy", "gl"])
def test_render_set_picks_the_shader_and_sets_the_uniform(tmp_path, backend):
    """render --set pick=N draws element N of the pixel-shader array; --set gain=G is the value at draw time."""
    path = tmp_path / "array.fx"
    path.write_text(ARRAY_FX)
    for argv, red in (([], 0.25), (["--set", "pick=2"], 0.75), (["--set", "pick=1", "--set", "gain=0.5"], 0.25)):
        out = tmp_path / "img.npy"
        assert main(["render", str(path), "--mesh", "quad", "--size", "8x8", "--backend", backend, *argv,
                     "-o", str(out)]) == 0
        img = np.load(out)
        np.testing.assert_allclose(img[4, 4], [red, 0.5, 0.25, 1.0], rtol=1e-6)
    assert main(["render", str(path), "--set", "pick=3", "-o", str(tmp_path / "x.npy")]) == 2


def test_glsl_set_on_the_array_reproduction(tmp_path):
    path = tmp_path / "array.fx"
    path.write_text(ARRAY_FX)
    assert main(["glsl", str(path), "--set", "pick=1", "--set", "gain=2", "-o", str(tmp_path / "o")]) == 0
    frag = (tmp_path / "o" / "t.p0.frag").read_text()
    refl = json.loads((tmp_path / "o" / "t.p0.json").read_text())
    assert "gain" not in frag and "1.0" in frag  # 0.5 * 2 folded
    assert refl["fixed_uniforms"] == {"pick": 1, "gain": 2}
    assert "gain" not in {u["name"] for u in refl["uniforms"]}
