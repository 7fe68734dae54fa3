"""The lint command on other people's code: no prefix flags, severities, summary, --quiet, excludes, --add-noqa,
--watch, and progress on a terminal (a pseudo-terminal) but never in a pipe."""
from __future__ import annotations

import argparse
import importlib
import io
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

from helpers import CORPORA, SAMPLES, SRC, main_in_process

from fxtool.cli import COMMANDS, _Parser

NVIDIA = CORPORA / "nvidia"
ENV = dict(os.environ, PYTHONPATH=str(SRC), COLUMNS="200")


run_cli = main_in_process  # (exit code, stdout, stderr) of fxtool ARGV in this process


def on_terminal(argv, timeout=240, cwd=None) -> tuple:
    """Run `fxtool ARGV` with stderr on a pseudo-terminal: (exit code, stdout, what the terminal showed)."""
    import pty
    master, slave = pty.openpty()
    p = subprocess.Popen([sys.executable, "-m", "fxtool", *map(str, argv)], stdout=subprocess.PIPE, stderr=slave,
                         stdin=subprocess.DEVNULL, env=ENV, cwd=cwd)
    os.close(slave)
    chunks = []

    def read():
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: the child closed the terminal
                return
            if not data:
                return
            chunks.append(data)
    t = threading.Thread(target=read, daemon=True)
    t.start()
    out, _ = p.communicate(timeout=timeout)
    t.join(10)
    os.close(master)
    return p.returncode, out.decode(), b"".join(chunks).decode(errors="replace")


def in_pipe(argv, timeout=240, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fxtool", *map(str, argv)], capture_output=True, text=True,
                          env=ENV, timeout=timeout, cwd=cwd)


# ---------------------------------------------------------------------------- arguments
def _parsers(p) -> list:
    """A parser and its subcommands' parsers (`scene build`), depth first."""
    out = [p]
    for a in p._actions:
        if isinstance(a, argparse._SubParsersAction):
            for sub in a.choices.values():
                out += _parsers(sub)
    return out


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_no_command_accepts_a_prefix_of_a_flag(command):
    top = _Parser(prog=f"fxtool {command}")
    importlib.import_module(COMMANDS[command][0]).add_arguments(top)
    checked = 0
    for p in _parsers(top):
        flags = [s for a in p._actions for s in a.option_strings if s.startswith("--") and s != "--help"]
        for flag in flags:
            prefix = flag[:-1]
            if len(prefix) < 3 or any(f.startswith(prefix) and f != flag for f in flags):
                continue  # a prefix of two flags is ambiguous anyway
            found = p._parse_optional(prefix)  # how argparse reads the word: the action it names, if any
            found = found[0] if isinstance(found, list) else found
            assert found is None or found[0] is None, (command, prefix)
            checked += 1
    assert checked


def test_fi_is_an_error_with_the_subcommands_usage_and_the_closest_flag(tmp_path):
    f = tmp_path / "p1.fx"
    shutil.copy(SAMPLES / "part1_naming.fx", f)
    before = f.read_text()
    rc, out, err = run_cli("lint", f, "--fi")
    assert rc == 2 and f.read_text() == before
    assert err.startswith("usage: fxtool lint ") and "did you mean `--fix`?" in err
    rc, _, err = run_cli("lint", f, "--output-fromat", "json")
    assert rc == 2 and "did you mean `--output-format`?" in err and "usage: fxtool lint " in err
    rc, _, err = run_cli("scene", "build", "x.toml", "--verfy")
    assert rc == 2 and "usage: fxtool scene build " in err and "did you mean `--verify`?" in err


# ---------------------------------------------------------------------------- output
BROKEN = SAMPLES / "seed" / "part3_verbatim_broken.fx"


def test_severity_in_text_and_concise_and_the_summary_counts_them_apart():
    rc, out, _ = run_cli("lint", BROKEN)
    heads = [line for line in out.splitlines() if line.startswith(str(BROKEN))]
    assert rc == 1 and [h.split(": ", 2)[1] for h in heads] == ["warning[N001]", "warning[C001]", "error[E0200]"]
    assert out.rstrip().endswith("Found 1 error and 2 warnings.")
    rc, out, _ = run_cli("lint", "--output-format", "concise", BROKEN)
    assert out.splitlines()[2] == f"{BROKEN}:34:20: error[E0200]: undeclared identifier 'light_world'"
    rc, out, _ = run_cli("lint", "--quiet", BROKEN)
    assert rc == 1 and "Found" not in out and out.count("warning[") == 2


