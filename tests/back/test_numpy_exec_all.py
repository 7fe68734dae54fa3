"""Generated NumPy code never raises from inside: every pass entry of every sample and DX9 SDK corpus effect that
loads and compiles runs on a small batch with everything it needs, and on batches missing each input, uniform
and texture in turn. It returns outputs of the documented shapes (docs/numpy.md) or raises the documented error:
FxError, or a ValueError naming what is missing. Anything else is a generator bug. Corpus effects that do not
load yet are skipped with their diagnostic, so the test takes them up as they start to load."""
from __future__ import annotations

import pytest

import fxtool
from fxtool.back.numpy import compile_entry
from fxtool.diagnostics import FxError
from fxtool.run.batch import check_run, pass_entries, random_batch

from helpers import REPO, all_samples, corpus_effects

LANES = 4  # one 2x2 quad
EFFECTS = [(p, {}) for p in all_samples()] + corpus_effects()
_LOADED = {}


def _load(path, defines):
    if path not in _LOADED:
        try:
            _LOADED[path] = fxtool.load(str(path), defines=defines)
        except FxError as e:
            _LOADED[path] = e
    return _LOADED[path]


@pytest.mark.parametrize("path, defines", EFFECTS, ids=[p.relative_to(REPO).as_posix() for p, _ in EFFECTS])
def test_entries_run_or_raise_the_documented_error(path, defines):
    effect = _load(path, defines)
    if isinstance(effect, FxError):
        if path.is_relative_to(REPO / "samples"):
            raise effect
        pytest.skip(f"does not load yet: {effect.diagnostics[0].message}")
    problems, ran = [], 0
    for binding, stage in pass_entries(effect):
        fn = binding.function
        where = f"{fn.name} ({stage})"
        batch = random_batch(effect, fn, stage, LANES, binding)
        for nan_checks in (False, True):
            try:
                shader = compile_entry(effect, fn, stage=stage, binding=binding, nan_checks=nan_checks)
            except FxError:
                break  # not supported by the NumPy backend: a diagnostic, as documented
            ran += 1
            quads = nan_checks and stage == "pixel"  # the checked mode with screen-space derivatives on
            bad = check_run(shader, batch, quads=quads)
            if bad:
                problems.append(f"{where}, everything given{' (checked, quads)' if quads else ''}: {bad[0]}")
            if nan_checks:
                continue
            for group, key in ((batch.inputs, "inputs"), (batch.uniforms, "uniforms"), (batch.textures, "textures")):
                for name in group:
                    bad = check_run(shader, batch, missing=name)
                    if bad:
                        problems.append(f"{where}, {key} without {name!r}: {bad[0]}")
    assert not problems, "\n".join(problems)
    if not ran:
        pytest.skip("no entry compiles to NumPy")
