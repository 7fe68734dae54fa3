"""Encodings as fxc reads them: UTF-8 with or without a BOM, else Windows-1252 with W0006 at the first byte that is
not UTF-8 (positions exact), `--encoding` and the lint configuration's `encoding`, a NUL byte always E0005."""
import io
import json
from contextlib import redirect_stderr, redirect_stdout

import pytest

import fxtool
from fxtool.cli import main
from fxtool.diagnostics import FxError
from fxtool.source import decode_source
from helpers import REPO

NVIDIA = REPO / "tests" / "corpus" / "nvidia"
# A comment with a Windows-1252 multiplication sign, then errors whose columns must stay exact: a UTF-8 pair before
# the undeclared name is two Windows-1252 characters, and the lexer meets 'é'.
CP1252 = b"// 3\xd73 matrix\n/* \xc3\xa9 */ float b = c;\nfloat4 f() : COLOR { return \xe9t\xe9; }\n"


def cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = main([str(a) for a in argv])
    return rc, out.getvalue(), err.getvalue()


def test_utf8_with_and_without_a_bom():
    for data in (b"float a; // \xc3\xa9\n", b"\xef\xbb\xbffloat a; // \xc3\xa9\n"):
        warnings = []
        assert decode_source(data, "a.fx", warnings=warnings) == "float a; // \u00e9\n" and warnings == []


def test_windows_1252_with_w0006_at_the_first_byte_that_is_not_utf8():
    warnings = []
    text = decode_source(b"float a;\n// caf\xc3\xa9 ok, then \x93quoted\x94\n", "a.fx", warnings=warnings)
    # read as Windows-1252 throughout: the UTF-8 pair before is two characters, the quotes are curly
    assert text == "float a;\n// caf\u00c3\u00a9 ok, then \u201cquoted\u201d\n"
    (w,) = warnings
    assert (w.code, w.severity, w.span.file, w.span.line, w.span.col) == ("W0006", "warning", "a.fx", 2, 19)
    assert "0x93" in w.message


def test_the_five_undefined_bytes_are_the_code_points_of_the_same_value():
    text = decode_source(b"// \x81\x8d\x8f\x90\x9d \x80\n", "a.fx", encoding="cp1252")
    assert text == "// \x81\x8d\x8f\x90\x9d \u20ac\n"


def test_positions_stay_exact_after_a_windows_1252_byte(tmp_path):
    p = tmp_path / "e.fx"
    p.write_bytes(CP1252)
    with pytest.raises(FxError) as err:
        fxtool.load(p)
    assert [(d.code, d.span.line, d.span.col) for d in err.value.diagnostics] == [("E0002", 3, 29)]
    p.write_bytes(CP1252.split(b"\nfloat4")[0] + b"\n")
    with pytest.raises(FxError) as err:
        fxtool.load(p)
    assert [(d.code, d.span.line, d.span.col) for d in err.value.diagnostics] == [("E0200", 2, 20)]
    rc, _, text = cli("reflect", p)  # the caret under 'c' in the line as decoded
    assert text.splitlines()[1:3] == ["    2 | /* \u00c3\u00a9 */ float b = c;", " " * 27 + "^"]


def test_encoding_option_on_the_commands(tmp_path):
    p = tmp_path / "e.fx"
    p.write_bytes(b"// 3\xd73\nfloat4 f() : COLOR { return 1; }\ntechnique t { pass p { PixelShader = compile "
                  b"ps_2_0 f(); } }\n")
    rc, out, err = cli("reflect", p)
    assert rc == 0 and f"{p}:1:5: warning[W0006]" in err
    rc, out, err = cli("reflect", "--encoding", "cp1252", p)
    assert rc == 0 and err == ""
    rc, out, err = cli("reflect", "--encoding", "utf-8", p)
    assert rc == 2 and f"{p}:1:5: error[E0004]" in err
    for command in (["glsl", "-o", tmp_path / "out"], ["numpy", "--entry", "f"], ["lint"]):
        rc, _, err = cli(*command, "--encoding", "utf-8", p)
        assert rc == 2 and "E0004" in err + _, command
        rc, _, err = cli(*command, p)
        assert rc in (0, 1) and "E0004" not in err + _, command


