"""scene build on the DX9 SDK corpus: a process pool, failures diagnosed and the rest built, Ctrl-C safety."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
from helpers import CORPUS, SRC

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.cli import main

GLSLANG = shutil.which("glslangValidator")
MANIFEST = """\
[scene]
targets = ["330"]
out = "build"
[[effect]]
path = "Direct3D/**/*.fx"
"""


def corpus_scene(root):
    shutil.copytree(CORPUS, root / "Direct3D")
    (root / "scene.toml").write_text(MANIFEST)
    return root / "scene.toml"


@pytest.fixture(scope="module")
def corpus_build(tmp_path_factory):
    root = tmp_path_factory.mktemp("corpus_scene")
    status = main(["scene", "build", str(corpus_scene(root)), "-j", "2"])
    return root, status, json.loads((root / "build" / "scene-report.json").read_text())


def _expected(root):
    """Per effect: the GLSL `fxtool glsl` would write for each pass, or None when the effect does not load."""
    out = {}
    for path in sorted((root / "Direct3D").rglob("*.fx")):
        rel = path.relative_to(root).as_posix()
        try:
            effect = fxtool.load(str(path))
        except fxtool.FxError:
            out[rel] = None
            continue
        passes = {}
        for t in effect.techniques:
            for p in t.passes:
                try:
                    passes[(t.name, p.name)] = emit_pass(effect, t.name, p.name, "330")
                except fxtool.FxError:
                    passes[(t.name, p.name)] = "failed"
        out[rel] = passes
    return out


def test_corpus_builds_every_pass_the_backend_can_and_diagnoses_the_rest(corpus_build):
    root, status, rep = corpus_build
    expected = _expected(root)
    broken = {e for e, v in expected.items() if v is None or "failed" in v.values()}
    assert broken and status == 1  # some corpus effects do not load yet: a diagnosed failure, the rest built
    error_files = {d["file"] for d in rep["diagnostics"] if d["severity"] == "error"}
    assert error_files and all(f.startswith("Direct3D/") for f in error_files)
    outs = {(o["effect"], o["technique"], o["pass"]): o for o in rep["outputs"] if not o.get("failed")}
    n = 0
    for effect, passes in expected.items():
        for (t, p), prog in (passes or {}).items():
            if prog == "failed":
                assert (effect, t, p) not in outs
                continue
            o = outs[(effect, t, p)]
            files = {f.rsplit(".", 1)[1]: root / f for f in o["files"]}
            assert files["vert"].read_text() == prog.vertex and files["frag"].read_text() == prog.fragment
            n += 1
    assert n == len(outs) > 100
    c = rep["counts"]
    assert c["failed"] >= len(broken) and c["emitted"] + c["cache_hits"] == c["unique"]


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed")
def test_corpus_outputs_pass_glslang(corpus_build):
    root, _, rep = corpus_build
    outs = [o for o in rep["outputs"] if not o.get("failed") and not o["same_as"]]
    for o in outs[::25]:
        for f in o["files"]:
            if f.endswith((".vert", ".frag")):
                r = subprocess.run([GLSLANG, str(root / f)], capture_output=True, text=True)
                assert r.returncode == 0, f + r.stdout


def test_ctrl_c_leaves_no_partial_outputs(corpus_build, tmp_path):
    ref_root = corpus_build[0]
    m = corpus_scene(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    proc = subprocess.Popen([sys.executable, "-m", "fxtool", "scene", "build", str(m), "-j", "2"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.time() + 60
    while time.time() < deadline and proc.poll() is None:
        if (tmp_path / "build").exists() and any((tmp_path / "build").rglob("*.frag")):
            break
        time.sleep(0.01)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole process group
    rc = proc.wait(timeout=60)
    err = proc.stderr.read().decode()
    assert rc in (1, 130) and "Traceback" not in err
    report = tmp_path / "build" / "scene-report.json"
    if report.exists():  # interrupted after the build: the report is whole or absent, never torn
        assert json.loads(report.read_text())["schema"] == "fxtool.scene/1"
    assert not list(tmp_path.rglob(".fxtool-*.tmp*"))
    for f in (tmp_path / "build").rglob("*.*"):
        if f.name != "scene-report.json":
            assert f.read_bytes() == (ref_root / f.relative_to(tmp_path)).read_bytes(), f
