"""The server's diagnostics equal `fxtool lint --output-format json` on every sample and a sample of the corpora."""
import os

import pytest
from lsprotocol import types as T

from fxtool.codes import E_SYNTAX
from lsp_session import change_doc, close_doc, diagnostics_after, lint_json, open_doc, uri
from helpers import CORPORA, SAMPLES

pytestmark = [pytest.mark.asyncio(loop_scope="module"),
              pytest.mark.filterwarnings("error::pytest_lsp.LspSpecificationWarning")]

SEVERITY = {"error": T.DiagnosticSeverity.Error, "warning": T.DiagnosticSeverity.Warning}
SAMPLE_FILES = sorted(SAMPLES.rglob("*.fx")) + sorted(SAMPLES.rglob("*.fxh"))
# every 15th effect of each corpus (sorted), so that each corpus is in it: ~25 files
CORPUS_FILES = [p for name in ("dxsdk9", "nvidia", "monogame")
                for p in sorted((CORPORA / name).rglob("*.fx"))[::15]]


def expected(path) -> list:
    """lint's JSON findings as the server must show them on the document: (code, message, severity, range)."""
    out = []
    real = os.path.realpath(path)
    for d in lint_json(real):
        loc, end = d["location"], d["end_location"]
        if os.path.realpath(d["filename"]) == real:
            out.append((d["code"], d["message"], SEVERITY[d["severity"]],
                        (loc["row"] - 1, loc["column"] - 1, end["row"] - 1, end["column"] - 1)))
        else:  # in an include: on the document, its place in the message
            out.append((d["code"], f"{d['filename']}:{loc['row']}:{loc['column']}: {d['message']}",
                        SEVERITY[d["severity"]], None))
    return sorted(out, key=repr)


def seen(diags, in_file: bool = True) -> list:
    out = []
    for d in diags:
        r = d.range
        rng = (r.start.line, r.start.character, r.end.line, r.end.character)
        out.append((d.code, d.message, d.severity, None if ":" in d.message.split(" ")[0] else rng))
    return sorted(out, key=repr)


async def _check(client, path):
    diags = await diagnostics_after(client, lambda: open_doc(client, path), path)
    close_doc(client, path)
    want = expected(path)
    assert seen(diags) == want
    for d in diags:
        assert d.source == "fxtool"
        if d.code and not d.code.startswith("E") and d.code_description is not None:
            assert d.code_description.href.endswith(f"/docs/rules/{d.code}.md")
    return want


@pytest.mark.parametrize("path", SAMPLE_FILES, ids=lambda p: p.name)
async def test_diagnostics_equal_lint_json_on_samples(client, path):
    await _check(client, path)


@pytest.mark.parametrize("path", CORPUS_FILES, ids=lambda p: str(p.relative_to(CORPORA)))
async def test_diagnostics_equal_lint_json_on_corpus(client, path):
    await _check(client, path)


async def test_the_comparison_sees_findings():
    # the equality above is not vacuous: some samples and corpus files have findings, of rules with a link
    found = [expected(p) for p in SAMPLE_FILES[:12] + CORPUS_FILES[:6]]
    assert sum(map(len, found)) > 5


async def test_related_places_hazard_call_and_include(client, tmp_path):
    path = SAMPLES / "brdf" / "oren_nayar.fx"
    diags = await diagnostics_after(client, lambda: open_doc(client, path), path)
    close_doc(client, path)
    (h002,) = [d for d in diags if d.code == "H002" and d.range.start.line == 135]
    (rel,) = h002.related_information
    assert rel.location.uri == uri(path) and rel.location.range.start.line == 155
    assert rel.message == "'eon_albedo_exact' called here with the argument ranges that reach it"
    # an error in an include: shown on the #include line, its place as related information
    (tmp_path / "bad.fxh").write_text("float4 helper() { return undefined_thing; }\n")
    effect = tmp_path / "main.fx"
    effect.write_text('float4 a_color = 1;\n#include "bad.fxh"\nfloat4 ps_main() : COLOR0 { return a_color; }\n')
    diags = await diagnostics_after(client, lambda: open_doc(client, effect), effect)
    close_doc(client, effect)
    inc = [d for d in diags if d.message.startswith(str(os.path.realpath(tmp_path / "bad.fxh")))]
    assert inc and all(d.range.start.line == 1 for d in inc)
    assert any(r.location.uri == uri(tmp_path / "bad.fxh") for d in inc for r in d.related_information or [])


@pytest.mark.parametrize("name", ["blinn_phong.fx", "point_lights.fx", "parallax_occlusion.fx"])
async def test_diagnostics_after_edits_equal_lint_json_of_the_edited_text(client, tmp_path, name):
    """The server parses an edited buffer from its cached declarations (front/incremental.py): after a syntax
    error in one function, a line put in above it and the fix, its diagnostics are still lint's of that text."""
    src = next(SAMPLES.rglob(name))
    path = tmp_path / name
    for inc in src.parent.glob("*.fxh"):
        (tmp_path / inc.name).write_text(inc.read_text())
    text = src.read_text()
    path.write_text(text)
    assert seen(await diagnostics_after(client, lambda: open_doc(client, path), path)) == expected(path)
    lines = text.split("\n")
    k = max(i for i, s in enumerate(lines) if s.strip().startswith("return"))
    broken = lines[:k] + [lines[k].replace("return", "return (", 1)] + lines[k + 1:]
    moved = broken[:1] + ["float extra_gain = 2.0;"] + broken[1:]
    for version, edited in enumerate(["\n".join(broken), "\n".join(moved), "\n".join(lines[:1] + [
            "float extra_gain = 2.0;"] + lines[1:])], start=2):
        path.write_text(edited)
        diags = await diagnostics_after(client, lambda: change_doc(client, path, edited, version), path)
        assert seen(diags) == expected(path)
        if version < 4:
            assert any(d.code == E_SYNTAX for d in diags)
    # edits inside one body that keep every line in its place: the server lowers only that body again
    # (front/lower/reuse.py); a local put in, a name that does not exist, then the text as it was
    base = lines[:1] + ["float extra_gain = 2.0;"] + lines[1:]
    k += 1
    indent = base[k][:len(base[k]) - len(base[k].lstrip())]
    for version, first in enumerate(["float unused_here = 1.0; ", "float unused_here = 1.0 + no_such_name; ", ""],
                                    start=5):
        edited = "\n".join(base[:k] + [indent + first + base[k].lstrip()] + base[k + 1:])
        path.write_text(edited)
        diags = await diagnostics_after(client, lambda: change_doc(client, path, edited, version), path)
        assert seen(diags) == expected(path)
        assert any("no_such_name" in d.message for d in diags) == (version == 6)
    close_doc(client, path)
