"""`fxtool lint` on files with errors: errors are findings (exit 1), a syntax error costs only its top-level
declaration, an undeclared name silences only what depends on it, and every rule runs on the rest."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import fxtool
from fxtool.lint import engine
from fxtool.lint.config import Config
from helpers import REPO
from test_lint import rel, run_cli

FIXTURE = Path(__file__).resolve().parent / "fixtures" / "recovery" / "errors.fx"
SAMPLES = REPO / "samples"


def expected_markers(path: Path) -> list:
    """(line, code) pairs written by hand as `// expect: CODE` (E codes have four digits)."""
    out = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        if "// expect:" in line:
            out.extend((i, c) for c in re.findall(r"[A-Z]\d{3,4}", line.split("// expect:")[1]))
    return sorted(out)


def lint_src(src: str, name: str = "edit.fx", select=()):
    return engine.lint_text(src, name, Config(), engine.Options(select=list(select)))


def test_undeclared_name_and_syntax_error_list_both_and_every_other_finding():
    res = engine.lint_file(rel(FIXTURE), Config(), engine.Options())
    assert not res.failed
    assert sorted((d.span.line, d.code) for d in res.diagnostics) == expected_markers(FIXTURE)
    errors = [d for d in res.diagnostics if d.code.startswith("E")]
    assert [(d.code, d.severity) for d in errors] == [("E0200", "error"), ("E0001", "error")]
    rc, out, _ = run_cli("lint", "--output-format", "concise", rel(FIXTURE), cwd=REPO)
    assert rc == 1 and out.count("\n") == len(expected_markers(FIXTURE))
    # the library still refuses the file
    with pytest.raises(fxtool.FxError) as e:
        fxtool.load(str(FIXTURE))
    assert e.value.diagnostics[0].code == "E0001"


def test_editor_mode_gives_all_of_them():
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-m", "fxtool", "lint", "-", "--stdin-filename", "buf.fx",
                        "--output-format", "concise"], input=FIXTURE.read_bytes(), capture_output=True, env=env,
                       timeout=60)
    lines = r.stdout.decode().splitlines()
    assert r.returncode == 1, r.stderr
    assert sorted((int(x.split(":")[1]), x.split()[1]) for x in lines) == expected_markers(FIXTURE)


def test_syntax_error_costs_only_its_declaration_on_a_real_effect():
    """Break one function of the seed's Oren-Nayar rewrite: the other functions' findings stay exactly."""
    path = SAMPLES / "oren_nayar.fx"
    text = path.read_text()
    base = lint_src(text, str(path))
    lines = text.splitlines()
    start = next(i for i, s in enumerate(lines) if s.startswith("float4 ps_main"))
    end = next(i for i in range(start, len(lines)) if lines[i].startswith("}"))
    broken_line = next(i for i in range(start, end) if lines[i].rstrip().endswith(";"))
    lines[broken_line] = lines[broken_line].rstrip()[:-1]  # drop a ';'
    res = lint_src("\n".join(lines) + "\n", str(path))
    errors = [d for d in res.diagnostics if d.code.startswith("E")]
    assert [d.code for d in errors] == ["E0001"] and start < errors[0].span.line <= end + 1
    outside = lambda ds: [(d.span.line, d.code, d.message) for d in ds  # noqa: E731
                          if not d.code.startswith("E") and not start < d.span.line <= end + 1]
    assert outside(res.diagnostics) == outside(base.diagnostics) and base.diagnostics


STRAY_BRACE = """float4x4 object_to_clip : WORLDVIEWPROJECTION;
float gain;
float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   float4 p = mul(pos_object, object_to_clip); }
   float scaled = gain * 2;
   return p * scaled;
}
float4 ps_main() : COLOR0 { return float4(1, 1, 1, 1) / 0; }
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }
"""


def test_a_stray_brace_does_not_turn_the_rest_of_the_body_into_globals():
    res = lint_src(STRAY_BRACE)
    got = [(d.span.line, d.code) for d in res.diagnostics]
    # the lost vs_main: no C001 for 'gain', no C012 'scaled' shadowing a phantom global, no E0210 on the
    # pass that binds it; ps_main (after the lost text) is linted as usual
    assert got == [(7, "E0001"), (9, "H002")], res.diagnostics


MISSING_BRACE = """struct vs_out { float4 pos_clip : POSITION; };
float4 helper(float4 v)
{
   if (v.x > 0) {
      return v;
   return -v;
}
vs_out vs_main(float4 pos_object : POSITION)
{
   vs_out output;
   output.pos_clip = helper(pos_object);
   output.pos_clip.w = output.pos_clip.w / 0;
   return output;
}
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }
"""


def test_a_missing_brace_costs_one_function_and_its_uses_are_not_undeclared():
    res = lint_src(MISSING_BRACE)
    assert [(d.span.line, d.code, d.message) for d in res.diagnostics] == [
        (3, "E0001", "syntax error: this '{' is not closed before the next declaration"),
        (12, "H002", "division by '0' whose range [0, 0] contains 0")], res.diagnostics


def test_a_lost_struct_silences_its_uses():
    src = ("struct s { float4 p : POSITION }\n"
           "float4 f(s v) : POSITION { return v.pos_clip * undeclared_gain; }\n")
    res = lint_src(src)
    assert [(d.span.line, d.code) for d in res.diagnostics] == [(1, "E0001"), (2, "E0200")], res.diagnostics


def test_fixes_apply_to_a_file_with_errors(tmp_path):
    p = tmp_path / "edit.fx"
    p.write_text("float4x4 wvp : WORLDVIEWPROJECTION;\n"
                 "float4 vs_main(float4 pos_object : POSITION) : POSITION { return mul(pos_object, wvp) * gain; }\n"
                 "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }\n")
    rc, out, _ = run_cli("lint", "--fix", "--unsafe-fixes", "--output-format", "concise", str(p))
    assert rc == 1 and "mul(pos_object, object_to_clip) * gain" in p.read_text()
    assert "E0200 undeclared identifier 'gain'" in out and "N002" not in out


def test_preprocessor_errors_are_findings_and_unreadable_files_exit_2(tmp_path):
    (tmp_path / "inc.fx").write_text('#include "missing.fxh"\nfloat x;\n')
    rc, out, _ = run_cli("lint", "--output-format", "concise", str(tmp_path / "inc.fx"))
    assert rc == 1 and " E01" in out
    (tmp_path / "bad.fx").write_bytes(b"float x\xff;")
    rc, out, _ = run_cli("lint", "--output-format", "concise", "--encoding", "utf-8", str(tmp_path / "bad.fx"))
    assert rc == 2 and "E0004" in out
    (tmp_path / "bin.fx").write_bytes(b"float x\x00;")
    rc, out, _ = run_cli("lint", "--output-format", "concise", str(tmp_path / "bin.fx"))
    assert rc == 2 and "E0005" in out
