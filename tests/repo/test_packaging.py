"""Packaging: the wheel holds every subpackage and the grammar, carries the version from fxtool.__version__,
and, installed outside the source tree, finds its grammar; the core import stays light."""
import os
import re
import subprocess
import sys
import zipfile

import pytest
from helpers import REPO, SAMPLES, SRC


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """The wheel pip builds from the working tree (once per test run)."""
    out = tmp_path_factory.mktemp("wheel")
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation",
                        "-w", str(out), str(REPO)], capture_output=True, text=True, timeout=300, cwd=out)
    assert r.returncode == 0, r.stderr[-3000:]
    (path,) = out.glob("fxtool-*.whl")
    return path


def test_wheel_holds_every_subpackage_and_the_grammar(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    sources = sorted(os.path.relpath(os.path.join(d, f), SRC).replace(os.sep, "/")
                     for d, _, files in os.walk(SRC / "fxtool", followlinks=True)  # grammars/ is a link
                     for f in files if f.endswith(".py"))
    assert len(sources) > 50
    assert [s for s in sources if s not in names] == []
    packages = {os.path.dirname(s) for s in sources}
    # a folder without __init__.py would be a namespace package, which packages.find leaves out
    assert sorted(p for p in packages if f"{p}/__init__.py" not in names) == []
    assert {"fxtool/run", "fxtool/cli", "fxtool/back/numpy", "fxtool/lint/rules", "fxtool/grammars"} <= packages
    grammar = zipfile.ZipFile(wheel).read("fxtool/grammars/fx.lark").decode()
    assert grammar == (REPO / "grammars" / "fx.lark").read_text()


def test_version_is_written_once(wheel):
    import fxtool
    meta = zipfile.ZipFile(wheel).read(f"fxtool-{fxtool.__version__}.dist-info/METADATA").decode()
    assert f"\nVersion: {fxtool.__version__}\n" in meta
    text = (REPO / "pyproject.toml").read_text()
    assert re.search(r'(?m)^dynamic = \["version"\]', text) and not re.search(r'(?m)^version = "', text)


def test_installed_wheel_finds_grammar(tmp_path, wheel):
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target),
                        str(wheel)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (target / "fxtool" / "grammars" / "fx.lark").is_file()
    assert not (target / "fxtool" / "grammars").is_symlink()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(target)
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")  # a fresh parser cache: the grammar is really read
    code = ("import fxtool, sys; e = fxtool.load(sys.argv[1]); "
            "assert fxtool.__file__.startswith(sys.argv[2]), fxtool.__file__; print(len(e.functions))")
    r = subprocess.run([sys.executable, "-c", code, str(SAMPLES / "oren_nayar.fx"), str(target)],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) >= 2
    r = subprocess.run([sys.executable, "-m", "fxtool", "reflect", str(SAMPLES / "seed" / "part2_white.fx")],
                       capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert r.returncode == 0 and "technique main" in r.stdout, r.stderr


def test_core_import_is_light():
    """`import fxtool` and loading an effect must not import numpy (the CLI's cold start depends on it)."""
    code = ("import sys, fxtool; fxtool.load(sys.argv[1]); "
            "bad = [m for m in ('numpy', 'moderngl', 'PIL', 'matplotlib', 'pcpp') if m in sys.modules]; print(bad)")
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-c", code, str(SAMPLES / "seed" / "part3_diffuse.fx")],
                       capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


@pytest.mark.parametrize("command", ["reflect", "lint", "glsl"])
def test_cold_commands_do_not_import_numpy_lark_or_pcpp(tmp_path, command):
    """A cold `fxtool reflect|lint|glsl` of one effect imports neither numpy nor lark (the parser is generated),
    nor pcpp for an effect that needs no macro expansion: the dependencies only other commands use. Run without
    site (-S): a site .pth file's imports would hide fxtool's own."""
    import shutil
    sample = tmp_path / "oren_nayar.fx"  # outside the repository: no pyproject.toml above it
    shutil.copy(SAMPLES / "oren_nayar.fx", sample)
    args = [command, str(sample)] + (["-o", str(tmp_path / "out")] if command == "glsl" else [])
    unused = ["numpy", "lark", "pcpp"]
    # (what the interpreter's own start-up imported, such as a site .pth file's, is not counted)
    code = ("import sys; before = set(sys.modules); from fxtool.cli import main; rc = main(sys.argv[2:]); "
            "bad = [m for m in sys.argv[1].split() if m in sys.modules and m not in before]; "
            "print(rc, bad, file=sys.stderr)")
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-S", "-c", code, " ".join(unused), *args], capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=120)
    assert r.stderr.strip().splitlines()[-1] in ("0 []", "1 []"), r.stderr


def _reflect_in_a_new_interpreter(tmp_path, code: str) -> list:
    """The stderr lines of `code` run by a new interpreter with fxtool's source on its path, the sample's copy as
    its argument."""
    import shutil
    sample = tmp_path / "oren_nayar.fx"
    shutil.copy(SAMPLES / "oren_nayar.fx", sample)
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-c", code, str(sample)], capture_output=True, text=True, env=env,
                       cwd=tmp_path, timeout=120)
    return r.stderr.strip().splitlines() or [r.stderr]


def test_a_fresh_process_freezes_its_start_up_and_collects_again_afterwards(tmp_path):
    """`entry` (console script, python -m fxtool) turns the cyclic GC off for start-up, then freezes what start-up
    made and turns it back on before the command runs; `main` called as a function touches neither."""
    lines = _reflect_in_a_new_interpreter(tmp_path, (
        "import gc, io, sys, contextlib; import fxtool.cli as c\n"
        "seen = []\n"
        "run = c._start_up\n"
        "def spy(*a):\n"
        "    seen.append(gc.isenabled()); run(*a); seen.append((gc.isenabled(), gc.get_freeze_count()))\n"
        "c._start_up = spy\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out):\n"
        "    plain = c.main(['reflect', sys.argv[1]])\n"
        "    print(plain, gc.isenabled(), gc.get_freeze_count(), seen, file=sys.stderr)\n"
        "    gc.disable()\n"
        "    fresh = c.main(['reflect', sys.argv[1]], fresh_process=True)\n"
        "print(fresh, gc.isenabled(), seen[0], seen[1][0], seen[1][1] > 10000, file=sys.stderr)\n"))
    assert lines[-2] == "0 True 0 []", lines  # a plain call: collection on, nothing frozen, no start-up step
    assert lines[-1] == "0 True False True True", lines  # off during start-up, on after it, >10k frozen


def test_only_a_fresh_process_raises_the_collectors_young_threshold(tmp_path):
    """The command line collects the young generation every 50 000 allocations (the front end's many short-lived
    objects); `main` called as a library function leaves the caller's thresholds as they are."""
    lines = _reflect_in_a_new_interpreter(tmp_path, (
        "import gc, io, sys, contextlib; import fxtool.cli as c\n"
        "before = gc.get_threshold()\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    c.main(['reflect', sys.argv[1]])\n"
        "    plain = gc.get_threshold()\n"
        "    c.main(['reflect', sys.argv[1]], fresh_process=True)\n"
        "print(before == plain, gc.get_threshold()[0], file=sys.stderr)\n"))
    assert lines[-1] == "True 50000", lines
