"""Scene job units: self-contained (a worker opens no source file), and define sets answered without a parse."""
import json
import os
import pickle
import shutil
import subprocess
import sys
import textwrap

import pytest
from helpers import CORPUS, SRC

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.cli import main
from fxtool.scene import load, plan
from fxtool.scene.build import make_units, safe_run, split_jobs

GLSLANG = shutil.which("glslangValidator")

EFFECT = """\
#include "local.fxh"
#include <lib.fxh>
float4 tint;
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return shade(tint, uv) * GAIN; }
float4 vs_main(float4 pos : POSITION, inout float2 uv : TEXCOORD0) : POSITION { return pos; }
technique lit { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""

# A worker: unpickle the job from stdin, refuse to open anything outside Python's own import path, run it,
# pickle the results to stdout. Its cwd holds no source.
WORKER = textwrap.dedent("""\
    import os, pickle, sys
    job = pickle.load(sys.stdin.buffer)
    allowed = [os.path.realpath(p) for p in sys.path if p and os.path.isabs(p)]
    opened = []
    def hook(event, args):
        if event == "open" and isinstance(args[0], str):
            p = os.path.realpath(args[0])
            if not any(p.startswith(a + os.sep) or p == a for a in allowed):
                opened.append(p)
    sys.addaudithook(hook)
    from fxtool.scene.build import safe_run
    results = safe_run(job)
    pickle.dump((results, opened), sys.stdout.buffer)
