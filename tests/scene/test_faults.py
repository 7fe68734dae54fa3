"""Scene build faults: a job that raises or runs past --job-timeout (retried once, then failed, the rest built), a
local worker killed mid-build, a client interrupted or killed mid-write (no partial output; a truncated cache
entry is never served), and the manifest mistakes of E0910."""
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest
from helpers import CORPUS, SRC

from fxtool.cli import main

EFFECT = """\
float4 tint;
float4 ps_main() : COLOR { return tint * 0.5; }
technique lit { pass p0 { PixelShader = compile ps_2_0 ps_main(); } }
technique dim { pass p0 { PixelShader = compile ps_2_0 ps_main(); }
                pass p1 { PixelShader = compile ps_2_0 ps_main(); } }
"""
MANIFEST = '[scene]\ntargets = ["330"]\nout = "out"\n[[effect]]\npath = "fx/*.fx"\n'


def small_scene(d, names=("a", "b", "c")):
    (d / "fx").mkdir(parents=True, exist_ok=True)
    for n in names:
        (d / "fx" / f"{n}.fx").write_text(EFFECT.replace("0.5", f"0.{len(n) + ord(n[0]) % 7}"))
    (d / "scene.toml").write_text(MANIFEST)
    return d / "scene.toml"


def report(d):
    return json.loads((d / "out" / "scene-report.json").read_text())


def outputs(out):
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != "scene-report.json"}


def flaky_run_job(monkeypatch, fails: dict):
    """jobs.run_job raising for the effects in `fails` (name -> how many times; -1 always)."""
    import fxtool.scene.jobs as jobs
    real, seen = jobs.run_job, {}

    def run_job(job):
        name = os.path.basename(job.filename)
        seen[name] = seen.get(name, 0) + 1
        if name in fails and (fails[name] < 0 or seen[name] <= fails[name]):
            raise RuntimeError(f"injected failure {seen[name]} in {name}")
        return real(job)
    monkeypatch.setattr(jobs, "run_job", run_job)
    return seen


def test_a_job_that_raises_is_retried_once_then_failed_and_the_rest_is_built(tmp_path, monkeypatch, capsys):
    m = small_scene(tmp_path)
    seen = flaky_run_job(monkeypatch, {"a.fx": 1, "b.fx": -1})
    status = main(["scene", "build", str(m), "-j", "1"])
    rep = report(tmp_path)
    assert status == 2  # a job that raises is an internal error (E0999), which exits 2 on every command
    assert seen == {"a.fx": 2, "b.fx": 2, "c.fx": 1}  # a: raised, then built; b: raised twice
    assert rep["jobs"] == {"executor": "local", "slots": 1, "sent": 5, "retried": 2, "failed": 1}
    built = {o["effect"] for o in rep["outputs"] if not o.get("failed")}
    assert built == {"fx/a.fx", "fx/c.fx"}
    (d,) = rep["diagnostics"]
    assert d["code"] == "E0999" and d["file"] == "fx/b.fx"
    assert "failed twice" in d["message"] and d["message"].count("injected failure") == 2
    assert "error[E0999]" in capsys.readouterr().err
    # a failed job is not cached: once it works, it is built
    monkeypatch.undo()
    assert main(["scene", "build", str(m), "-j", "1"]) == 0
    assert report(tmp_path)["cache"]["jobs_run"] == 1


def slow_run_job(monkeypatch, slow: str):
    import fxtool.scene.jobs as jobs
    real = jobs.run_job

    def run_job(job):
        if os.path.basename(job.filename) == slow:
            time.sleep(60)  # interrupted by the job timeout
        return real(job)
    monkeypatch.setattr(jobs, "run_job", run_job)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_job_past_the_timeout_is_retried_once_then_failed(tmp_path, monkeypatch, jobs):
    import multiprocessing
    if jobs == "2" and multiprocessing.get_start_method() != "fork":
        pytest.skip("the patched job reaches pool workers only through fork")
    m = small_scene(tmp_path)
    slow_run_job(monkeypatch, "b.fx")
    status = main(["scene", "build", str(m), "-j", jobs, "--job-timeout", "0.5"])
    rep = report(tmp_path)
    assert status == 1
    assert rep["jobs"]["retried"] == 1 and rep["jobs"]["failed"] == 1
    assert {o["effect"] for o in rep["outputs"] if not o.get("failed")} == {"fx/a.fx", "fx/c.fx"}
    (d,) = rep["diagnostics"]
    assert d["code"] == "E0911" and d["message"].count("ran past the job timeout (0.5 s)") == 2


def test_job_timeout_and_executor_are_checked_before_work(tmp_path, capsys):
    m = small_scene(tmp_path)
    for bad in (["--job-timeout", "-1"], ["--job-timeout", "soon"], ["--executor", "dask://nohost"],
                ["--executor", "ssh://h:1"]):
        with pytest.raises(SystemExit) as e:
            main(["scene", "build", str(m), *bad])
        assert e.value.code == 2
    assert not (tmp_path / "out").exists()
    assert "is not an executor" in capsys.readouterr().err


def test_dask_executor_without_distributed_is_e0010(tmp_path, monkeypatch, capsys):
    import importlib.util
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "distributed" else real(name, *a))
    m = small_scene(tmp_path)
    assert main(["scene", "build", str(m), "--executor", "dask://127.0.0.1:8786"]) == 2
    err = capsys.readouterr().err
    assert "error[E0010]" in err and "fxtool[cluster]" in err
    assert not (tmp_path / "out").exists()


