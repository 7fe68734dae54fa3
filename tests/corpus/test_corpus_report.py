"""tools/corpus_report.py's section of unsupported constructs: grouped from the diagnostics the passes give (code
and construct), with the files and passes counted, per target. Checked on a few corpus files against what
emit_pass itself raises for each pass."""
import shutil

import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.diagnostics import FxError
from gl_util import egl_context
from helpers import CORPUS, corpus_defines, load_tool

FILES = ["ConfigSystem/main.fx", "SkinnedMesh/skinnedmesh.fx", "DepthOfField/DepthOfField.fx",
         "PixelMotionBlur/PixelMotionBlur.fx"]
PLAIN = ["SkinnedMesh/skinmesh1.vsh", "SkinnedMesh/skinmesh2.vsh", "HLSLwithoutEffects/HLSLwithoutEffects.vsh"]


@pytest.fixture(scope="module")
def report():
    return load_tool("corpus_report")


@pytest.fixture(scope="module")
def table(report, tmp_path_factory):
    if shutil.which("glslangValidator") is None:
        pytest.skip("glslangValidator not installed")
    work = str(tmp_path_factory.mktemp("report"))
    rows = [report.report_effect(egl_context(), str(CORPUS / f), work) for f in FILES]
    plain = [report.report_plain(str(CORPUS / f), work) for f in PLAIN]
    return report.unsupported_table(rows, plain)


def _expected(report):
    """(target, code, construct) -> (files, passes), from emit_pass on every pass of FILES."""
    out: dict = {}
    for rel in FILES:
        effect = fxtool.load(CORPUS / rel, defines=corpus_defines(rel))
        for t in effect.techniques:
            for p in t.passes:
                for target in ("330", "100es"):
                    try:
                        emit_pass(effect, t.name, p.name, target)
                    except FxError as e:
                        for d in e.diagnostics:
                            f, ps = out.setdefault((target, d.code, report.reason(d.message)), (set(), set()))
                            f.add(rel)
                            ps.add((rel, t.name, p.name))
    return {k: (len(f), len(p)) for k, (f, p) in out.items()}


def test_unsupported_constructs_are_counted_from_the_diagnostics(report, table):
    got = {(t, c, w): (f, p) for t, c, w, f, p in table if t in ("330", "100es")}
    assert got == _expected(report)
    # what these files hold, by hand: FFRenderScene.P0 has no shader (both targets); WorldWithVelocityMRT.P0
    # writes COLOR0 and COLOR1, which 100es cannot; skinnedmesh's bone palette and DepthOfField's float4x3 and
    # array inputs are emulated there (docs/design.md), so they give no diagnostic
    assert got[("330", "G0107", "pass '…' of technique '…' has no programmable stage (D3D9 fixed function only)")] \
        == (1, 1)
    assert got[("100es", "G0102", "the pixel shader output COLOR1 (multiple render targets)")] == (1, 1)
    fixed = "pass '…' of technique '…' has no programmable stage (D3D9 fixed function only)"
    assert set(got) == {("330", "G0107", fixed), ("100es", "G0107", fixed),
                        ("100es", "G0102", "the pixel shader output COLOR1 (multiple render targets)")}


def test_plain_files_and_order(table):
    plain = [r for r in table if r[0] == "plain"]
    assert plain == [("plain", "E0007", "this is a shader-assembly file; fxtool reads HLSL only", 2, 0)]
    order = [r[0] for r in table]
    assert order == sorted(order, key=["330", "100es", "load", "plain"].index)
    per_target = [r for r in table if r[0] == "100es"]
    assert [r[4] for r in per_target] == sorted((r[4] for r in per_target), reverse=True)


def test_reason(report):
    assert report.reason("the non-square matrix type 'float4x3' cannot be expressed in GLSL 100es") \
        == "the non-square matrix type 'float4x3'"
    assert report.reason("pass 'P0' of technique 'X' has no programmable stage (fixed): more") \
        == "pass '…' of technique '…' has no programmable stage (fixed)"


# --------------------------------------------------------------------------- three corpora, command columns
OTHER = ["nvidia/post_glow.fx", "nvidia/gooch.fx", "monogame/Tests/Assets/Effects/Bevels.fx",
         "monogame/MonoGame.Framework/Platform/Graphics/Effect/Resources/BasicEffect.fx"]