def test_fix_marks_say_which_fixes_need_unsafe_fixes(tmp_path):
    rc, out, _ = run_cli("lint", "--select", "N002,N005", SAMPLES / "part1_naming.fx")
    assert "warning[N002]: [~] matrix 'wvp'" in out and "warning[N005]: [*] " in out
    assert "[*] 2 fixable with the `--fix` option." in out
    assert "[~] 2 fixable with `--fix --unsafe-fixes`" in out
    rc, out, _ = run_cli("lint", "--unsafe-fixes", "--select", "N002,N005", SAMPLES / "part1_naming.fx")
    assert "[~]" not in out and "[*] 4 fixable" in out
    rc, out, _ = run_cli("rule", "N002")
    assert "unsafe, applied only with `--fix --unsafe-fixes`" in out


def test_exclude_extend_exclude_and_a_folder_without_effect_files(tmp_path):
    for name in ("a.fx", "vendor/b.fx", "gen/c.fx"):
        (tmp_path / name).parent.mkdir(exist_ok=True)
        shutil.copy(SAMPLES / "part1_naming.fx", tmp_path / name)
    files = lambda out: sorted({line.split(":")[0].replace(str(tmp_path) + os.sep, "")  # noqa: E731
                                for line in out.splitlines()})
    rc, out, _ = run_cli("lint", "--output-format", "concise", tmp_path)
    assert files(out) == ["a.fx", "gen/c.fx", "vendor/b.fx"]
    rc, out, _ = run_cli("lint", "--output-format", "concise", "--extend-exclude", "vendor/", tmp_path)
    assert files(out) == ["a.fx", "gen/c.fx"]
    rc, out, _ = run_cli("lint", "--output-format", "concise", "--exclude", "gen,vendor", tmp_path)
    assert files(out) == ["a.fx"]
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "notes.txt").write_text("no effects here")
    rc, out, err = run_cli("lint", tmp_path / "empty")
    assert rc == 0 and "All checks passed!" not in out
    assert f"warning: no effect files (*.fx, *.fxh, *.hlsl) found in {tmp_path / 'empty'}" in err


def test_add_noqa_then_lint_exits_0_on_the_nvidia_library(tmp_path):
    lib = tmp_path / "nvidia"
    shutil.copytree(NVIDIA, lib)
    # -I the library: its headers include "include\\Quad.fxh" from the library's root, as FX Composer does
    rc, out, err = run_cli("lint", "--add-noqa", "-I", lib, lib)
    assert rc == 0, out[-2000:]
    added = int(err.split("Added ")[1].split()[0])
    assert added > 1000
    rc, out, _ = run_cli("lint", "-I", lib, lib)
    assert rc == 0 and "All checks passed!" in out
    changed = [f for f in NVIDIA.glob("*.fx") if (lib / f.name).read_text(errors="replace")
               != f.read_text(errors="replace")]
    assert changed
    # only comments were added: each changed line is the old line and a `// noqa: CODES`
    old, new = (NVIDIA / changed[0].name).read_text(errors="replace"), (lib / changed[0].name).read_text(
        errors="replace")
    for a, b in zip(old.splitlines(), new.splitlines()):
        assert a == b or (b.startswith(a.rstrip()) and "// noqa: " in b[len(a.rstrip()):])
    # a new finding still fails
    (lib / "new.fx").write_text((SAMPLES / "part1_naming.fx").read_text())
    assert run_cli("lint", "-I", lib, lib)[0] == 1


