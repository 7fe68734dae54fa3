"""A non-editable install ships the grammar as package data and runs from outside the source tree."""
import os
import subprocess
import sys

from helpers import REPO, SAMPLES


def test_non_editable_install_finds_grammar(tmp_path):
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
                        "--target", str(target), str(REPO)], capture_output=True, text=True, timeout=300,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    assert (target / "fxtool" / "grammars" / "fx.lark").is_file()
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