def test_a_local_worker_killed_mid_build_is_replaced_and_its_jobs_retried(tmp_path, monkeypatch):
    import multiprocessing
    if multiprocessing.get_start_method() != "fork":
        pytest.skip("the slowed job reaches pool workers only through fork")
    psutil = pytest.importorskip("psutil")
    m = small_scene(tmp_path, names=("a", "b", "c", "d", "e", "f"))
    reference = tmp_path / "reference"
    shutil.copytree(tmp_path / "fx", reference / "fx")
    (reference / "scene.toml").write_text(MANIFEST)
    assert main(["scene", "build", str(reference / "scene.toml"), "-j", "1"]) == 0

    import fxtool.scene.jobs as jobs
    real = jobs.run_job

    def run_job(job):
        time.sleep(0.5)  # long enough to be killed in
        return real(job)
    monkeypatch.setattr(jobs, "run_job", run_job)
    me = psutil.Process()
    before = {p.pid for p in me.children()}  # not the pool's: e.g. a multiprocessing helper another test started

    def kill_a_worker():
        for _ in range(2000):
            kids = [p for p in me.children() if p.pid not in before]
            if kids:
                time.sleep(0.2)
                kids[0].kill()
                return
            time.sleep(0.005)
    killer = threading.Thread(target=kill_a_worker)
    killer.start()
    status = main(["scene", "build", str(m), "-j", "2"])
    killer.join()
    rep = report(tmp_path)
    assert status == 0 and rep["jobs"]["retried"] >= 1 and rep["jobs"]["failed"] == 0
    assert outputs(tmp_path / "out") == outputs(reference / "out")


def corpus_scene(d):
    shutil.copytree(CORPUS, d / "Direct3D")
    (d / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\npath = "Direct3D/**/*.fx"\n')
    return d / "scene.toml"


def cli(manifest, *extra):
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.Popen([sys.executable, "-m", "fxtool", "scene", "build", str(manifest), "-j", "2", *extra],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_for(predicate, seconds=120):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.002)
    return False


def test_an_interrupted_or_killed_client_leaves_no_partial_output_and_no_truncated_entry_is_served(tmp_path):
    ref_manifest = corpus_scene(tmp_path / "ref")
    assert cli(ref_manifest).wait(timeout=300) == 1  # the corpus has effects fxtool diagnoses
    reference = outputs(tmp_path / "ref" / "build")
    m = corpus_scene(tmp_path / "s")
    out, cache = tmp_path / "s" / "build", tmp_path / "s" / ".fxtool-cache"

    def blobs():  # entries, not the temporary file a killed build may leave beside them
        return [p for p in (cache / "b").rglob("*") if p.is_file() and not p.name.startswith(".fxtool-")]

    def no_partial_output():
        for name, data in outputs(out).items():
            if not os.path.basename(name).startswith(".fxtool-"):
                assert data == reference[name], name
    for sig in (signal.SIGINT, signal.SIGKILL):
        before = len(blobs())
        p = cli(m)
        assert wait_for(lambda: len(blobs()) >= before + 3), "the build wrote no output"
        p.send_signal(sig)
        code = p.wait(timeout=60)
        assert code == (130 if sig == signal.SIGINT else -signal.SIGKILL)
        no_partial_output()
        assert not (out / "scene-report.json").exists()  # the report is written last
        if sig == signal.SIGINT:  # the writes Ctrl-C waits for are whole: nothing temporary is left
            assert not [p for p in out.rglob(".fxtool-*")]
    entry = blobs()[0]
    entry.write_bytes(entry.read_bytes()[: entry.stat().st_size // 2])  # a torn entry, as a crash would leave it
    assert cli(m).wait(timeout=300) == 1
    rep = json.loads((out / "scene-report.json").read_text())
    assert rep["cache"]["corrupt_entries"] == 1
    assert {k: v for k, v in outputs(out).items() if not os.path.basename(k).startswith(".fxtool-")} == reference


@pytest.mark.parametrize("key, value, message", [
    ("techniques", '["Ocean*"]', "technique 'Ocean*' matches no technique of fx/*.fx (it has dim, lit)"),
    ("passes", '["p7"]', "pass 'p7' matches no pass of the techniques selected in fx/*.fx (it has p0, p1)"),
])
def test_a_technique_or_pass_glob_that_matches_nothing_is_e0910_at_its_line(tmp_path, capsys, key, value, message):
    m = small_scene(tmp_path)
    m.write_text(MANIFEST + f'{key} = {value}\n')
    assert main(["scene", "build", str(m)]) == 2
    err = capsys.readouterr().err
    assert f"scene.toml:6:1: error[E0910]: {message}" in err
    assert main(["scene", "plan", str(m)]) == 2
    assert not (tmp_path / "out").exists()
    m.write_text(MANIFEST + 'techniques = ["l*"]\npasses = ["p1"]\n')  # p1 is dim's, and dim is not selected
    assert main(["scene", "build", str(m)]) == 2
    assert "pass 'p1' matches no pass of the techniques selected in fx/*.fx (it has p0)" in capsys.readouterr().err
