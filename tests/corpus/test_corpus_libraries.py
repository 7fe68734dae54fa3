"""The NVIDIA shader library and MonoGame's effects (tests/corpus/nvidia, tests/corpus/monogame, MonoGame built for
OpenGL): every pass of every effect that loads becomes GLSL that glslangValidator accepts and Mesa links, on 330,
300es and 100es, or gets a G diagnostic and is not written. The passes that do not link are listed in KNOWN with
their reason, so a pass fixed and a pass newly failing both fail the test."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.diagnostics import FxError
from gl_util import egl_context
from helpers import REPO

GLSLANG = shutil.which("glslangValidator")
LIBRARIES = REPO / "tests" / "corpus"
MONOGAME_DEFINES = {"MGFX": "1", "GLSL": "1", "OPENGL": "1"}
TARGETS = ("330", "300es", "100es")


def _defines(rel: str) -> dict:
    """The macros the effect's host passes (tests/corpus/README.md)."""
    if not rel.startswith("monogame/"):
        return {}
    extra = {"MACRO_DEFINE_TEST": "3"} if rel.endswith("/DefinesTest.fx") else {}
    return {**MONOGAME_DEFINES, **extra}


EFFECTS = sorted(p.relative_to(LIBRARIES).as_posix() for lib in ("nvidia", "monogame")
                 for p in (LIBRARIES / lib).rglob("*.fx"))

# What keeps a pass from linking -> the passes, as (effect, technique, pass, target): the start of the diagnostic
# (the pass is not written) or of the validator's complaint (written but rejected: a defect to fix). Effects that
# do not load here yet (the includes inside include/*.fxh, MonoGame's DECLARE_TEXTURE(Texture, 0): the front end's
# part of issue 21) are listed as measured with those fixed; their test skips until they load.
_FAILING = {
    "G0102 tex3D: 3D textures cannot be expressed in GLSL 100es": [
        ("nvidia/post_corona.fx", "Main", "HorizBlur"), ("nvidia/post_halftone_dots.fx", "Main", "PostP0"),
        ("nvidia/post_halftone_grainy.fx", "Main", "PostP0"), ("nvidia/wood.fx", "Main", "p0")],
    "G0102 the pixel shader output COLOR1 (multiple render targets) cannot be expressed in GLSL 100es": [
        ("nvidia/scene_deferred.fx", "Main", "create_MRTs"), ("nvidia/scene_lineDraw.fx", "Main", "NormsAndDepth")],
    "G0102 the return type 'DownsampleVertexOutput' (a struct holding an array)": [
        ("nvidia/post_bloom.fx", "Main", "DownSample")],
    "G0102 the return type 'BlurVertexOutput' (a struct holding an array)": [
        ("nvidia/post_bloom.fx", "Main", name) for name in ("GlowH", "GlowV", "GlowH_Central", "GlowV_Central")],
}
KNOWN = {(rel, tech, name, "100es"): why for why, passes in _FAILING.items() for rel, tech, name in passes}


def _validate(tmp_path: Path, source: str, stage: str) -> str:
    path = tmp_path / f"s.{stage}"
    path.write_text(source)
    r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
    return "" if r.returncode == 0 else " | ".join(ln for ln in (r.stdout + r.stderr).splitlines() if "ERROR" in ln)


def outcome(ctx, tmp_path: Path, effect, tech: str, pass_name: str, target: str) -> str:
    """'' when the pass is written, validates and links; else the diagnostic (`G0102 ...`) or the rejection
    (`glslang frag: ...`, `Mesa: ...`)."""
    try:
        prog = emit_pass(effect, tech, pass_name, target)
    except FxError as e:
        d = e.diagnostics[0]
        assert d.code.startswith("G") and d.span.line >= 1, d
        return f"{d.code} {d.message}"
    for stage, src in (("vert", prog.vertex), ("frag", prog.fragment)):
        errors = _validate(tmp_path, src, stage)
        if errors:
            return f"glslang {stage}: {errors}"
    if "gl_Position =" not in prog.vertex:
        return "the vertex shader does not write gl_Position"
    try:
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()
    except Exception as e:  # moderngl's Error carries the driver log
        return f"Mesa: {str(e).strip()}"
    return ""


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("rel", EFFECTS)
def test_every_pass_links_or_is_diagnosed(tmp_path, rel):
    try:
        effect = fxtool.load(LIBRARIES / rel, defines=_defines(rel))
    except FxError as e:  # the front end's part (tests/corpus, every command on every file)
        pytest.skip(f"does not load: {e.diagnostics[0].code} {e.diagnostics[0].message[:120]}")
    ctx = egl_context()
    wrong = []
    for tech in effect.techniques:
        for p in tech.passes:
            for target in TARGETS:
                got = outcome(ctx, tmp_path, effect, tech.name, p.name, target)
                known = KNOWN.get((rel, tech.name, p.name, target))
                if known is None and got:
                    wrong.append(f"{tech.name}.{p.name} ({target}) newly fails: {got[:400]}")
                elif known is not None and not got:
                    wrong.append(f"{tech.name}.{p.name} ({target}) now links: remove it from KNOWN")
                elif known is not None and not got.startswith(known):
                    wrong.append(f"{tech.name}.{p.name} ({target}) fails otherwise: {got[:400]} (KNOWN: {known})")
    assert not wrong, "\n".join(wrong)


def test_known_failures_are_diagnosed_not_written():
    """Every pass still failing is one fxtool declines with a diagnostic: none is written and then rejected."""
    assert not [k for k, why in KNOWN.items() if not why.startswith("G")]
