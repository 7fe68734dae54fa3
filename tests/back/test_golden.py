"""Golden outputs: the GLSL of every sample pass on every target and the NumPy module of every sample entry,
checked in under tests/back/golden/ so that a change in emitted code shows in review.

Regenerate after an intended change: FXTOOL_UPDATE_SNAPSHOTS=1 python3 -m pytest -q tests/back/test_golden.py
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest
from helpers import REPO, UPDATE_SNAPSHOTS, all_samples, assert_snapshot

import fxtool
from fxtool.back.glsl import TARGET_NAMES, emit_pass
from fxtool.back.numpy import generate_source
from fxtool.diagnostics import FxError, format_short

GOLDEN = Path(__file__).resolve().parent / "golden"
THIS = "tests/back/test_golden.py"
SAMPLES = [p.relative_to(REPO).as_posix() for p in all_samples()]  # samples/seed/part2_white.fx
_EFFECTS: dict = {}


def stem(sample: str) -> str:
    """samples/seed/part2_white.fx -> seed_part2_white (one flat folder per output kind)."""
    return sample.removeprefix("samples/").removesuffix(".fx").replace("/", "_")


def effect(sample: str):
    """The sample loaded by its repository-relative path, so file names in the output do not depend on
    where the clone is."""
    if sample not in _EFFECTS:
        old = os.getcwd()
        os.chdir(REPO)
        try:
            _EFFECTS[sample] = fxtool.load(sample)
        finally:
            os.chdir(old)
    return _EFFECTS[sample]


def glsl_text(sample: str, target: str) -> str:
    """Every pass of the sample on one target: both stages, or the diagnostic when the target cannot
    express the pass."""
    out = []
    for t in effect(sample).techniques:
        for p in t.passes:
            head = f"// ==== {t.name}.{p.name}"
            try:
                prog = emit_pass(effect(sample), t.name, p.name, target)
            except FxError as e:
                out += [f"{head}: not expressible on {target}", *(f"// {format_short(d)}" for d in e.diagnostics)]
                continue
            out += [f"{head}.vert", prog.vertex.rstrip("\n"), f"{head}.frag", prog.fragment.rstrip("\n")]
    return "\n".join(out) + "\n"


def numpy_text(sample: str) -> str:
    """The generated module of every entry a pass binds, once per distinct module (an entry bound with
    other compile arguments is another module), headed by the passes that bind it."""
    modules: dict[str, list] = {}  # source -> [(entry, stage, technique.pass)]
    e = effect(sample)
    for t in e.techniques:
        for p in t.passes:
            for b in (p.vertex_shader, p.pixel_shader):
                if b is not None:
                    src = generate_source(e, b.function, stage=b.stage, binding=b)
                    modules.setdefault(src, []).append((b.function.name, b.stage, f"{t.name}.{p.name}"))
    out = []
    for src, uses in modules.items():
        entry, stage, _ = uses[0]
        out += [f"# ==== {entry} ({stage}), bound in {', '.join(u[2] for u in uses)}", src.rstrip("\n")]
    return "\n".join(out) + "\n"


@pytest.mark.parametrize("target", TARGET_NAMES)
@pytest.mark.parametrize("sample", SAMPLES)
def test_glsl_golden(sample, target):
    assert_snapshot(GOLDEN / "glsl" / target / f"{stem(sample)}.glsl", glsl_text(sample, target), THIS)


@pytest.mark.parametrize("sample", SAMPLES)
def test_numpy_golden(sample):
    assert_snapshot(GOLDEN / "numpy" / f"{stem(sample)}.py.txt", numpy_text(sample), THIS)


def test_no_stale_golden_files():
    """A golden file whose sample is gone (or renamed) must go too; regeneration deletes it."""
    expected = {GOLDEN / "glsl" / t / f"{stem(s)}.glsl" for s in SAMPLES for t in TARGET_NAMES}
    expected |= {GOLDEN / "numpy" / f"{stem(s)}.py.txt" for s in SAMPLES}
    present = {p for p in GOLDEN.rglob("*") if p.is_file()}
    stale = sorted(present - expected)
    if UPDATE_SNAPSHOTS:
        for p in stale:
            p.unlink()
        return
    assert not stale, (f"golden files without a sample: {[str(p.relative_to(REPO)) for p in stale]}; "
                       f"FXTOOL_UPDATE_SNAPSHOTS=1 python3 -m pytest -q {THIS} removes them")
    assert expected <= present, f"golden files missing; FXTOOL_UPDATE_SNAPSHOTS=1 python3 -m pytest -q {THIS}"


def test_golden_files_are_real_outputs():
    """The goldens cover what the backends do: every sample has passes on 330, 300es refuses what the
    GLSL tests say it cannot express, and a module is the generated shader (a `def shader`)."""
    text = (GOLDEN / "glsl" / "330" / "oren_nayar.glsl").read_text()
    assert "// ==== oren_nayar_rewrite.p0.vert\n#version 330" in text
    assert "not expressible on 100es" in (GOLDEN / "glsl" / "100es" / "sphere_impostor.glsl").read_text()
    module = (GOLDEN / "numpy" / "brdf_oren_nayar.py.txt").read_text()
    assert module.count("def shader(") == 8  # vs_main once (bound by all 7 techniques), 7 pixel shaders
