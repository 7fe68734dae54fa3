"""The CLI conventions: one flag spelling per concept (old spellings as hidden aliases), missing optional packages
reported before any work with the extra to install, and library packages free of argparse and of fxtool.cli."""
import argparse
import ast
import json
import os
import subprocess
import sys

import pytest

from helpers import REPO, SAMPLES, SRC

SPEC = str(SAMPLES / "brdf" / "bench.toml")
ON = str(SAMPLES / "oren_nayar.fx")


def _parser(command: str) -> argparse.ArgumentParser:
    import importlib
    p = argparse.ArgumentParser(prog=f"fxtool {command}")
    importlib.import_module(f"fxtool.cli.{command}").add_arguments(p)
    return p


@pytest.mark.parametrize("command, argv, dest, value", [
    ("reflect", [ON, "--json"], "output_format", "json"),
    ("bench", [SPEC, "--json", "r.json"], "report", "r.json"),
    ("stress", [ON, "--entry", "ps_main", "--json", "r.json"], "report", "r.json"),
])
def test_old_spellings_are_hidden_aliases(command, argv, dest, value):
    p = _parser(command)
    assert getattr(p.parse_args(argv), dest) == value
    assert "--json" not in p.format_help()


@pytest.mark.parametrize("command, flags", [
    ("reflect", ["--output-format"]), ("lint", ["--output-format"]), ("rule", ["--output-format"]),
    ("glsl", ["-o", "--output"]), ("render", ["-o", "--output"]),
    ("bench", ["--report"]), ("stress", ["--report"]),
])
def test_shared_flags_are_spelled_alike(command, flags):
    text = _parser(command).format_help()
    for f in flags:
        assert f in text.replace(",", " ").split(), (command, f)


def _cli(*argv, hide=None, cwd=None):
    """Run `fxtool` in a subprocess, with the module `hide` made unimportable (as if its extra were missing)."""
    code = ("import sys\n"
            + (f"sys.modules[{hide!r}] = None\n" if hide else "")
            + "from fxtool.cli import main\nsys.exit(main(sys.argv[1:]))\n")
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, env=env,
                          timeout=120, cwd=cwd)


def test_reflect_output_format_json_matches_old_switch():
    new, old = _cli("reflect", "--output-format", "json", ON), _cli("reflect", "--json", ON)
    assert new.returncode == old.returncode == 0, new.stderr + old.stderr
    assert json.loads(new.stdout) == json.loads(old.stdout)
    assert [t["name"] for t in json.loads(new.stdout)["techniques"]] == ["oren_nayar_rewrite"]


def test_bench_plot_without_matplotlib_fails_before_benchmarking(tmp_path):
    png, report = tmp_path / "p.png", tmp_path / "r.json"
    r = _cli("bench", SPEC, "--plot", str(png), "--report", str(report), hide="matplotlib")
    assert r.returncode == 2
    assert "error[E0010]" in r.stderr and "pip install 'fxtool[plot]'" in r.stderr
    assert "Traceback" not in r.stderr
    assert r.stdout == ""  # no table: the benchmark never ran
    assert not png.exists() and not report.exists()


def test_render_png_without_pillow_fails_before_rendering(tmp_path):
    png = tmp_path / "o.png"
    r = _cli("render", ON, "--size", "8x8", "-o", str(png), hide="PIL")
    assert r.returncode == 2
    assert "error[E0010]" in r.stderr and "pip install 'fxtool[image]'" in r.stderr
    assert "Traceback" not in r.stderr and os.listdir(tmp_path) == []
    # .npy output needs no pillow
    npy = tmp_path / "o.npy"
    r = _cli("render", ON, "--size", "8x8", "-o", str(npy), hide="PIL")
    assert r.returncode == 0, r.stderr
    import numpy as np
    assert np.load(npy).shape == (8, 8, 4)


def test_gl_backend_without_moderngl_names_the_extra(tmp_path):
    r = _cli("render", ON, "--backend", "gl", "-o", str(tmp_path / "o.npy"), hide="moderngl")
    assert r.returncode == 2 and "pip install 'fxtool[gl]'" in r.stderr and "Traceback" not in r.stderr
    r = _cli("bench", SPEC, "--backend", "all", hide="moderngl")
    assert r.returncode == 2 and "pip install 'fxtool[gl]'" in r.stderr and r.stdout == ""


def test_report_into_a_missing_folder_fails_before_work(tmp_path):
    r = _cli("bench", SPEC, "--report", str(tmp_path / "no" / "r.json"))
    assert r.returncode == 2 and "error[E0011]" in r.stderr and r.stdout == ""


def _imports(path):
    """Absolute names of the modules a source file imports (relative imports resolved)."""
    rel = path.relative_to(SRC).with_suffix("")
    package = list(rel.parts[:-1])  # a module's package; for __init__ the package itself
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            yield mod
            yield from (f"{mod}.{a.name}" for a in node.names)


def test_library_packages_hold_no_argparse_and_never_import_the_cli():
    cli = SRC / "fxtool" / "cli"
    checked = 0
    for path in sorted((SRC / "fxtool").rglob("*.py")):
        if cli in path.parents or path.name == "__main__.py":
            continue
        checked += 1
        bad = [m for m in _imports(path) if m == "argparse" or m == "fxtool.cli" or m.startswith("fxtool.cli.")]
        assert not bad, f"{path.relative_to(REPO)} imports {bad}"
    assert checked > 30


def test_import_scan_sees_relative_imports():
    """The scanner resolves `from ..cli import x` (a check that cannot see it would pass vacuously)."""
    mods = set(_imports(SRC / "fxtool" / "cli" / "reflect.py"))
    assert "fxtool.cli.common" in mods and "fxtool.proc.reflect" in mods


def test_an_interrupted_command_exits_130(monkeypatch):
    """Ctrl-C during a command is exit status 130 (the README's exit-code table), without a traceback."""
    import fxtool.cli.reflect as reflect

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(reflect, "run", interrupted)
    from fxtool.cli import main
    assert main(["reflect", "any.fx"]) == 130
