"""Tests for fxtool.front.preprocess: directives, includes, diagnostics and the position mapping."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from fxtool.diagnostics import FxError, Span
from fxtool.front.preprocess import Preprocessed, preprocess
from helpers import REPO
from synth import macro_heavy_source

SRC = str(REPO / "src")


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def find(pre: Preprocessed, needle: str, nth: int = 0) -> tuple[int, int]:
    """1-based (line, col) of the nth occurrence of needle in the preprocessed text."""
    hits = [(i, line.index(needle)) for i, line in enumerate(pre.text.split("\n"), 1) if needle in line]
    line, idx = hits[nth]
    return line, idx + 1


def span_of(pre: Preprocessed, needle: str, nth: int = 0) -> Span:
    line, col = find(pre, needle, nth)
    return pre.span(line, col, line, col + len(needle))


def diag(source: str, filename: str = "main.fx", **kw):
    with pytest.raises(FxError) as info:
        preprocess(source, filename, **kw)
    return info.value.diagnostics


def code_lines(pre: Preprocessed) -> list[str]:
    return [ln for ln in pre.text.split("\n") if ln.strip()]


# -- fast path ----------------------------------------------------------------------------------------

def test_fast_path_returns_text_unchanged_with_identity_mapping():
    src = "float4 color; // no directives\n  float x = 1; /* # not at line start */\n"
    pre = preprocess(src, "a.fx")
    assert pre.text == src
    assert pre.files == {"a.fx": src}
    assert pre.pragmas == []
    assert pre.locate(2, 9) == ("a.fx", 2, 9)
    assert pre.span(1, 8, 1, 13) == Span("a.fx", 1, 8, 1, 13)


def _modules_after(code: str) -> str:
    prog = f"import sys\nfrom fxtool.front.preprocess import preprocess\n{code}\nprint('pcpp' in sys.modules)"
    env = dict(os.environ, PYTHONPATH=SRC)
    return subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True, env=env,
                          check=True).stdout.strip()


def test_fast_path_does_not_import_pcpp():
    assert _modules_after("preprocess('float4 x;\\n  // #comment\\n', 'a.fx')") == "False"
    # ... and the check can fail: a directive (or a caller define) does import it
    assert _modules_after("preprocess('#define A 1\\nfloat x = A;\\n', 'a.fx')") == "True"
    assert _modules_after("preprocess('float x = A;\\n', 'a.fx', {'A': '2'})") == "True"


def test_fast_path_still_reports_unterminated_comment():
    (d,) = diag("float a;\n  /* never closed\nfloat b;\n", "f.fx")
    assert (d.code, d.message, d.span) == ("E0104", "unterminated /* comment", Span("f.fx", 2, 3, 2, 5))


# -- macros and conditionals --------------------------------------------------------------------------

def test_define_undef_and_conditionals():
    src = """#define A 2