def test_add_noqa_merges_into_an_existing_noqa_and_errors_keep_their_findings(tmp_path):
    from fxtool.lint import engine
    src = ("float4x4 wvp : WORLDVIEWPROJECTION; float4 unused_color; // noqa: C001\n"
           "float4 vs_main(float4 pos : POSITION) : POSITION { return mul(pos, wvp) * gain; }\n"
           "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }\n")
    f = tmp_path / "e.fx"
    f.write_text(src)
    rc, out, err = run_cli("lint", "--add-noqa", f)
    text = f.read_text().splitlines()
    assert text[0] == "float4x4 wvp : WORLDVIEWPROJECTION; float4 unused_color; // noqa: C001, N002"
    assert text[1].endswith("  // noqa: N001")
    assert rc == 1 and "error[E0200]: undeclared identifier 'gain'" in out and "warning[" not in out
    assert engine.add_noqa("#define A(x) x \\\n  + wvp\n", "m.fx", [])[1] == 0


# ---------------------------------------------------------------------------- --watch
def test_watch_lints_again_when_an_include_changes(tmp_path):
    (tmp_path / "inc.fxh").write_text("float4x4 object_to_clip : WORLDVIEWPROJECTION;\n")
    (tmp_path / "main.fx").write_text(
        '#include "inc.fxh"\n'
        "float4 vs_main(float4 pos_object : POSITION) : POSITION { return mul(pos_object, object_to_clip); }\n"
        "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }\n")
    p = subprocess.Popen([sys.executable, "-m", "fxtool", "lint", "--watch", "--output-format", "concise",
                          str(tmp_path / "main.fx")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=ENV,
                         text=True)
    try:
        lines = []

        def read(stream):
            for line in stream:
                lines.append(line)
        for s in (p.stdout, p.stderr):
            threading.Thread(target=read, args=(s,), daemon=True).start()

        def wait_for(text, n=1):
            deadline = time.monotonic() + 60
            while sum(text in line for line in lines) < n:
                assert time.monotonic() < deadline and p.poll() is None, lines
                time.sleep(0.1)
        wait_for("Watching 2 files")
        assert not any("[N002]" in line for line in lines)
        time.sleep(0.1)
        assert not any("error[" in line for line in lines)
        (tmp_path / "inc.fxh").write_text("float4x4 wvp : WORLDVIEWPROJECTION;\n")  # object_to_clip is gone
        wait_for("Watching 2 files", 2)
        assert any("Changed: " in line and "inc.fxh" in line for line in lines)
        assert any("main.fx:2:" in line and "error[E0200]: undeclared identifier 'object_to_clip'" in line
                   for line in lines), lines
    finally:
        p.send_signal(signal.SIGINT)
        rc = p.wait(30)
    assert rc == 130



def test_watch_relints_an_edited_body_alone_and_finds_what_a_cold_lint_finds(tmp_path, monkeypatch):
    """--watch keeps each file's parses and lowerings (cli/lint.py _WATCH_PIECES): after an edit inside one function
    only that body is lowered again, and the findings are those of a lint that starts from nothing."""
    import fxtool.cli.lint as cli_lint
    for f in SAMPLES.glob("*.fx*"):
        (tmp_path / f.name).write_text(f.read_text())
    path = tmp_path / "blinn_phong.fx"
    argv = ("lint", "--output-format", "json", "-j", "1", str(path))
    monkeypatch.setattr(cli_lint, "_WATCH_PIECES", {})
    first = run_cli(*argv)
    lines = path.read_text().split("\n")
    k = max(i for i, s in enumerate(lines) if s.strip().startswith("return"))
    path.write_text("\n".join(lines[:k] + ["float unused_here = 1.0; " + lines[k]] + lines[k + 1:]))
    again = run_cli(*argv)
    (pieces,) = cli_lint._WATCH_PIECES.values()
    assert pieces.lowerings[0].lowered == 1
    monkeypatch.setattr(cli_lint, "_WATCH_PIECES", None)
    cold = run_cli(*argv)
    assert again == cold and again != first and "unused_here" in again[1]


# ---------------------------------------------------------------------------- progress
def test_lint_of_many_files_shows_progress_on_a_terminal_and_none_in_a_pipe(tmp_path):
    for i in range(12):
        shutil.copy(SAMPLES / "blinn_phong.fx", tmp_path / f"e{i}.fx")
    rc, out, shown = on_terminal(["lint", "-j", "1", tmp_path])
    assert "12/12" in shown and ("files/s" in shown or "s each" in shown), shown
    assert "1/12" in shown and "left" in shown
    assert "Found" in out or "All checks passed!" in out
    r = in_pipe(["lint", "-j", "1", tmp_path])
    assert "\r" not in r.stderr and "/12" not in r.stderr
    rc, out, shown = on_terminal(["lint", "--quiet", "-j", "1", tmp_path])
    assert "/12" not in shown


def test_a_single_large_file_shows_its_phases_after_a_second(tmp_path):
    big = tmp_path / "big.fx"
    # 12,000 functions: about 3.5 s of lint on the development machine, well past the second after which the
    # phase shows (2,500 took 1.2 s before the rules got faster and then finished inside the second)
    body = "".join(f"float4 f{i}(float4 v_world) {{ float4 t = v_world * {i}.0; return t + sin(t); }}\n"
                   for i in range(12000))
    big.write_text(body + "float4 ps_main(float4 c : COLOR0) : COLOR { return f1(c); }\n"
                   "technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }\n")
    rc, out, shown = on_terminal(["lint", big])
    assert f"{big}: " in shown and any(p in shown for p in ("parsing", "lowering", "preprocessing", "rule ")), shown
    r = in_pipe(["lint", big])
    assert "parsing" not in r.stderr and "lowering" not in r.stderr


def test_phase_of_names_the_innermost_fxtool_module():
    from fxtool.bench.report import Progress, phase_of
    assert phase_of(sys._getframe()) is None
    stream = io.StringIO()
    stream.isatty = lambda: True
    prog = Progress(None, stream)
    assert prog.enabled
    with prog.watch("x.fx", delay=0.05) as w:
        from fxtool.front.parser import get_parser
        deadline = time.monotonic() + 5
        while not w.shown and time.monotonic() < deadline:
            get_parser()  # the main thread busy in fxtool.front.parser
    assert w.shown and "x.fx: " in stream.getvalue()


def test_stress_shows_progress_on_a_terminal_and_none_in_a_pipe():
    argv = ["stress", SAMPLES / "oren_nayar.fx", "--entry", "ps_main", "--budget", "64"]
    rc, out, shown = on_terminal(argv)
    assert "adversarial" in shown and "[#" in shown, shown
    r = in_pipe(argv)
    assert "adversarial" not in r.stderr and "\r" not in r.stderr


def test_progress_line_counts_rate_and_time_left():
    from fxtool.bench.report import Progress
    stream = io.StringIO()
    prog = Progress(True, stream, unit="files")
    t = iter([0.0, 2.0, 3.0, 4.0])
    prog._clock = lambda: next(t)
    prog(0, 4, "a")
    prog(1, 4, "b")  # 1 file in 2 s: 3 left at 2 s each
    assert "1/4 2.0 s each, 6s left b" in stream.getvalue()
    prog(2, 4, "c")
    prog(4, 4, "d")
    assert stream.getvalue().endswith("4/4 1.0 files/s d\x1b[K\n")
    quiet = io.StringIO()
    Progress(None, quiet)(1, 2, "x")  # not a terminal: nothing
    assert quiet.getvalue() == ""



def test_bench_and_scene_show_progress_on_a_terminal_and_none_in_a_pipe(tmp_path):
    argv = ["bench", SAMPLES / "brdf" / "bench.toml", "--samples", "300", "--runs", "2"]
    rc, out, shown = on_terminal(argv)
    assert rc == 0 and "timing run" in shown and ("steps/s" in shown or "s each" in shown), shown
    r = in_pipe(argv)
    assert r.returncode == 0 and "timing run" not in r.stderr and "\r" not in r.stderr
    for i in range(4):
        shutil.copy(SAMPLES / "blinn_phong.fx", tmp_path / f"e{i}.fx")
    (tmp_path / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\npath = "*.fx"\n')
    argv = ["scene", "build", tmp_path / "scene.toml", "-j", "1", "--cache", tmp_path / "cache"]
    rc, out, shown = on_terminal(argv)
    assert rc == 0 and "e0.fx" in shown and "/" in shown, shown
    shutil.rmtree(tmp_path / "cache")
    shutil.rmtree(tmp_path / "build")
    r = in_pipe(argv)
    assert r.returncode == 0 and "\r" not in r.stderr, r.stderr
