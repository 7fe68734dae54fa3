"""The parts under the server: `include`/`defines` configuration on every command, shadertoolsconfig.json, the
overlay file system, position encodings, the intrinsic table, the missing-extra message, a light `fxtool lint`."""
import contextlib
import io
import json
import subprocess
import sys

import pytest

from fxtool.cli import main
from fxtool.diagnostics import FxError
from fxtool.lint.config import find_config, load_config, with_sources
from fxtool.lsp.text import Lines
from fxtool.lsp.workspace import OverlayFS, load_shadertools
from helpers import SAMPLES

EFFECT = """#include "pick.fxh"
#if K == 2
#error K is 2
#endif
float4 ps_main() : COLOR0 { return PICKED; }
technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }
"""


def _run(argv) -> tuple:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture
def project(tmp_path):
    """fxtool.toml with include = ["first"], K = 1; first/ and second/ each have a pick.fxh of its own."""
    (tmp_path / "first").mkdir()
    (tmp_path / "second").mkdir()
    (tmp_path / "first/pick.fxh").write_text("float4 from_first = 1;\n#define PICKED from_first\n")
    (tmp_path / "second/pick.fxh").write_text("float4 from_second = 2;\n#define PICKED from_second\n")
    (tmp_path / "fxtool.toml").write_text('include = ["first"]\ndefines = { K = 1 }\n')
    (tmp_path / "e.fx").write_text(EFFECT)
    return tmp_path


def test_every_command_reads_include_and_defines_first(project):
    e = str(project / "e.fx")
    rc, out, _ = _run(["reflect", "--output-format", "json", e])
    assert rc == 0 and "from_first" in out
    rc, out, _ = _run(["reflect", "--output-format", "json", "-I", str(project / "second"), e])
    assert rc == 0 and "from_first" in out and "from_second" not in out  # the configured folder comes first
    rc, _, err = _run(["reflect", "-D", "K=2", e])  # the command line's -D comes after (wins)
    assert rc == 2 and "K is 2" in err
    rc, out, _ = _run(["glsl", "--target", "330", "-o", str(project / "out"), e])
    assert rc == 0
    assert [d["code"] for d in json.loads(_run(["lint", "--output-format", "json", e])[1])
            if d["code"].startswith("E")] == []
    (project / "fxtool.toml").unlink()  # the control: without the configuration nothing resolves
    assert _run(["reflect", e])[0] == 2


def test_pyproject_tool_fxtool_table_without_a_lint_table(tmp_path):
    (tmp_path / "pyproject.toml").write_text('[tool.fxtool]\ninclude = ["inc"]\ndefines = { A = "x y" }\n')
    found = find_config(str(tmp_path / "e.fx"))
    cfg = load_config(found)
    assert found == str(tmp_path / "pyproject.toml")
    assert cfg.include == [str(tmp_path / "inc")] and cfg.defines == {"A": "x y"}
    assert with_sources(cfg, {"A": "z"}, ["cli"]) == ({"A": "z"}, [str(tmp_path / "inc"), "cli"])
    assert with_sources(cfg, *with_sources(cfg, {}, ["cli"])) == with_sources(cfg, {}, ["cli"])  # idempotent


@pytest.mark.parametrize("text, why", [('include = "inc"\n', "'include' must be a list"),
                                       ("defines = { A = true }\n", "'defines' must be a table"),
                                       ("defines = [1]\n", "'defines' must be a table")])
def test_bad_source_keys_are_configuration_errors(tmp_path, text, why):
    (tmp_path / "fxtool.toml").write_text(text)
    with pytest.raises(FxError) as e:
        load_config(str(tmp_path / "fxtool.toml"))
    assert e.value.diagnostics[0].code == "E0301" and why in e.value.diagnostics[0].message


def test_shadertoolsconfig_keys_and_a_broken_file(tmp_path):
    p = tmp_path / "shadertoolsconfig.json"
    p.write_text(json.dumps({"hlsl.preprocessorDefinitions": {"Q": 3}, "hlsl.additionalIncludeDirectories": ["a"],
                             "hlsl.virtualDirectoryMappings": {"\\Virt\\": "real"}}))
    st = load_shadertools(str(p))
    assert st.defines == {"Q": "3"} and st.include == [str(tmp_path / "a")]
    assert st.virtual == {"/Virt": str(tmp_path / "real")}
    p.write_text("{ not json")
    assert load_shadertools(str(p)).defines == {}


def test_overlay_reads_buffers_and_virtual_folders(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "real/v.fxh").write_text("on disk")
    (tmp_path / "open.fxh").write_text("on disk")
    fs = OverlayFS({str(tmp_path / "open.fxh"): "in the editor", str(tmp_path / "new.fxh"): "unsaved"},
                   {"/Virt": str(tmp_path / "real")})
    assert fs.read_bytes(str(tmp_path / "open.fxh")) == b"in the editor"
    assert fs.isfile(str(tmp_path / "new.fxh")) and fs.read_bytes(str(tmp_path / "new.fxh")) == b"unsaved"
    assert fs.isfile("/Virt/v.fxh") and fs.read_bytes("/Virt/v.fxh") == b"on disk"
    assert not fs.isfile("/Virtual/v.fxh")


