"""Includes as Windows authors write them: backslashes, `<>` relative to the including file, a case mismatch
against the file system (used, with W0003); escaping the include folders and cycles stay errors."""
from __future__ import annotations

import pytest

import fxtool
from fxtool.diagnostics import FxError

MAIN = ("#include <include\\\\noise_2d.fxh>\n#include \"Include\\\\Colors.FXH\"\n"
        "float4 f() : COLOR { return noise_value + tint; }\n")


def _tree(tmp_path):
    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "noise_2D.fxh").write_text("#include <colors.fxh>\nstatic const float noise_value = 0.5;\n")
    (tmp_path / "include" / "colors.fxh").write_text("#pragma once\nstatic const float4 tint = 1;\n")
    (tmp_path / "main.fx").write_text(MAIN)
    return tmp_path / "main.fx"


def test_backslashes_angle_relative_and_case_mismatch(tmp_path):
    effect = fxtool.load(_tree(tmp_path))
    assert {g.name for g in effect.globals} == {"noise_value", "tint"}
    warns = [(w.code, w.span.line) for w in effect.warnings]
    # noise_2d.fxh (on disk noise_2D.fxh) and Include\Colors.FXH (on disk include/colors.fxh) ignore case;
    # <colors.fxh> inside include/ resolves next to the including file
    assert warns == [("W0003", 1), ("W0003", 2)]
    assert "noise_2D.fxh" in effect.warnings[0].message


def test_escape_and_cycle_stay_errors(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "outside.fxh").write_text("float x;\n")
    (tmp_path / "sub" / "main.fx").write_text("#include <..\\\\OUTSIDE.fxh>\n")
    with pytest.raises(FxError) as err:
        fxtool.load(tmp_path / "sub" / "main.fx")
    assert err.value.diagnostics[0].code == "E0105"
    (tmp_path / "a.fxh").write_text("#include \"B.FXH\"\n")
    (tmp_path / "b.fxh").write_text("#include \"a.fxh\"\n")
    (tmp_path / "cyc.fx").write_text("#include \"a.fxh\"\n")
    with pytest.raises(FxError) as err:
        fxtool.load(tmp_path / "cyc.fx")
    assert err.value.diagnostics[0].code == "E0103"
