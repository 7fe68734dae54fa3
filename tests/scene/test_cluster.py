"""Scene builds on a real Dask cluster: one distributed.LocalCluster for the module (two worker processes,
127.0.0.1 only). Outputs equal a local build's byte for byte; only cache misses are sent; a worker killed
mid-build costs a retry, not the build; a worker running another fxtool is refused; the CLI's --executor."""
import json
import logging
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest
from helpers import CORPUS, SRC

from fxtool.scene import load, plan
from fxtool.scene.build import Options, build
from fxtool.scene.dispatch import ExecutorError

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    import dask
    # a task whose worker dies fails at once (KilledWorker), so that fxtool's own retry is what is tested
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        c = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                     dashboard_address=None, silence_logs=logging.CRITICAL)
    client = distributed.Client(c, set_as_default=False)
    try:
        yield c, client, "dask://" + c.scheduler_address.split("://", 1)[1]
    finally:
        client.close()
        c.close()


def corpus_scene(d):
    shutil.copytree(CORPUS, d / "Direct3D")
    (d / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\npath = "Direct3D/**/*.fx"\n')
    return str(d / "scene.toml")


def outputs(d):
    out = d / "build"
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


def run(manifest, executor="local", jobs=2):
    return build(plan(load(manifest)), Options(jobs=jobs, cache_dir=os.path.join(os.path.dirname(manifest), "cache"),
                                               executor=executor))


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The DX9 SDK corpus built locally (-j 2): its outputs and report."""
    d = tmp_path_factory.mktemp("local")
    outcome = run(corpus_scene(d))
    return outputs(d), outcome.report


def comparable(report):
    return [{k: v for k, v in o.items() if k != "cached"} for o in report["outputs"]], report["counts"], \
        report["diagnostics"]


# `reference` before `cluster`: the local build forks its pool before the client's threads exist
def test_a_dask_build_equals_the_local_build_byte_for_byte_and_sends_only_misses(reference, cluster, tmp_path):
    _, client, url = cluster
    m = corpus_scene(tmp_path)
    outcome = run(m, url)
    files, rep = reference
    assert outputs(tmp_path) == files and len(files) > 500
    assert comparable(outcome.report) == comparable(rep)
    jobs = outcome.report["jobs"]
    assert jobs["executor"] == url and jobs["slots"] == 2 and jobs["retried"] == 0 and jobs["sent"] >= 64
    assert outcome.status == 1  # the corpus's diagnosed effects fail the same way there
    again = run(m, url)  # everything is in the client's cache: nothing is sent
    assert again.report["jobs"]["sent"] == 0 and again.report["cache"]["jobs_run"] == 0
    # one edited effect: one job goes out
    fx = tmp_path / "Direct3D" / "BasicHLSL" / "BasicHLSL.fx"
    fx.write_text(fx.read_text() + "\n// edited\n")
    edited = run(m, url)
    assert edited.report["jobs"]["sent"] == 1 and edited.report["cache"]["jobs_run"] == 1


def test_a_worker_killed_mid_build_costs_a_retry_elsewhere_not_the_build(cluster, reference, tmp_path):
    _, client, url = cluster
    m = corpus_scene(tmp_path)
    pids = client.run(os.getpid)
    killed = []

    def kill_one():
        end = time.monotonic() + 120
        while time.monotonic() < end and not killed:
            busy = [w for w, keys in client.processing().items() if keys]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(busy[0])
            time.sleep(0.005)
    killer = threading.Thread(target=kill_one)
    killer.start()
    outcome = run(m, url)
    killer.join()
    assert killed
    assert outcome.report["jobs"]["retried"] >= 1 and outcome.report["jobs"]["failed"] == 0
    assert outputs(tmp_path) == reference[0]
    assert comparable(outcome.report) == comparable(reference[1])
    client.wait_for_workers(2, timeout=120)  # the nanny starts a new worker


def test_a_worker_with_another_fxtool_is_refused(cluster, tmp_path, capsys):
    _, client, url = cluster
    (tmp_path / "fx").mkdir()
    (tmp_path / "fx" / "e.fx").write_text("float4 ps() : COLOR { return 1; }\n"
                                          "technique t { pass p { PixelShader = compile ps_2_0 ps(); } }\n")
    (tmp_path / "scene.toml").write_text('[scene]\nout = "build"\n[[effect]]\npath = "fx/e.fx"\n')
    m = str(tmp_path / "scene.toml")
    victim = sorted(client.nthreads())[0]

    def pretend(fp):
        import fxtool
        from fxtool.scene import cache
        cache._FINGERPRINT = None if fp is None else (fxtool.__version__, fp)
    client.run(pretend, "0.1.0+another", workers=[victim])
    try:
        with pytest.raises(ExecutorError, match=f"worker {victim} runs another fxtool .*0.1.0\\+another"):
            run(m, url)
        # an executor given in the Python API is not asked beforehand: the job itself refuses on that worker
        with pytest.raises(ExecutorError, match="runs another fxtool"):
            run(m, client.get_executor(workers=[victim]))
        from fxtool.cli import main
        assert main(["scene", "build", m, "--executor", url]) == 2
        assert "error: worker" in capsys.readouterr().err
        assert not (tmp_path / "build").exists()
    finally:
        client.run(pretend, None, workers=[victim])
    assert run(m, url).status == 0


def test_the_command_line_builds_on_the_scheduler_it_names(cluster, reference, tmp_path):
    _, client, url = cluster
    m = corpus_scene(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    p = subprocess.run([sys.executable, "-m", "fxtool", "scene", "build", m, "--executor", url, "--cache",
                        str(tmp_path / "cache")], env=env, capture_output=True, text=True, timeout=300)
    assert p.returncode == 1, p.stderr  # as the local build: the corpus's diagnosed effects
    rep = json.loads((tmp_path / "build" / "scene-report.json").read_text())
    assert rep["jobs"]["executor"] == url and rep["jobs"]["sent"] >= 64
    files = outputs(tmp_path)
    files.pop("scene-report.json")
    assert files == reference[0]


def test_an_unreachable_scheduler_is_an_error_before_any_output(tmp_path, monkeypatch, capsys):
    import fxtool.scene.dispatch as dispatch
    monkeypatch.setattr(dispatch, "CONNECT_TIMEOUT", 1.0)
    (tmp_path / "fx").mkdir()
    (tmp_path / "fx" / "e.fx").write_text("float4 ps() : COLOR { return 1; }\n"
                                          "technique t { pass p { PixelShader = compile ps_2_0 ps(); } }\n")
    (tmp_path / "scene.toml").write_text('[scene]\nout = "build"\n[[effect]]\npath = "fx/e.fx"\n')
    from fxtool.cli import main
    assert main(["scene", "build", str(tmp_path / "scene.toml"), "--executor", "dask://127.0.0.1:9"]) == 2
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not (tmp_path / "build").exists()
