"""Every command on every effect of the three corpora (dxsdk9, nvidia, monogame; issue 21 item 6): no Python
traceback anywhere, and every GLSL program written validates and links.

One test per (effect, command), commands as helpers.COMMANDS names them: `lint`, `reflect`, `glsl TARGET` for
the five targets (each program written validated by glslangValidator and, on 330/300es/100es, linked in Mesa
through the suite's EGL context), `numpy` (each pass entry compiled and run on a random batch, and `fxtool numpy
--entry` per entry), `render` (NumPy), `render gl`, `stress` (one entry: helpers.stress_entry) and `scene`
(`scene build --verify` of a manifest over the whole corpus, for 330 and NumPy, its E0999s by file). A command
passes when it exits 0, 1 or 2, a non-zero exit with a diagnostic; an exception other than FxError, or E0999, is
CommandCrashed, a written program that does not compile is GlslRejected.

Sampled, to keep the module within 10 minutes of CI on 2 cores (tools/corpus_report.py runs everything):
`render` draws the first pass of every effect, `render gl` the first pass of every fourth effect (in EFFECTS
order), `stress` runs on every effect with `--budget 64`, `fxtool numpy --entry` on the first pass entry (the
NumPy run covers every pass entry). Every other command runs on every effect in full. A command past
helpers.COMMAND_SECONDS (20 s) is CommandHung.

KNOWN lists the failures of today, each with its reason and the area of issue 21 that fixes it, as strict
xfails that expect the exception class the case raises (the worst of CommandHung, CommandCrashed, GlslRejected):
a fixed one shows as XPASS (strict: a failure) and must leave the list; a new one, or a known one failing a
worse way, fails.
"""
from __future__ import annotations

import functools
import shutil

import pytest

from helpers import (COMMANDS, CommandCrashed, CommandHung, GlslRejected, all_corpus_effects, command_problems,
                     corpus_label, corpus_path, effect_passes, load_corpus_effect, scene_build)

GLSLANG = shutil.which("glslangValidator")
EFFECTS = [corpus_label(p) for p, _ in all_corpus_effects()]
DEFINES = {corpus_label(p): d for p, d in all_corpus_effects()}
GL_EVERY = 4  # `render gl`: every fourth effect

# (area and reason, exception, commands, files): today's failures, each a strict xfail
KNOWN: list = []


def _known() -> dict:
    out: dict = {}
    for (area, reason), exc, commands, files in KNOWN:
        for f in files:
            for c in commands:
                assert (f, c) not in out, f"{f} {c} is listed twice in KNOWN"
                out[(f, c)] = pytest.mark.xfail(strict=True, raises=exc, reason=f"{area}: {reason}")
    return out


def _cases():
    known = _known()
    cases = []
    for i, label in enumerate(EFFECTS):
        for c in COMMANDS:
            if c == "render gl" and i % GL_EVERY:
                continue
            marks = [known.pop((label, c))] if (label, c) in known else []
            cases.append(pytest.param(label, c, marks=marks, id=f"{label}::{c}"))
    assert not known, f"KNOWN names cases that are not run (sampled out): {sorted(known)}"
    return cases


@functools.lru_cache(maxsize=2)
def _effect(label: str):
    """The loaded effect (or its FxError, or a traceback's text), once for the commands of one file."""
    return load_corpus_effect(corpus_path(label), DEFINES[label])


@pytest.fixture(scope="module")
def scene_builds(tmp_path_factory):
    """corpus name -> scene_build's answer, each corpus built once, when its first `scene` case runs."""
    root = tmp_path_factory.mktemp("scenes")
    return functools.lru_cache(maxsize=None)(lambda name: scene_build(name, root))


@pytest.mark.parametrize("label,command", _cases())
def test_command(label, command, tmp_path, scene_builds):
    if command.startswith("glsl") and GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian glslang-tools)")
    if command == "scene":
        whole, per_file = scene_builds(label.split("/")[0])
        problems = whole + per_file.get(label, [])
    else:
        ctx = None
        if command.startswith("glsl") or command == "render gl":
            from gl_util import egl_context
            ctx = egl_context()
        effect = _effect(label)
        passes = None
        if command.startswith("render") and not isinstance(effect, (str, Exception)):
            passes = effect_passes(effect)[:1]
        problems = command_problems(command, corpus_path(label), DEFINES[label], effect, tmp_path, ctx, passes,
                                    sample=True)
    for kind in (CommandHung, CommandCrashed, GlslRejected):  # the worst first: what an xfail expects
        if any(k is kind for k, _ in problems):
            raise kind(f"{label}:\n" + "\n\n".join(why for _, why in problems))
    assert problems == []


def test_the_runner_reports_a_traceback_as_a_crash(tmp_path, monkeypatch):
    """command_problems sees an exception escaping a command (what test_command fails on)."""
    import fxtool.cli.reflect as reflect

    def broken(args):
        raise RuntimeError("a bug")

    label = EFFECTS[0]
    assert command_problems("reflect", corpus_path(label), DEFINES[label], None, tmp_path) == []
    monkeypatch.setattr(reflect, "run", broken)
    problems = command_problems("reflect", corpus_path(label), DEFINES[label], None, tmp_path)
    assert [k for k, _ in problems] == [CommandCrashed] and "RuntimeError: a bug" in problems[0][1]


def test_every_corpus_and_command_is_covered():
    """The three corpora as tests/corpus/README.md counts them, every command in the cases."""
    assert sum(e.startswith("dxsdk9/") for e in EFFECTS) == 64
    assert sum(e.startswith("nvidia/") for e in EFFECTS) == 133
    assert sum(e.startswith("monogame/") for e in EFFECTS) == 23
    assert {c.values[1] for c in _cases()} == set(COMMANDS)