def test_an_include_in_windows_1252_warns_at_its_byte(tmp_path):
    (tmp_path / "inc.fxh").write_bytes(b"float a;\n  // \xb0C\n")
    p = tmp_path / "e.fx"
    p.write_text('#include "inc.fxh"\nfloat b;\n')
    effect = fxtool.load(p)
    (w,) = effect.warnings
    assert (w.code, w.span.file, w.span.line, w.span.col) == ("W0006", str(tmp_path / "inc.fxh"), 2, 6)
    assert fxtool.load(p, encoding="cp1252").warnings == []
    with pytest.raises(FxError) as err:
        fxtool.load(p, encoding="utf-8")
    assert [(d.code, d.span.line, d.span.col) for d in err.value.diagnostics] == [("E0004", 2, 6)]


def test_a_nul_byte_in_an_include_is_e0005_with_the_chain(tmp_path):
    (tmp_path / "inc.fxh").write_bytes(b"float a;\nfl\x00oat b;\n")
    p = tmp_path / "e.fx"
    p.write_text('float m;\n#include "inc.fxh"\n')
    with pytest.raises(FxError) as err:
        fxtool.load(p)
    (d,) = err.value.diagnostics
    assert (d.code, d.span.file, d.span.line, d.span.col) == ("E0005", str(tmp_path / "inc.fxh"), 2, 3)
    assert [text for _, text in d.notes] == [f"included from {p}:2"]


def test_lint_of_a_tree_with_a_windows_1252_file_is_not_exit_2(tmp_path):
    (tmp_path / "a.fx").write_text("float4 f() : COLOR { return 1; }\n")
    (tmp_path / "b.fx").write_bytes(b"// \xe9t\xe9\nfloat4 g() : COLOR { return 1; }\n")
    rc, out, err = cli("lint", "--output-format", "json", tmp_path)
    assert rc in (0, 1) and "E0004" not in out, out + err
    # the configuration's encoding, and the command line's over it
    (tmp_path / "fxtool.toml").write_text('[lint]\nencoding = "utf-8"\n')
    rc, out, _ = cli("lint", "--output-format", "json", tmp_path)
    assert rc == 2 and [d["code"] for d in json.loads(out) if d["filename"].endswith("b.fx")] == ["E0004"]
    rc, out, _ = cli("lint", "--output-format", "json", "--encoding", "cp1252", tmp_path)
    assert rc in (0, 1) and "E0004" not in out
    (tmp_path / "fxtool.toml").write_text('[lint]\nencoding = "latin-9"\n')
    rc, out, err = cli("lint", tmp_path)
    assert rc == 2 and "E0301" in out + err


def test_nvidia_header_in_windows_1252():
    # Nightfall.fx includes include/nvMatrix.fxh, which includes <include\\nvInverse.fxh> (from the root effect's
    # folder), whose comment has a Windows-1252 multiplication sign
    effect = fxtool.load(NVIDIA / "Nightfall.fx")
    ws = [(w.code, w.span.file, w.span.line, w.span.col) for w in effect.warnings if w.code == "W0006"]
    assert ws == [("W0006", str(NVIDIA / "include" / "nvInverse.fxh"), 121, 27)]


@pytest.mark.parametrize("command", ["lint", "reflect", "glsl", "numpy", "render", "bench", "stress"])
def test_every_command_that_reads_effects_takes_encoding(command):
    import argparse
    import importlib
    p = argparse.ArgumentParser()
    importlib.import_module(f"fxtool.cli.{command}").add_arguments(p)
    (action,) = [a for a in p._actions if "--encoding" in a.option_strings]
    assert tuple(action.choices) == ("auto", "utf-8", "cp1252")
    assert action.default == (None if command == "lint" else "auto")  # lint: the configuration's, else auto