#define TWICE(x) ((x) * 2)
#if A * 3 == 6 && defined(TWICE)
float yes = TWICE(A);
#elif 1
float no1;
#else
float no2;
#endif
#undef A
#ifdef A
float no3;
#endif
#ifndef A
float after_undef = A;
#endif
#if defined A || (1 << 4) != 16
float no4;
#elif !defined(NOPE)
float elif_taken;
#endif
"""
    pre = preprocess(src, "m.fx")
    assert code_lines(pre) == ["float yes = ((2) * 2);", "float after_undef = A;", "float elif_taken;"]


def test_caller_defines():
    src = "#ifdef USE_FOG\nfloat fog = FOG_DENSITY;\n#endif\n#if QUALITY > 1\nfloat hq = SCALE(3);\n#endif\n"
    pre = preprocess(src, "m.fx", {"USE_FOG": "", "FOG_DENSITY": "0.25", "QUALITY": "2", "SCALE(v)": "v*2"})
    assert code_lines(pre) == ["float fog = 0.25;", "float hq = 3*2;"]
    assert code_lines(preprocess(src, "m.fx", {"USE_FOG": "1"})) == ["float fog = FOG_DENSITY;"]
    # defines alone (no '#' line) take the slow path too
    assert preprocess("float q = Q;\n", "m.fx", {"Q": "7"}).text == "float q = 7;\n"


def test_invalid_caller_define_is_a_diagnostic():
    (d,) = diag("float a;\n", defines={"1BAD": "x"})
    assert d.code == "E0100" and "1BAD" in d.message and d.span.file == "<command line>"


# -- columns and the line table ------------------------------------------------------------------------

def test_columns_of_unexpanded_tokens_are_preserved():
    src = "#define K 1\n\tfloat   spaced   =  K ;\nstatic const float3  up_world = float3(0, 1, 0);\n"
    pre = preprocess(src, "m.fx")
    lines = pre.text.split("\n")
    assert lines[2] == src.split("\n")[2]  # untouched line comes out byte for byte
    assert lines[1] == " float   spaced   =  1 ;"  # the tab became one space: same column count
    assert pre.locate(*find(pre, "spaced")) == ("m.fx", 2, 10)
    assert pre.locate(*find(pre, "up_world")) == ("m.fx", 3, 22)
    assert not any(ln.lstrip().startswith("#") for ln in lines)


def test_span_of_token_after_include(tmp_path):
    write(tmp_path / "inc" / "common.fxh", "// shared\nfloat4x4 object_to_clip : WORLDVIEWPROJECTION;\n")
    main = tmp_path / "main.fx"
    src = '// main\n#include "inc/common.fxh"\n\n  float4 color_world;\n'
    pre = preprocess(src, str(main))
    shown = os.path.join(str(tmp_path), "inc", "common.fxh")
    assert span_of(pre, "object_to_clip") == Span(shown, 2, 10, 2, 24)
    assert span_of(pre, "color_world") == Span(str(main), 4, 10, 4, 21)
    assert pre.locate(*find(pre, "WORLDVIEWPROJECTION")) == (shown, 2, 27)
    assert set(pre.files) == {str(main), shown}
    assert pre.files[shown].startswith("// shared")


def test_span_after_multiline_define_and_multiline_macro_use():
    src = (
        "#define MUL(a, b) \\\n"          # 1
        "    ((a) * \\\n"                  # 2
        "     (b))\n"                      # 3
        "float4 f(float4 p_object) {\n"    # 4
        "    float4 r = MUL(p_object,\n"  # 5
        "                   2.0) + p_object;\n"  # 6
        "    return r;\n"                  # 7
        "}\n"
    )
    pre = preprocess(src, "m.fx")
    assert span_of(pre, "float4 f") == Span("m.fx", 4, 1, 4, 9)
    # every token of the expansion maps to the macro use site (MUL at 5:16); a span over it covers 'MUL'
    assert pre.locate(*find(pre, "((p_object)")) == ("m.fx", 5, 16)
    assert pre.locate(*find(pre, "2.0")) == ("m.fx", 5, 16)
    assert span_of(pre, "((p_object) * (2.0))") == Span("m.fx", 5, 16, 5, 19)
    # tokens after the multi-line use keep their own line and column
    assert span_of(pre, "+ p_object") == Span("m.fx", 6, 25, 6, 35)
    assert span_of(pre, "return") == Span("m.fx", 7, 5, 7, 11)


def test_nested_macro_maps_to_outermost_use_site():
    src = "#define INNER 3\n#define OUTER(x) (x + INNER)\nfloat y =    OUTER(1);\n"
    pre = preprocess(src, "m.fx")
    assert pre.text.split("\n")[2] == "float y =    (1 + 3);"
    assert pre.locate(*find(pre, "3)")) == ("m.fx", 3, 14)
    assert pre.locate(*find(pre, ";")) == ("m.fx", 3, 22)


def test_locate_past_the_end_and_blank_lines():
    pre = preprocess("#define X 1\nfloat a = X;\n\n\nfloat b;\n", "m.fx")
    n = len(pre.text.split("\n"))
    assert pre.locate(3, 1) == ("m.fx", 3, 1)
    assert pre.locate(n + 2, 4)[0] == "m.fx"


def test_line_directive_is_honoured():
    src = 'float a;\n#line 100 "gen/effect.fx"\nfloat b;\nfloat c;\n#line 7\nfloat d;\n'
    pre = preprocess(src, "m.fx")
    assert pre.locate(*find(pre, "a;")) == ("m.fx", 1, 7)
    assert pre.locate(*find(pre, "b;")) == ("gen/effect.fx", 100, 7)
    assert pre.locate(*find(pre, "c;")) == ("gen/effect.fx", 101, 7)
    assert pre.locate(*find(pre, "d;")) == ("gen/effect.fx", 7, 7)
    (d,) = diag('#line 50 "x.fx"\n\n#error here\n')
    assert (d.code, d.span.file, d.span.line) == ("E0101", "x.fx", 51)


def test_malformed_line_directive():
    (d,) = diag("#line abc\n")
    assert d.code == "E0100" and "#line" in d.message and d.span.line == 1


# -- comments ----------------------------------------------------------------------------------------

def test_comments_survive_in_text_but_not_inside_directives():
    src = ("#define SCALE 2.0 // scale factor\n#define OFS /* c */ 1\nfloat x = SCALE * OFS; // keep me\n"
           "/* multi\n   line */ float y;\n")
    pre = preprocess(src, "m.fx")
    assert code_lines(pre) == ["float x = 2.0 * 1; // keep me", "/* multi", "   line */ float y;"]
    assert pre.locate(*find(pre, "float y")) == ("m.fx", 5, 12)


def test_comment_inside_macro_arguments_cannot_swallow_code():
    src = "#define ADD(a, b) ((a) + (b))\nfloat z = ADD(1, // one\n              2); float w;\n"
    pre = preprocess(src, "m.fx")
    assert "((1)+(2))" in "".join(pre.text.split()) and "//" not in pre.text
    assert pre.locate(*find(pre, "float w")) == ("m.fx", 3, 19)


def test_unterminated_comment_in_slow_path_and_in_include(tmp_path):
    (d,) = diag("#define A\nfloat a; /* open\n", "m.fx")
    assert (d.code, d.span) == ("E0104", Span("m.fx", 2, 10, 2, 12))
    write(tmp_path / "bad.fxh", "float ok;\n\n   /* not closed\n")
    (d,) = diag('#include "bad.fxh"\n', str(tmp_path / "m.fx"))
    assert (d.code, d.span.file, d.span.line, d.span.col) == ("E0104", str(tmp_path / "bad.fxh"), 3, 4)


def test_comment_opener_inside_string_is_not_a_comment():
    pre = preprocess('#define A 1\nstring s = "a/*b"; float c = A;\n', "m.fx")
    assert 'string s = "a/*b"; float c = 1;' in pre.text


def test_trigraphs_are_not_replaced():
    pre = preprocess('#define A 1\nstring s = "what??!"; // ??=\nfloat b = A;\n', "m.fx")
    assert 'string s = "what??!"; // ??=' in pre.text
    assert pre.locate(*find(pre, "float b")) == ("m.fx", 3, 1)


# -- pragmas -----------------------------------------------------------------------------------------

def test_pragmas_are_collected_and_removed(tmp_path):
    write(tmp_path / "p.fxh", "#pragma once\n  #pragma warning(disable : 3571)\nfloat inc;\n")
    src = '#pragma pack_matrix(row_major)\n#include "p.fxh"\nfloat4x4 m;\n#pragma pack_matrix( column_major ) // c\n'
    main = str(tmp_path / "m.fx")
    pre = preprocess(src, main)
    assert pre.pragmas == [
        (Span(main, 1, 1, 1, 31), "pack_matrix(row_major)"),
        (Span(str(tmp_path / "p.fxh"), 2, 3, 2, 34), "warning(disable : 3571)"),
        (Span(main, 4, 1, 4, 36), "pack_matrix( column_major )"),
    ]
    assert "pragma" not in pre.text and "#" not in pre.text
    assert code_lines(pre) == ["float inc;", "float4x4 m;"]


# -- includes ----------------------------------------------------------------------------------------

def test_missing_include_diagnostic(tmp_path):
    main = str(tmp_path / "m.fx")
    (d,) = diag('float a;\n\n   #include "lights.fxh"\n', main)
    assert (d.code, d.message) == ("E0102", f"cannot find include file 'lights.fxh'; searched {tmp_path}")
    assert (d.span.file, d.span.line, d.span.col) == (main, 3, 4)
    assert d.notes == []  # the root effect includes it: no chain


def test_missing_include_inside_included_file(tmp_path):
    write(tmp_path / "inc" / "a.fxh", 'float a;\n#include "b.fxh"\n')
    write(tmp_path / "inc" / "b.fxh", 'float b;\n\n#include <gone.fxh>\n')
    lib = str(tmp_path / "lib")
    os.mkdir(lib)
    main = str(tmp_path / "m.fx")
    (d,) = diag('float m;\n#include "inc/a.fxh"\n', main, include_dirs=[lib])
    # <x>: the -I folders, then the root effect's folder; the chain of includes as notes, innermost first
    assert (d.code, d.message) == ("E0102", f"cannot find include file 'gone.fxh'; searched {lib}, {tmp_path}")
    b, a = str(tmp_path / "inc" / "b.fxh"), str(tmp_path / "inc" / "a.fxh")
    assert (d.span.file, d.span.line, d.span.col) == (b, 3, 1)
    assert [(n.file, n.line, text) for n, text in d.notes] == [(a, 2, f"included from {a}:2"),
                                                               (main, 2, f"included from {main}:2")]
    (d,) = diag('#include "inc/a.fxh"\n', main)
    assert d.message == f"cannot find include file 'gone.fxh'; searched {tmp_path}"


def test_quoted_include_falls_back_to_the_root_effects_folder(tmp_path):
    # NVIDIA's headers in include/ write `#include "include\\Quad.fxh"` and `<include\\Quad.fxh>`, meant from the
    # folder of the effect that includes them (as D3DX and FX Composer resolve them)
    write(tmp_path / "include" / "Quad.fxh", "float quad;\n")
    write(tmp_path / "include" / "blur.fxh", '#include <include\\Quad.fxh>\n#include "include\\Quad.fxh"\n'
          "float blur;\n")
    main = str(tmp_path / "m.fx")
    pre = preprocess('#include "include\\blur.fxh"\nfloat m;\n', main)
    assert code_lines(pre) == ["float quad;", "float quad;", "float blur;", "float m;"]
    assert pre.locate(*find(pre, "quad"))[0] == os.path.join(tmp_path, "include", "Quad.fxh")
    # "x" from the including file's folder first: include/Quad.fxh names include/include/Quad.fxh there (absent)
    write(tmp_path / "include" / "include" / "Quad.fxh", "float nested_quad;\n")
    pre = preprocess('#include "include\\blur.fxh"\n', main)
    assert code_lines(pre) == ["float quad;", "float nested_quad;", "float blur;"]


def test_parent_folders_and_absolute_paths_are_allowed(tmp_path):
    common = write(tmp_path / "common" / "x.fxh", "float common_x;\n")
    main = str(tmp_path / "proj" / "fx" / "m.fx")
    for spelling in ('"../../common/x.fxh"', "<..\\..\\common\\x.fxh>", f'"{common}"',
                     '"sub/../../../common/x.fxh"'):
        pre = preprocess(f"float a;\n#include {spelling}\n", main)
        assert code_lines(pre) == ["float a;", "float common_x;"], spelling
        assert os.path.normpath(pre.locate(*find(pre, "common_x"))[0]) == str(common), spelling
    (d,) = diag('#include "/no/such/folder/x.fxh"\n', main)
    assert (d.code, d.message) == ("E0102", "cannot find include file '/no/such/folder/x.fxh'")


def test_missing_include_folder_is_a_warning(tmp_path):
    gone = str(tmp_path / "gone")
    write(tmp_path / "lib" / "x.fxh", "float x;\n")
    for source in ('#include "x.fxh"\n', "float y;\n"):  # pcpp's path and the fast path
        pre = preprocess(source, str(tmp_path / "m.fx"), include_dirs=[gone, str(tmp_path / "lib")])
        assert [(w.code, w.message, w.span.file) for w in pre.warnings] == [
            ("W0007", f"include folder '{gone}' does not exist", "<command line>")], source


def test_include_search_order(tmp_path):
    write(tmp_path / "proj" / "x.fxh", "float from_here;\n")
    write(tmp_path / "lib" / "x.fxh", "float from_lib;\n")
    write(tmp_path / "lib" / "only_lib.fxh", "float only_lib;\n")
    main = str(tmp_path / "proj" / "m.fx")
    lib = str(tmp_path / "lib")
    pre = preprocess('#include "x.fxh"\n#include <x.fxh>\n#include "only_lib.fxh"\n', main, include_dirs=[lib])
    assert code_lines(pre) == ["float from_here;", "float from_lib;", "float only_lib;"]
    assert pre.locate(*find(pre, "only_lib"))[0] == os.path.join(lib, "only_lib.fxh")
    # <x> falls back to the root effect's folder when no -I dir has it
    assert code_lines(preprocess("#include <x.fxh>\n", main)) == ["float from_here;"]


def test_include_through_macro_and_nested_relative(tmp_path):
    write(tmp_path / "sub" / "a.fxh", '#include "../common.fxh"\nfloat a;\n')
    write(tmp_path / "common.fxh", "float shared;\n")
    pre = preprocess('#define HDR "sub/a.fxh"\n#include HDR\n', str(tmp_path / "m.fx"))
    assert code_lines(pre) == ["float shared;", "float a;"]
    assert pre.locate(*find(pre, "shared"))[0] == str(tmp_path / "common.fxh")


def test_symlinked_folder_is_followed(tmp_path):
    write(tmp_path / "outside" / "x.fxh", "float x;\n")
    proj = tmp_path / "proj"
    proj.mkdir()
    try:
        os.symlink(tmp_path / "outside", proj / "link")
    except OSError:
        pytest.skip("no symlinks here")
    pre = preprocess('#include "link/x.fxh"\n', str(proj / "m.fx"))
    assert code_lines(pre) == ["float x;"]


def test_include_cycle_is_an_error_not_a_hang(tmp_path):
    write(tmp_path / "a.fxh", 'float a;\n#include "b.fxh"\n')
    write(tmp_path / "b.fxh", 'float b;\n  #include "a.fxh"\n')
    ds = diag('#include "a.fxh"\n', str(tmp_path / "m.fx"))  # returns: a cycle is detected, not followed
    (d,) = [d for d in ds if d.code == "E0103"]
    a, b = str(tmp_path / "a.fxh"), str(tmp_path / "b.fxh")
    assert d.message == f"include cycle: {a} -> {b} -> {a}"
    assert (d.span.file, d.span.line, d.span.col) == (b, 2, 3)
    main = str(tmp_path / "m.fx")
    # the chain, innermost first: a file re-enters itself once before the cycle is called one
    assert [text for _, text in d.notes] == [f"included from {a}:2", f"included from {b}:2", f"included from {a}:2",
                                             f"included from {main}:1"]


def test_file_including_itself(tmp_path):
    main = str(write(tmp_path / "self.fx", '#include "self.fx"\nfloat x;\n'))
    (d,) = diag('#include "self.fx"\nfloat x;\n', main)
    assert (d.code, d.message, d.span.line) == ("E0103", f"include cycle: {main} -> {main}", 1)


def test_include_guards_and_pragma_once(tmp_path):
    write(tmp_path / "g.fxh", '// guarded\n#ifndef G_FXH\n#define G_FXH\n#include "h.fxh"\nfloat g;\n#endif\n')
    write(tmp_path / "h.fxh", '#if !defined(H_FXH)\n#define H_FXH\n#include "g.fxh"\nfloat h;\n#endif\n')
    write(tmp_path / "o.fxh", '#pragma once\n#include "o.fxh"\nfloat o;\n')
    main = str(tmp_path / "m.fx")
    pre = preprocess('#include "g.fxh"\n#include "g.fxh"\n#include "o.fxh"\n#include "o.fxh"\n', main)
    # g.fxh enters twice (h.fxh includes it back); its guard stops the second time after the comment
    assert code_lines(pre) == ["// guarded", "// guarded", "float h;", "float g;", "float o;"]
    # an #undef'd guard lets the file in again, as C says
    pre = preprocess('#include "g.fxh"\n#undef G_FXH\n#undef H_FXH\n#include "g.fxh"\n', main)
    assert code_lines(pre).count("float g;") == 2


# -- other diagnostics -------------------------------------------------------------------------------

def test_error_directive():
    (d,) = diag("float a;\n#if 1\n  #error Unsupported profile: need ps_3_0\n#endif\n", "m.fx")
    assert (d.code, d.message) == ("E0101", "Unsupported profile: need ps_3_0")
    assert d.span == Span("m.fx", 3, 3, 3, 42)
    assert preprocess("#if 0\n#error never\n#endif\nfloat a;\n", "m.fx").text.strip() == "float a;"


def test_unterminated_if():
    (d,) = diag("float a;\n  #ifdef USE_FOG\nfloat b;\n", "m.fx")
    assert d.code == "E0100"
    assert d.message == "unterminated #ifdef USE_FOG (missing #endif)"
    assert (d.span.line, d.span.col) == (2, 3)


def test_other_pcpp_errors_become_E0100_at_the_right_place():
    (d,) = diag("#define F(a, b) a + b\nfloat x =   F(1);\n", "m.fx")
    assert (d.code, d.message) == ("E0100", "Macro F requires 2 arguments but was passed 1")
    assert (d.span.line, d.span.col) == (2, 13)
    (d,) = diag("float a;\n#endif\n", "m.fx")
    assert (d.code, d.message, d.span.line, d.span.col) == ("E0100", "Misplaced #endif", 2, 1)
    (d,) = diag("#if 1 +\n#endif\n", "m.fx")
    assert d.code == "E0100" and "evaluate" in d.message and d.span.line == 1
    (d,) = diag("#frobnicate now\n", "m.fx")
    assert (d.code, d.message) == ("E0100", "unknown preprocessor directive '#frobnicate'")


MALFORMED = [
    "#if\n#endif\n", "#ifdef\n#endif\n", "#ifndef\n#endif\n", "#elif\n", "#else\n", "#define\n", "#undef\n",
    "#define 1 2\n", "#include\n", "#include foo\n", "#include <foo\n", '#include ""\n', "#if !\n#endif\n",
    "#if !defined\n#endif\n", "#if (1\n#endif\n", '#if "a"\n#endif\n', "#if 1.5\n#endif\n", "#define F(x\n",
    "#define F(1) x\n", "#define G(x) x\nG(\n", "#line\n", '#line 1 "a" b\n', "#\n", "#pragma\n",
    "# 12 \"g.fx\"\nfloat a;\n",
    "#if 1/0\n#endif\n", "#define A A\nA\n", "#define A B\n#define B A\nA B\n", "#if defined(\n#endif\n",
]


@pytest.mark.parametrize("src", MALFORMED)
def test_malformed_input_never_escapes_or_prints(src, capfd):
    try:
        pre = preprocess(src, "m.fx")
        assert isinstance(pre.text, str)
    except FxError as e:
        assert e.diagnostics and all(d.code.startswith("E01") for d in e.diagnostics)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_line_comment_never_shares_its_output_line(tmp_path):
    write(tmp_path / "x.fxh", "float a; // note\n")
    pre = preprocess('#define N\n#include "x.fxh"\n#include "x.fxh"\n', str(tmp_path / "m.fx"))
    assert code_lines(pre) == ["float a; // note", "float a; // note"]


def test_skipped_groups_are_not_diagnosed():
    src = "#if 0\n#define 1 2\n#include\n#error no\n#frob\n#undef\n#endif\nfloat a;\n"
    assert code_lines(preprocess(src, "m.fx")) == ["float a;"]


def test_gcc_line_marker_is_a_line_directive():
    pre = preprocess('# 12 "g.fx"\nfloat a;\n', "m.fx")
    assert pre.locate(*find(pre, "a;")) == ("g.fx", 12, 7)


# -- performance -------------------------------------------------------------------------------------

def test_large_file_keeps_exact_locations():
    """A 20 000-line file with macros on many lines: locations stay exact at the end (its cost per line against a
    2 500-line file is measured by benchmarks/bench_frontend.py, not asserted here: tests never time)."""
    src = macro_heavy_source(20000)
    pre = preprocess(src, "big.fx")
    line = src.split("\n").index("    float v19995 = MUL(pos_object.x, SCALE) + 1.0;") + 1
    assert pre.locate(*find(pre, "float v19995")) == ("big.fx", line, 5)