def test_rows_of_the_other_corpora(report, tmp_path):
    """Each row names its corpus; an effect that does not load is a `load` row with the code fxtool.load gives
    (under the corpus's defines), one that loads counts its passes."""
    if shutil.which("glslangValidator") is None:
        pytest.skip("glslangValidator not installed")
    from helpers import corpus_path
    for label in OTHER:
        path = corpus_path(label)
        row = report.report_effect(egl_context(), str(path), str(tmp_path))
        assert row["file"] == label and row["corpus"] == label.split("/")[0]
        try:
            effect = fxtool.load(path, defines=corpus_defines(path))
        except FxError as e:
            assert not row["loads"] and row["unsupported"][0][:2] == ("load", e.diagnostics[0].code)
            continue
        assert row["loads"] and row["passes"] == sum(len(t.passes) for t in effect.techniques)
        assert row["linked"] + len({w for t, _, _, w in row["unsupported"] if t == "330"}) == row["passes"]


def test_command_columns_count_tracebacks_only(report, monkeypatch):
    """report_commands runs every command but scene; tracebacks (crashes, runs out of time) are counted per
    column, the GLSL targets in one, and a GLSL rejection is listed but is no traceback."""
    from helpers import COMMANDS, CommandCrashed, CommandHung, GlslRejected
    ran = []

    def fake(command, path, defines, effect, workdir, ctx=None, passes=None, sample=False):
        ran.append(command)
        return {"stress": [(CommandCrashed, "stress: StopIteration")], "glsl 330": [(GlslRejected, "glsl 330: Mesa")],
                "glsl 110": [(CommandHung, "glsl 110: ran past")]}.get(command, [])
    monkeypatch.setattr(report, "command_problems", fake)
    monkeypatch.setattr(report, "load_corpus_effect", lambda path, defines: None)
    row = {"file": "nvidia/gooch.fx"}
    report.report_commands(row, "gooch.fx", "/nonexistent", None)
    assert ran == [c for c in COMMANDS if c != "scene"]
    assert row["tracebacks"] == {**dict.fromkeys(report.COLUMNS, 0), "stress": 1, "glsl": 1}
    assert row["commands"] == {"stress": ["stress: StopIteration"], "glsl 330": ["glsl 330: Mesa"],
                               "glsl 110": ["glsl 110: ran past"]}
    report.add_problems(row, "scene", [(CommandCrashed, "scene: E0999")])
    assert row["tracebacks"]["scene"] == 1


def test_summary_line_per_corpus(report):
    from helpers import corpus_path
    base = {"tracebacks": dict.fromkeys(report.COLUMNS, 0)}
    rows = [{**base, "file": "nvidia/gooch.fx", "loads": True, "passes": 3, "linked": 2, "es100": 1},
            {**base, "file": "nvidia/post_glow.fx", "loads": False, "passes": 0, "linked": 0, "es100": 0,
             "tracebacks": {**base["tracebacks"], "render": 2}}]
    unloaded = report._count_passes(corpus_path("nvidia/post_glow.fx"))
    assert unloaded > 0  # its passes still count towards the corpus's total
    assert report.summary(rows, [], "nvidia", True) == (
        f"nvidia: effects 1/2 load, passes 2/{3 + unloaded} link at 330 (1 written on 100es), tracebacks 2 (lint 0, "
        "reflect 0, glsl 0, numpy 0, render 2, render gl 0, stress 0, scene 0)")
    assert report.summary(rows, [], "nvidia", False).endswith("(1 written on 100es)")


def test_failing_passes_name_each_pass_per_target(report, tmp_path):
    """--failing-passes: every pass a target does not write, with its code and construct, on 330, 300es and
    100es (ConfigSystem's fixed-function pass on all three; DepthOfField passes everywhere)."""
    if shutil.which("glslangValidator") is None:
        pytest.skip("glslangValidator not installed")
    fixed = "pass '…' of technique '…' has no programmable stage (D3D9 fixed function only)"
    got = report.failing_passes(egl_context(), str(CORPUS / "ConfigSystem/main.fx"), str(tmp_path))
    assert {(t, code, construct) for t, _, code, construct, _ in got} == {(t, "G0107", fixed)
                                                                        for t in report.FAILING_TARGETS}
    assert report.failing_passes(egl_context(), str(CORPUS / "DepthOfField/DepthOfField.fx"), str(tmp_path)) == []
    out = tmp_path / "failing.md"
    report.write_failing_passes(str(out), [], egl_context(), str(tmp_path))
    assert out.read_text().startswith("# Passes that fail")
