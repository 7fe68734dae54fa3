"""Generated NumPy code never raises from inside: every pass entry of every sample and DX9 SDK corpus effect that
loads and compiles runs on a small batch with everything it needs, and on batches missing each input, uniform
and texture in turn. It returns outputs of the documented shapes (docs/numpy.md) or raises the documented error:
FxError, or a ValueError naming what is missing. Anything else is a generator bug. Corpus effects that do not
load yet are skipped with their diagnostic, so the test takes them up as they start to load."""
from __future__ import annotations

import numpy as np
import pytest
from helpers import REPO, all_samples, corpus_effects

import fxtool
from fxtool.back.numpy import compile_entry
from fxtool.diagnostics import FxError
from fxtool.ir.semantics import stage_semantic
from fxtool.ir.types import NumericType, StructType
from fxtool.run.batch import random_batch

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


def pass_entries(effect):
    """The distinct (binding, stage) of the effect's passes."""
    seen, out = set(), []
    for t in effect.techniques:
        for p in t.passes:
            for b, stage in ((p.vertex_shader, "vertex"), (p.pixel_shader, "pixel")):
                key = b and (id(b.function), stage, repr(b.args))
                if b is not None and key not in seen:
                    seen.add(key)
                    out.append((b, stage))
    return out


def _shape(t):
    return (t.rows, t.cols) if t.is_matrix else (t.cols,) if t.is_vector else ()


def expected_outputs(fn, stage) -> dict:
    """Output key -> per-lane shape, read off the entry's return value and out parameters."""
    out = {}

    def add(t, sem):
        if isinstance(t, StructType):
            for f in t.fields:
                add(f.type, f.semantic)
        elif isinstance(t, NumericType) and sem is not None:
            out[str(stage_semantic(sem, stage, "out"))] = _shape(t)

    if str(fn.return_type) != "void":
        add(fn.return_type, fn.return_semantic)
    for p in fn.params:
        if p.direction != "in" and "uniform" not in p.storage:
            add(p.type, p.semantic)
    return out


def check_call(shader, fn, stage, inputs, uniforms, textures, missing=None, optional=(), quads=False):
    """Run once; None when the call gave outputs of the documented shapes or a documented error, else a message."""
    try:
        out = shader(inputs, uniforms, textures, n=LANES, quads=quads)
    except FxError:
        return None
    except ValueError as e:
        if missing is not None and f"'{missing}'" in str(e):
            return None
        return f"ValueError not naming {missing!r}: {e}" if missing else f"ValueError with nothing missing: {e}"
    except Exception as e:  # noqa: BLE001 - this is what the test looks for
        return f"{type(e).__name__} escaped: {e}"
    if missing is not None and missing not in optional:
        return f"ran without {missing!r}, which has no default"
    want = expected_outputs(fn, stage)
    if shader.can_discard:
        want["discarded"] = ()
    if shader.namespace["NAN_CHECKS"]:
        want["nan_line"] = ()
    got = {k: np.shape(v)[1:] for k, v in out.items()}
    if got != want or any(np.shape(v)[0] != LANES for v in out.values()):
        return f"outputs {{key: shape}} {({k: np.shape(v) for k, v in out.items()})}, expected (N, ...) of {want}"
    return None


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
            msg = check_call(shader, fn, stage, batch.inputs, batch.uniforms, batch.textures, quads=quads)
            if msg:
                problems.append(f"{where}, everything given{' (checked, quads)' if quads else ''}: {msg}")
            if nan_checks:
                continue
            for group, key in ((batch.inputs, "inputs"), (batch.uniforms, "uniforms"), (batch.textures, "textures")):
                for name in group:
                    parts = {"inputs": batch.inputs, "uniforms": batch.uniforms, "textures": batch.textures}
                    parts[key] = {k: v for k, v in group.items() if k != name}
                    msg = check_call(shader, fn, stage, parts["inputs"], parts["uniforms"], parts["textures"], name,
                                     batch.optional)
                    if msg:
                        problems.append(f"{where}, {key} without {name!r}: {msg}")
    assert not problems, "\n".join(problems)
    if not ran:
        pytest.skip("no entry compiles to NumPy")