""")


def _scene(root):
    (root / "fx").mkdir()
    (root / "inc").mkdir()
    (root / "fx" / "e.fx").write_text(EFFECT)
    (root / "fx" / "local.fxh").write_text("#define GAIN 2\n")
    (root / "inc" / "lib.fxh").write_text("float4 shade(float4 c, float2 uv) { return c * uv.x; }\n")
    (root / "scene.toml").write_text(textwrap.dedent("""\
        [scene]
        targets = ["330", "numpy"]
        include_dirs = ["inc"]
        [[effect]]
        path = "fx/e.fx"
        uniforms = { tint = [1, 0.5, 0.25, 1] }
    """))
    return root / "scene.toml"


def test_a_job_runs_in_a_process_that_has_no_sources(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    units, diags = make_units(plan(load(str(_scene(src)))), verify=True)
    assert not diags
    (job, _), = split_jobs(units, 1)
    assert len(job.files) == 3  # the effect and its two includes, by content
    here = safe_run(job)
    data = pickle.dumps(job)
    shutil.rmtree(src)  # no source left anywhere
    empty = tmp_path / "empty"
    empty.mkdir()
    env = dict(os.environ, PYTHONPATH=str(SRC))
    proc = subprocess.run([sys.executable, "-c", WORKER], input=data, capture_output=True, cwd=empty, env=env,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr.decode()
    there, opened = pickle.loads(proc.stdout)
    assert opened == []
    assert [r.loaded for r in there] == [True]
    got = [(p.technique, p.pass_, p.target, p.files, p.content) for p in there[0].passes]
    want = [(p.technique, p.pass_, p.target, p.files, p.content) for p in here[0].passes]
    assert got == want and len(got) == 2
    assert set(got[0][3]) == {"lit.p0.vert", "lit.p0.frag", "lit.p0.json"}
    assert b"* 2.0" in got[0][3]["lit.p0.frag"] or b"2.0 *" in got[0][3]["lit.p0.frag"]  # GAIN from local.fxh
    assert there[0].inputs == here[0].inputs  # the files read, with their hashes, as if read from disk


def test_a_job_with_a_computed_include_is_packed_by_preprocessing(tmp_path):
    (tmp_path / "fx").mkdir()
    (tmp_path / "fx" / "e.fx").write_text('#define HEADER "h.fxh"\n#include HEADER\n'
                                          "float4 ps_main() : COLOR { return K; }\n"
                                          "technique t { pass p0 { PixelShader = compile ps_2_0 ps_main(); } }\n")
    (tmp_path / "fx" / "h.fxh").write_text("#define K float4(1, 2, 3, 4)\n")
    (tmp_path / "scene.toml").write_text('[scene]\ntargets = ["330"]\n[[effect]]\npath = "fx/e.fx"\n')
    units, _ = make_units(plan(load(str(tmp_path / "scene.toml"))), verify=False)
    (job, _), = split_jobs(units, 1)
    assert sorted(os.path.basename(p) for p in job.files) == ["e.fx", "h.fxh"]
    (tmp_path / "fx" / "h.fxh").unlink()  # the job does not need it on disk
    r, = safe_run(job)
    assert r.loaded and b"vec4(1.0, 2.0, 3.0, 4.0)" in r.passes[0].files["t.p0.frag"]


# ---------------------------------------------------------------- define sets answered without a parse

SPLIT_FX = """\
float4 tint;
float4 ps_a(float2 uv : TEXCOORD0) : COLOR
{
   float4 c = tint;
#if QUALITY > 1
   c *= 2;
#endif
   return c;
}
#ifdef SHADOW
float4 shadow_term(float2 uv) { return uv.xyxy; }
#endif
float4 ps_b(float2 uv : TEXCOORD0) : COLOR
{
#ifdef SHADOW
   return tint * shadow_term(uv);
#else
   return tint;
#endif
}
#ifdef UNUSED_HELPER
float4 helper(float4 x) { return x * FACTOR; }
#endif
technique a { pass p0 { PixelShader = compile ps_2_0 ps_a(); } }
technique b { pass p0 { PixelShader = compile ps_2_0 ps_b(); } }
"""


def _split_scene(root, techniques):
    (root / "e.fx").write_text(SPLIT_FX)
    (root / "scene.toml").write_text(textwrap.dedent(f"""\
        [scene]
        targets = ["330"]
        out = "build"
        [[effect]]
        path = "e.fx"
        techniques = {json.dumps(techniques)}
        defines = {{ QUALITY = ["1", "2"], SHADOW = [false, "1"], UNUSED_HELPER = [false, "1"], FACTOR = ["2", "3"] }}
    """))


def _build(root, *extra):
    status = main(["scene", "build", str(root / "scene.toml"), "-j", "1", *extra])
    return status, json.loads((root / "build" / "scene-report.json").read_text())


@pytest.mark.parametrize("techniques, parsed", [(["a"], 2), (["b"], 2), (["a", "b"], 4)])
def test_define_sets_that_a_pass_never_tests_are_not_parsed(tmp_path, techniques, parsed):
    _split_scene(tmp_path, techniques)
    status, rep = _build(tmp_path)
    assert status == 0
    w = rep["work"]
    # the scan already merges nothing here (every define is mentioned): 2 x 2 x 2 x 2 define sets
    assert w["forms"] == 16 and w["parsed"] == parsed and w["answered"] == 16 - parsed
    # every answered output is what a parse of its own define set gives
    for o in rep["outputs"]:
        defines = {k: v for k, v in o["defines"].items() if v is not None}
        effect = fxtool.load(str(tmp_path / "e.fx"), defines=defines)
        prog = emit_pass(effect, o["technique"], o["pass"], "330")
        frag = next(f for f in o["files"] if f.endswith(".frag"))
        assert (tmp_path / frag).read_text() == prog.fragment
    assert rep["counts"]["unique"] == parsed


def test_answered_define_sets_come_back_from_the_cache_and_a_new_value_is_answered_too(tmp_path):
    _split_scene(tmp_path, ["a"])
    _build(tmp_path)
    status, rep = _build(tmp_path)
    assert status == 0 and rep["work"]["from_cache"] == 16 and rep["work"]["parsed"] == 0
    toml = (tmp_path / "scene.toml").read_text().replace('FACTOR = ["2", "3"]', 'FACTOR = ["2", "3", "4"]')
    (tmp_path / "scene.toml").write_text(toml)
    status, rep = _build(tmp_path)
    assert status == 0
    assert rep["work"] == {"forms": 24, "from_cache": 16, "edits_not_reaching": 0, "parsed": 0, "answered": 8}


def test_a_hazard_in_a_region_makes_its_test_count_for_every_pass(tmp_path):
    fx = SPLIT_FX.replace("#ifdef UNUSED_HELPER\n", "#ifdef UNUSED_HELPER\n#error not supported\n")
    _split_scene(tmp_path, ["a"])
    (tmp_path / "e.fx").write_text(fx)
    status, rep = _build(tmp_path)
    assert status == 1  # the UNUSED_HELPER=1 sets fail to preprocess: they must not be answered by the others
    # the 8 sets with UNUSED_HELPER=1 are each parsed (and fail); the other 8 need a parse per QUALITY
    assert rep["counts"]["failed"] == 8 and rep["work"]["parsed"] == 10 and rep["work"]["answered"] == 6
    assert {d["code"] for d in rep["diagnostics"]} == {"E0101"}
    assert all(o["defines"]["UNUSED_HELPER"] is None for o in rep["outputs"])


def test_corpus_effects_with_defines_answered_by_one_parse(tmp_path):
    shutil.copytree(CORPUS / "HDRCubeMap", tmp_path / "HDRCubeMap")
    shutil.copytree(CORPUS / "MultiAnimation", tmp_path / "MultiAnimation")
    (tmp_path / "scene.toml").write_text(textwrap.dedent("""\
        [scene]
        targets = ["330"]
        out = "build"
        [[effect]]
        path = "HDRCubeMap/HDRCubeMap.fx"
        techniques = ["RenderLight*", "RenderHDREnvMap*"]
        defines = { MAX_NUM_LIGHTS = ["2", "4", "8"] }
        [[effect]]
        path = "MultiAnimation/MultiAnimation.fx"
        techniques = ["RenderScene"]
        defines = { MATRIX_PALETTE_SIZE_DEFAULT = ["26", "35"] }
        [[effect]]
        path = "MultiAnimation/MultiAnimation.fx"
        techniques = ["Skinning20"]
        defines = { MATRIX_PALETTE_SIZE_DEFAULT = ["26", "35"] }
    """))
    status, rep = _build(tmp_path)
    assert status == 0
    # HDRCubeMap: 3 sets, one parse (the lights count is tested for RenderScene only); MultiAnimation: one
    # define set holds both selections and the palette size counts for Skinning20, so both sets are parsed
    w = rep["work"]
    assert w["forms"] == 5 and w["parsed"] == 3 and w["answered"] == 2
    for o in rep["outputs"]:
        defines = {k: v for k, v in o["defines"].items() if v is not None}
        effect = fxtool.load(str(tmp_path / o["effect"]), defines=defines)
        prog = emit_pass(effect, o["technique"], o["pass"], "330")
        for f in o["files"]:
            want = {".vert": prog.vertex, ".frag": prog.fragment}.get(os.path.splitext(f)[1])
            if want is not None:
                assert (tmp_path / f).read_text() == want


# ---------------------------------------------------------------- stale outputs

def test_a_manifest_change_removes_the_outputs_the_scene_no_longer_produces_and_nothing_else(tmp_path):
    _split_scene(tmp_path, ["a", "b"])
    status, first = _build(tmp_path)
    assert status == 0
    old = {f for o in first["outputs"] for f in o["files"]}
    keep = tmp_path / "build" / "e" / "mine.txt"  # a file of the user's among the outputs
    keep.write_text("not fxtool's")
    outside = tmp_path / "notes.txt"
    outside.write_text("listed by a doctored report")
    toml = (tmp_path / "scene.toml").read_text()
    (tmp_path / "scene.toml").write_text(toml.replace('["a", "b"]', '["a"]').replace('SHADOW = [false, "1"], ', ""))
    # a report that lists a file outside OUT must not make the build delete it
    doctored = dict(first, outputs=first["outputs"] + [dict(first["outputs"][0], files=["notes.txt"])])
    (tmp_path / "build" / "scene-report.json").write_text(json.dumps(doctored))
    status, rep = main(["scene", "build", str(tmp_path / "scene.toml"), "-j", "1", "--dry-run"]), None
    assert status == 0 and all((tmp_path / f).is_file() for f in old)  # a dry run removes nothing
    status, rep = _build(tmp_path)
    assert status == 0
    new = {f for o in rep["outputs"] for f in o["files"]}
    assert sorted(rep["removed"]) == sorted(old - new) and rep["removed"]
    assert all(not (tmp_path / f).exists() for f in old - new)
    assert all((tmp_path / f).is_file() for f in new)
    assert keep.read_text() == "not fxtool's" and outside.is_file()
    # folders the removal emptied are gone, the others stay
    assert not any(p.is_dir() and not any(p.iterdir()) for p in (tmp_path / "build").rglob("*"))
    status, again = _build(tmp_path)
    assert again["removed"] == []


def test_the_old_outputs_of_a_pass_that_fails_now_are_kept(tmp_path):
    _split_scene(tmp_path, ["a"])
    _, first = _build(tmp_path)
    q2 = {f for o in first["outputs"] if o["defines"]["QUALITY"] == "2" for f in o["files"]}
    (tmp_path / "e.fx").write_text(SPLIT_FX.replace("c *= 2;", "c *= undefined_name;"))
    status, rep = _build(tmp_path)
    assert status == 1 and rep["counts"]["failed"] == 8  # QUALITY=2 does not load now
    assert rep["removed"] == [] and q2 and all((tmp_path / f).is_file() for f in q2)


# ---------------------------------------------------------------- output layout with several targets

def test_output_layout_with_several_targets(tmp_path):
    _scene(tmp_path)
    toml = (tmp_path / "scene.toml").read_text().replace('targets = ["330", "numpy"]',
                                                          'targets = ["120", "330", "300es", "numpy"]')
    (tmp_path / "scene.toml").write_text(toml.replace("uniforms = { tint = [1, 0.5, 0.25, 1] }\n", ""))
    status = main(["scene", "build", str(tmp_path / "scene.toml"), "-j", "1"])
    assert status == 0
    variant = tmp_path / "build" / "shaders" / "fx" / "e" / "default"
    assert sorted(p.name for p in variant.iterdir()) == sorted(
        [f"lit.p0.{t}.{x}" for t in ("120", "330", "300es") for x in ("vert", "frag", "json")]
        + ["ps_main.py", "vs_main.py"])
    effect = fxtool.load(str(tmp_path / "fx" / "e.fx"), include_dirs=[str(tmp_path / "inc")])
    for t in ("120", "330", "300es"):  # each file is what `fxtool glsl --target` writes, and compiles
        prog = emit_pass(effect, "lit", "p0", t)
        assert (variant / f"lit.p0.{t}.vert").read_text() == prog.vertex
        assert (variant / f"lit.p0.{t}.frag").read_text() == prog.fragment
        assert json.loads((variant / f"lit.p0.{t}.json").read_text()) == json.loads(json.dumps(prog.reflection))
        if GLSLANG:
            for ext in ("vert", "frag"):
                r = subprocess.run([GLSLANG, str(variant / f"lit.p0.{t}.{ext}")], capture_output=True, text=True)
                assert r.returncode == 0, r.stdout
    ns: dict = {}
    exec(compile((variant / "ps_main.py").read_text(), "ps_main.py", "exec"), ns)  # a loadable module


def test_a_single_glsl_target_keeps_the_plain_names(tmp_path):
    _scene(tmp_path)
    toml = (tmp_path / "scene.toml").read_text().replace('targets = ["330", "numpy"]', 'targets = ["300es"]')
    (tmp_path / "scene.toml").write_text(toml)
    assert main(["scene", "build", str(tmp_path / "scene.toml"), "-j", "1"]) == 0
    variant = tmp_path / "build" / "shaders" / "fx" / "e" / "tint=1_0.5_0.25_1"
    assert sorted(p.name for p in variant.iterdir()) == ["lit.p0.frag", "lit.p0.json", "lit.p0.vert"]


# ---------------------------------------------------------------- an edited header

def test_editing_a_shared_corpus_header_rebuilds_only_the_passes_whose_code_changed(tmp_path):
    shutil.copytree(CORPUS / "MultiAnimation", tmp_path / "MultiAnimation")
    (tmp_path / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n'
                                         '[[effect]]\npath = "MultiAnimation/MultiAnimation.fx"\n')
    status, first = _build(tmp_path)
    assert status == 0
    passes = {(o["technique"], o["pass"]) for o in first["outputs"]}
    assert passes == {("RenderScene", "p0"), ("Skinning20", "p0")}
    before = {o["technique"]: (tmp_path / o["files"][0]).stat().st_mtime_ns for o in first["outputs"]}
    header = tmp_path / "MultiAnimation" / "skin.vsh"
    header.write_text(header.read_text().replace("float fLastWeight = 1.0;", "float fLastWeight = 0.5;"))
    status, rep = _build(tmp_path)
    assert status == 0
    assert rep["work"]["parsed"] == 1  # the effect that includes it
    rebuilt = {o["technique"] for o in rep["outputs"] if not o["cached"]}
    assert rebuilt == {"Skinning20"} and rep["counts"]["emitted"] == 1 and rep["counts"]["cache_hits"] == 1
    after = {o["technique"]: (tmp_path / o["files"][0]).stat().st_mtime_ns for o in rep["outputs"]}
    assert after["RenderScene"] == before["RenderScene"]  # its files are not even rewritten
    vert = next(f for o in rep["outputs"] if o["technique"] == "Skinning20" for f in o["files"] if f.endswith(".vert"))
    assert "0.5" in (tmp_path / vert).read_text()
    header.write_text(header.read_text() + "\n// a comment\n")  # no code changes: nothing is re-emitted
    status, rep = _build(tmp_path)
    assert status == 0 and rep["counts"]["emitted"] == 0 and rep["counts"]["cache_hits"] == 2


def test_a_header_edit_that_reaches_none_of_a_define_sets_passes_needs_no_parse(tmp_path):
    shutil.copytree(CORPUS / "MultiAnimation", tmp_path / "MultiAnimation")
    (tmp_path / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\n'
                                         'path = "MultiAnimation/MultiAnimation.fx"\ntechniques = ["RenderScene"]\n')
    _build(tmp_path)
    header = tmp_path / "MultiAnimation" / "skin.vsh"
    original = header.read_text()
    header.write_text(original.replace("float fLastWeight = 1.0;", "float fLastWeight = 0.5;"))
    status, rep = _build(tmp_path)  # VS_Skin: only Skinning20 calls it
    assert status == 0
    assert rep["work"]["parsed"] == 0 and rep["work"]["edits_not_reaching"] == 1
    assert rep["counts"]["cache_hits"] == 1 and rep["counts"]["emitted"] == 0
    status, rep = _build(tmp_path)  # the entry now records the new hash: a plain hit
    assert rep["work"]["edits_not_reaching"] == 0 and rep["work"]["from_cache"] == 1
    # what RenderScene does reach: the include guard's directives, any new directive
    for edit in (original.replace("#define VS_SKIN_VSH", "#define VS_SKIN_VSH\n#define EXTRA 1"),
                 original.replace("float4x3 amPalette", "static const float unused_k = 1;\nfloat4x3 amPalette")):
        header.write_text(edit)
        status, rep = _build(tmp_path)
        assert status == 0 and rep["work"]["parsed"] == 1, edit[:40]
