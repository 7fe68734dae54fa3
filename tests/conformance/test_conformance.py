"""vkd3d's HLSL suite run as a D3D9 runner runs it: each probe and invalid shader as known_failures.txt says."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
import runner  # noqa: E402
import shader_test as st  # noqa: E402

KNOWN = Path(__file__).parent / "known_failures.txt"
GOOD = ("pass", "rejected")


def known_failures(glsl: bool = False) -> dict:
    """FILE:LINE -> (outcome, reason) of known_failures.txt (`KEY  OUTCOME  reason`, `#` comments): the NumPy
    run's entries, or with `glsl` those of the GLSL sample."""
    out = {}
    for line in KNOWN.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            key, outcome, reason = line.split(None, 2)
            if (outcome == "glsl") == glsl:
                out[key] = (outcome, reason)
    return out


@pytest.fixture(scope="module")
def outcomes():
    return runner.results()


def test_selection_matches_the_suite_readme():
    """The blocks a D3D9 runner executes, as the suite's README counts them on this commit."""
    blocks, probes, files, negatives = 0, 0, set(), 0
    for path in st.suite_files():
        bs, ns = st.parse(path)
        negatives += len(ns)
        for b in bs:
            if b.eligible:
                blocks += 1
                probes += len(b.probes)
                files.add(b.file)
    assert (blocks, probes, len(files), negatives) == (635, 819, 128, 427)


def test_every_known_failure_has_a_reason():
    for key, (outcome, reason) in (known_failures() | known_failures(glsl=True)).items():
        assert outcome in ("fail", "error", "accepted", "crashed", "glsl"), key
        assert len(reason) > 10, key


def test_conformance(outcomes, capsys):
    out, files = outcomes
    known = known_failures()
    with capsys.disabled():
        print("\n" + runner.summary(out, files))
    bad = {k: v for k, v in out.items() if v[0] not in GOOD}
    new = {k: v for k, v in bad.items() if k not in known}
    fixed = sorted(k for k in known if k in out and out[k][0] in GOOD)
    changed = {k: (known[k][0], v[0]) for k, v in bad.items() if k in known and known[k][0] != v[0]}
    gone = sorted(k for k in known if k not in out)
    assert not new, "new failures (fix them, or list them with a reason): " + \
        "; ".join(f"{k} {o} {d}" for k, (o, d) in sorted(new.items()))
    assert not fixed, f"fixed (remove from known_failures.txt): {fixed}"
    assert not changed, f"outcome changed (known -> now): {changed}"
    assert not gone, f"no such probe or shader: {gone}"


def test_glsl_sample_agrees_with_numpy(outcomes, gl_ctx):
    """Every 8th eligible file by name, drawn through the GLSL backend in Mesa: each probe's outcome (by the
    suite's rule) is the NumPy run's, except the GLSL failures listed as `glsl`."""
    out, files = outcomes
    known = set(known_failures(glsl=True))
    drawn, disagree = 0, {}
    for name in runner.glsl_sample(files):
        for k, (outcome, detail) in runner.run_glsl_file(st.SUITE / name, gl_ctx).items():
            drawn += 1
            if outcome != out[k][0] and k not in known:
                disagree[k] = f"GLSL {outcome} {detail}; NumPy {out[k][0]} {out[k][1]}"
            elif outcome == out[k][0] and k in known:
                disagree[k] = "listed as a GLSL failure but agrees now"
    assert drawn > 50
    assert not disagree, disagree
