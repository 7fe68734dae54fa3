"""`fxtool lint` over a process pool (-j): the same findings, output and exit code as one process, in the same
order; fixes written alike; a single file never starts a pool."""
import concurrent.futures
import io
import shutil
from contextlib import redirect_stderr, redirect_stdout

import pytest

from fxtool.cli import main
from helpers import CORPUS, SAMPLES


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main(list(argv))
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    """The DX9 SDK corpus and the samples side by side (effects that fail to parse included)."""
    root = tmp_path_factory.mktemp("tree")
    shutil.copytree(CORPUS, root / "dxsdk9")
    shutil.copytree(SAMPLES, root / "samples")
    return root


@pytest.mark.parametrize("fmt", ["json", "text"])
def test_parallel_lint_equals_serial(tree, fmt):
    serial = run("lint", str(tree), "-j", "1", "--output-format", fmt, "--color", "never")
    parallel = run("lint", str(tree), "-j", "2", "--output-format", fmt, "--color", "never")
    assert serial[1].count("\n") > 100  # a real run: many findings
    assert parallel == serial


def test_default_jobs_equal_serial_with_statistics(tree):
    assert run("lint", str(tree), "--statistics") == run("lint", str(tree), "-j", "1", "--statistics")


def test_parallel_fix_writes_what_serial_fix_writes(tmp_path):
    src = SAMPLES / "part1_naming.fx"
    for d in ("a", "b"):
        for i in range(3):
            (tmp_path / d).mkdir(exist_ok=True)
            shutil.copy(src, tmp_path / d / f"e{i}.fx")
    ra = run("lint", str(tmp_path / "a"), "--fix", "-j", "1")
    rb = run("lint", str(tmp_path / "b"), "--fix", "-j", "3")
    assert ra[0] == rb[0]
    fixed = [(tmp_path / "a" / f"e{i}.fx").read_text() for i in range(3)]
    assert fixed[0] != src.read_text()  # fixes were applied
    assert [(tmp_path / "b" / f"e{i}.fx").read_text() for i in range(3)] == fixed
    assert ra[1].replace(str(tmp_path / "a"), "") == rb[1].replace(str(tmp_path / "b"), "")


def test_a_single_file_never_starts_a_pool(monkeypatch):
    def no_pool(*a, **k):
        raise AssertionError("a process pool was started for one file")
    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", no_pool)
    rc, out, _ = run("lint", str(SAMPLES / "part1_naming.fx"), "-j", "4", "--output-format", "concise")
    assert rc == 1 and out.strip()


def test_jobs_must_be_positive():
    rc, _, err = run("lint", str(SAMPLES), "-j", "0")
    assert rc == 2 and "error[E0303]" in err
