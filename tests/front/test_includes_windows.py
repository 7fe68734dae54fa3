"""Includes as Windows authors write them: backslashes, `<>` relative to the root effect's folder, a case mismatch
against the file system (used, with W0003), `..` out of the effect's folder; cycles stay errors."""
from __future__ import annotations

import pytest

import fxtool
from fxtool.diagnostics import FxError
from helpers import REPO

MAIN = ("#include <include\\\\noise_2d.fxh>\n#include \"Include\\\\Colors.FXH\"\n"
        "float4 f() : COLOR { return noise_value + tint; }\n")


def _tree(tmp_path):
    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "noise_2D.fxh").write_text("#include <include\\\\colors.fxh>\n"
                                                       "static const float noise_value = 0.5;\n")
    (tmp_path / "include" / "colors.fxh").write_text("#pragma once\nstatic const float4 tint = 1;\n")
    (tmp_path / "main.fx").write_text(MAIN)
    return tmp_path / "main.fx"


def test_backslashes_angle_relative_and_case_mismatch(tmp_path):
    effect = fxtool.load(_tree(tmp_path))
    assert {g.name for g in effect.globals} == {"noise_value", "tint"}
    warns = [(w.code, w.span.line) for w in effect.warnings]
    # noise_2d.fxh (on disk noise_2D.fxh) and Include\Colors.FXH (on disk include/colors.fxh) ignore case;
    # <include\\colors.fxh> inside include/ resolves against the root effect's folder, as D3DX and FX Composer do
    assert warns == [("W0003", 1), ("W0003", 2)]
    assert "noise_2D.fxh" in effect.warnings[0].message


def test_parent_folder_allowed_and_cycle_stays_an_error(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "outside.fxh").write_text("float x;\n")
    (tmp_path / "sub" / "main.fx").write_text("#include <..\\\\OUTSIDE.fxh>\n")
    effect = fxtool.load(tmp_path / "sub" / "main.fx")
    assert [g.name for g in effect.globals] == ["x"] and [w.code for w in effect.warnings] == ["W0003"]
    (tmp_path / "a.fxh").write_text("#include \"B.FXH\"\n")
    (tmp_path / "b.fxh").write_text("#include \"a.fxh\"\n")
    (tmp_path / "cyc.fx").write_text("#include \"a.fxh\"\n")
    with pytest.raises(FxError) as err:
        fxtool.load(tmp_path / "cyc.fx")
    assert err.value.diagnostics[0].code == "E0103"


def test_nvidia_effects_whose_headers_include_from_the_root_folder_load():
    # 21 effects of NVIDIA's library include headers of include/ that write `#include <include\\Quad.fxh>`
    # themselves: FX Composer and D3DX resolve that against the root effect's folder
    nvidia = REPO / "tests" / "corpus" / "nvidia"

    def text(f):  # the headers write the backslash doubled: `<include\\Quad.fxh>`
        return f.read_text(encoding="latin-1").replace("\\\\", "\\").lower()
    nested = {h.name.lower() for h in (nvidia / "include").glob("*.fxh") if "#include <include\\" in text(h)}
    effects = [f for f in sorted(nvidia.glob("*.fx")) if any(f"include\\{h}" in text(f) for h in nested)]
    assert len(effects) >= 21
    for f in effects:
        effect = fxtool.load(f)
        assert effect.techniques, f.name