@pytest.mark.parametrize("encoding, col", [("utf-16", 4), ("utf-8", 7), ("utf-32", 3)])
def test_positions_in_each_encoding(encoding, col):
    lines = Lines("x\n\U0001F600é x = 1;\n", encoding)  # a non-BMP character, a two-byte one
    assert lines.to_lsp(2, 4) == (1, col)  # before the `x` (column 4 in characters)
    assert lines.from_lsp(1, col) == (2, 4)
    assert lines.word_at(2, 4) == ("x", 4, 5)


def test_every_intrinsic_has_a_signature_and_documentation():
    from fxtool.ir.intrinsics import NAMES
    from fxtool.lsp import intrinsic_docs
    missing = [n for n in sorted(NAMES) if not intrinsic_docs.doc(n) or "..." in intrinsic_docs.signatures(n)[0]]
    assert missing == []


def test_missing_extra_is_exit_2_with_the_extra_to_install():
    code = ("import sys; sys.modules['pygls'] = None; sys.modules['pygls.lsp'] = None; "
            "sys.modules['pygls.lsp.server'] = None; from fxtool.cli import main; sys.exit(main(['lsp']))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert "pip install 'fxtool[lsp]'" in r.stderr and "Traceback" not in r.stderr


def test_lint_does_not_import_the_server_packages():
    code = ("import sys; from fxtool.cli import main; main(['lint', sys.argv[1]]); "
            "print(sorted(m for m in sys.modules if m.startswith(('pygls', 'lsprotocol', 'fxtool.lsp'))))")
    r = subprocess.run([sys.executable, "-c", code, str(SAMPLES / "fog.fx")], capture_output=True, text=True,
                       timeout=120)
    assert r.stdout.strip().splitlines()[-1] == "[]"


def test_folding_of_preprocessor_regions_and_blocks():
    from fxtool.lsp.index import folding_ranges
    text = ("#if A\n"            # 1
            "float x;\n"
            "#elif B\n"          # 3
            "float y;\n"
            "#else\n"            # 5
            "float z;\n"
            "#endif\n"           # 7
            "technique t\n"      # 8
            "{\n"
            "    pass p { CullMode = None;\n"  # 10
            "             ZEnable = true; }\n"
            "}\n"                # 12
            "struct s { float a; };\n"
            "float f() // {\n"   # 14: the brace in the comment is skipped
            "{\n"
            "    return 1;\n"
            "}\n")               # 17
    assert folding_ranges(Lines(text)) == [(1, 2), (3, 4), (5, 7), (8, 12), (10, 11), (14, 17)]


def test_hover_register_is_the_reflections_allocation_with_the_declared_one(tmp_path):
    from fxtool.lsp import hover
    from fxtool.lsp.workspace import Workspace
    f = tmp_path / "r.fx"
    f.write_text("float4 a;\nfloat4x4 m : register(c8);\nfloat4 unused;\n"
                 "float4 ps_main() : COLOR0 { return a + m[1]; }\n"
                 "technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }\n")
    a = Workspace().analyse(str(f))
    text = {g.name: hover.variable_hover(g, a) for g in a.effect.globals}
    assert "register: c0 in ps_main;" in text["a"]
    # column-major: a row of the matrix reads all four column registers, from the one its declaration asks for
    assert "register: c8-c11 in ps_main (declared register(c8));" in text["m"]
    assert "register: none allocated (no shader entry reads it);" in text["unused"]


def test_words_of_some_names_are_those_of_all_words_filtered():
    """Lines.words(names) skips lines without the names: what it finds is what the full scan finds of them, also
    where block comments and strings cross lines."""
    texts = [p.read_text() for p in sorted(SAMPLES.rglob("*.fx*"))]
    texts.append('S a; /* S\nS */ S b; "S /*" S\n// S\n/*\nS\n*/ T c = S(1); /* x */ S\n')
    for text in texts:
        lines = Lines(text)
        for names in ({"S", "T"}, {"float4"}, {"VS_OUTPUT", "main"}):
            assert [w for w in lines.words(names) if w[2] in names] == [w for w in lines.words() if w[2] in names]
    lines = Lines(texts[-1])
    assert [w[:2] for w in lines.words({"S"}) if w[2] == "S"] == [(1, 1), (2, 6), (2, 18), (6, 10), (6, 24)]


def test_a_workspace_run_after_an_edit_in_a_body_lowers_only_that_body(tmp_path):
    """The server's runs keep their declarations' parses and lowerings (front/incremental.py, front/lower/reuse.py):
    an edit inside one function body lowers that body alone, and the findings are a cold lint's of the text."""
    from fxtool.lint import engine
    from fxtool.lint.config import Config
    from fxtool.lsp.workspace import Workspace
    src = next(SAMPLES.rglob("blinn_phong.fx"))
    for f in src.parent.glob("*.fx*"):
        (tmp_path / f.name).write_text(f.read_text())
    root = str((tmp_path / src.name).resolve())
    ws = Workspace()
    text = ws.docs[root] = (tmp_path / src.name).read_text()
    ws.analyse(root)
    lines = text.split("\n")
    k = max(i for i, s in enumerate(lines) if s.strip().startswith("return"))
    edited = "\n".join(lines[:k] + ["float unused_here = 1.0; " + lines[k]] + lines[k + 1:])
    ws.docs[root] = edited
    got = ws.analyse(root).result.diagnostics
    assert ws.pieces[root].lowerings[0].lowered == 1
    cold = engine.lint_text(edited, root, Config(), engine.Options()).diagnostics
    assert [(d.code, d.message, str(d.span)) for d in got] == [(d.code, d.message, str(d.span)) for d in cold]
    assert any("unused_here" in d.message for d in got)
