"""`fxtool stress` as a library: adversarial lanes and a hill-climbing search against the entry in float64;
counts NaN/Inf/negative outputs, finds where a NaN is born even when a later saturate/min/max hides it, and
keeps the largest errors with their concrete inputs (schema in docs/bench.md). Every finding says whether its
lane is inside the entry's declared domain (bench.declared): counts, examples and NaN-birth sites are kept
apart for the lanes inside and outside it."""
from __future__ import annotations

from .adversarial import adversarial_inputs, climb, uniform_cases
from .core import _plain
from .stats import lane_errors

SCHEMA = "fxtool.stress/1"
KINDS = ("nan", "inf", "negative")
EXAMPLES = 5  # examples kept per kind and per hidden-NaN site


def classify(out):
    """Per-lane booleans (nan, inf, negative) of an (N, c) output."""
    import numpy as np
    with np.errstate(invalid="ignore"):
        return {"nan": np.isnan(out).any(axis=1), "inf": np.isinf(out).any(axis=1),
                "negative": (out < 0).any(axis=1)}


def error_with_nonfinite(out, ref):
    """lane_errors, with +inf where the output is not finite but the reference is."""
    import numpy as np
    e = lane_errors(out, ref)
    bad_out = ~np.isfinite(out).all(axis=1)
    ref_ok = np.isfinite(ref).all(axis=1)
    return np.where(bad_out & ref_ok, np.inf, e)


def case_literal(inputs: dict, uniforms: dict) -> str:
    """A Python literal of one lane that can be pasted into a test (float32 values, exact reprs)."""
    ins = ", ".join(f"{k!r}: [{_plain(v)!r}]" for k, v in inputs.items())
    uns = ", ".join(f"{k!r}: {_plain(v)!r}" for k, v in uniforms.items())
    return f"inputs = {{{ins}}}\nuniforms = {{{uns}}}"


class _Log:
    """Collects counts, examples and the largest errors over every evaluated lane, inside and outside the
    declared domain apart (`inside`: per-lane booleans from Declared.lanes_inside)."""

    def __init__(self, declared=None):
        self.declared = declared
        self.counts = {k: 0 for k in KINDS}
        self.counts_outside = {k: 0 for k in KINDS}
        self.lanes = 0
        self.lanes_inside = 0
        self.examples = {k: [] for k in KINDS}
        self.seen_labels = {k: set() for k in KINDS}
        self.largest = []  # (error, record)
        self.most_negative = None  # (value, record)

    def inside(self, inputs, uniforms, n):
        import numpy as np
        return self.declared.lanes_inside(inputs, uniforms, n) if self.declared is not None else np.ones(n, bool)

    def add(self, inputs, uniforms, ulabel, labels, out, ref, err):
        import numpy as np
        n = len(out)
        self.lanes += n
        inside = self.inside(inputs, uniforms, n)
        self.lanes_inside += int(inside.sum())
        flags = classify(out)
        for k in KINDS:
            self.counts[k] += int((flags[k] & inside).sum())
            self.counts_outside[k] += int((flags[k] & ~inside).sum())
            # examples inside the domain first: those are the ones a CI gate acts on
            for i in np.concatenate([np.flatnonzero(flags[k] & inside), np.flatnonzero(flags[k] & ~inside)]):
                kept = [r for r in self.examples[k] if r["in_domain"] == bool(inside[i])]
                if len(kept) >= EXAMPLES:
                    continue
                lab = labels[i] if labels else "search"
                if (lab, ulabel) in self.seen_labels[k]:
                    continue
                self.seen_labels[k].add((lab, ulabel))
                self.examples[k].append(self.record(inputs, uniforms, ulabel, lab, i, out, ref, err, inside))
        if flags["negative"].any():
            low = np.where(flags["negative"], np.nanmin(np.where(np.isnan(out), np.inf, out), axis=1), np.inf)
            i = int(np.argmin(low))
            if self.most_negative is None or low[i] < self.most_negative[0]:
                self.most_negative = (float(low[i]), self.record(inputs, uniforms, ulabel,
                                                                 labels[i] if labels else "search", i, out, ref, err,
                                                                 inside))
        finite = np.isfinite(err)
        if finite.any():
            top = np.argsort(-np.where(finite, err, -1.0), kind="stable")[:EXAMPLES]
            for i in top:
                if finite[i]:
                    self.largest.append((float(err[i]), self.record(inputs, uniforms, ulabel,
                                                                    labels[i] if labels else "search", i, out, ref, err,
                                                                    inside)))
            self.largest.sort(key=lambda x: -x[0])
            del self.largest[EXAMPLES:]

    @staticmethod
    def record(inputs, uniforms, ulabel, label, i, out, ref, err, inside):
        lane = {k: a[i] for k, a in inputs.items()}
        return {"case": label, "uniform_case": ulabel, "inputs": {k: _plain(v) for k, v in lane.items()},
                "uniforms": {k: _plain(v) for k, v in uniforms.items()}, "output": _plain(out[i]),
                "reference": _plain(ref[i]), "abs_error": _plain(err[i]), "test_case": case_literal(lane, uniforms),
                "in_domain": bool(inside[i])}


def run_stress(f32, f64, domains: dict, sizes: dict, sweep: list, scalar_uniforms, budget: int = 4000,
               seed: int = 1, probe=None, gl=None, progress=None, declared=None) -> dict:
    """f32/f64: Runners of the entry in the target dtype and in float64. probe(inputs, uniforms) -> list per lane
    of {"line", "column", "source", "op"} dicts (first NaN/Inf born inside the entry) or None, from the backend's
    checked mode; gl: an optional Runner on Mesa, to see whether a hidden NaN reaches a GLSL target's output.
    `domains` are where the search goes; `declared` (a bench.declared.Declared) is the domain the entry is
    meant to receive, against which every finding is marked (all inside when None)."""
    import numpy as np
    rng = np.random.default_rng(seed)
    log = _Log(declared)
    adv, labels = adversarial_inputs(domains, sizes, rng)
    ucases = uniform_cases(sweep, scalar_uniforms)
    hidden = {}  # (line, column) -> site record
    for j, (ulabel, u) in enumerate(ucases):
        if progress:
            progress(j, len(ucases) + 1, f"adversarial: {ulabel}")
        out = f32.evaluate(adv, u)
        ref = f64.evaluate({k: a.astype(np.float64) for k, a in adv.items()}, u)
        err = error_with_nonfinite(out, ref)
        log.add(adv, u, ulabel, labels, out, ref, err)
        if probe is not None:
            _hidden_sites(hidden, probe(adv, u), adv, u, ulabel, labels, out, gl, log.inside(adv, u, len(out)))
    if progress:
        progress(len(ucases), len(ucases) + 1, "search")
    used = 0
    per_point = max(1, budget // max(1, len(sweep)))
    best = []
    for u in sweep:
        def error_of(inputs, u=u):
            out = f32.evaluate(inputs, u)
            ref = f64.evaluate({k: a.astype(np.float64) for k, a in inputs.items()}, u)
            err = error_with_nonfinite(out, ref)
            log.add(inputs, u, _ulabel(u), None, out, ref, err)
            return err
        pop, perr, n = climb(error_of, domains, sizes, per_point, rng)
        used += n
        if len(perr):
            best.append({"uniforms": {k: _plain(v) for k, v in u.items()}, "max_error": _plain(perr[0]),
                         "inputs": {k: _plain(a[0]) for k, a in pop.items()}})
    if progress:
        progress(1, 1, "done")
    return {"schema": SCHEMA, "dtype": f32.dtype, "budget": budget, "seed": seed,
            "domain": declared.describe() if declared is not None else None,
            "adversarial_lanes": len(labels) * len(ucases), "search_lanes": used, "lanes": log.lanes,
            "lanes_in_domain": log.lanes_inside,
            "uniform_cases": [lab for lab, _ in ucases], "counts": dict(log.counts),
            "counts_outside": dict(log.counts_outside),
            "findings": {k: log.examples[k] for k in KINDS},
            "largest_errors": [r for _, r in log.largest], "search_best": best,
            "most_negative": log.most_negative[1] if log.most_negative else None,
            "hidden_nonfinite": sorted(hidden.values(), key=lambda s: (not s["in_domain"], s["line"], s["column"])),
            "checked_mode": probe is not None}


def _ulabel(u):
    from .adversarial import _show
    return ", ".join(f"{k}={_show(v)}" for k, v in u.items())


def _hidden_sites(hidden, births, adv, u, ulabel, labels, out, gl, inside):
    """Record lanes where a NaN/Inf is born inside the entry; `hidden` when the output is finite anyway. A site
    has one record for its lanes inside the declared domain and one for those outside."""
    import numpy as np
    if births is None:
        return
    finite = np.isfinite(out).all(axis=1)
    for i, b in enumerate(births):
        if not b:
            continue
        key = (b.get("line", 0), b.get("column", 0), bool(inside[i]))
        site = hidden.get(key)
        if site is None:
            site = hidden[key] = {"file": b.get("file", ""), "line": key[0], "column": key[1],
                                  "in_domain": key[2], "source": b.get("source", ""),
                                  "op": b.get("op", ""), "kind": b.get("kind", "nan"), "lanes": 0,
                                  "hidden_lanes": 0, "examples": [], "visible_examples": [], "targets": {}}
        site["lanes"] += 1
        site["hidden_lanes"] += int(finite[i])
        if not finite[i] and len(site["visible_examples"]) < 2:
            site["visible_examples"].append({"case": labels[i], "uniform_case": ulabel, "output": _plain(out[i]),
                                             "test_case": case_literal({k: a[i] for k, a in adv.items()}, u)})
        if finite[i] and len(site["examples"]) < EXAMPLES:
            lane = {k: a[i:i + 1] for k, a in adv.items()}
            ex = {"case": labels[i], "uniform_case": ulabel, "output": _plain(out[i]),
                  "test_case": case_literal({k: a[0] for k, a in lane.items()}, u)}
            if gl is not None:
                try:
                    g = gl.evaluate(lane, u)[0]
                    ex["gl_output"] = _plain(g)
                    site["gl_replayed"] = site.get("gl_replayed", 0) + 1
                    site["gl_hidden"] = site.get("gl_hidden", 0) + int(np.isfinite(g).all())
                except Exception as e:  # a GL failure must not lose the NumPy finding
                    site["targets"].setdefault("gl_error", str(e)[:200])
            site["examples"].append(ex)
    for site in hidden.values():
        t = site["targets"]
        if site.get("gl_replayed"):
            h, n = site.pop("gl_hidden"), site.pop("gl_replayed")
            t["gl"] = "hidden" if h == n else ("partly hidden" if h else "visible")
        t["numpy"] = "hidden" if site["hidden_lanes"] == site["lanes"] else \
            ("partly hidden" if site["hidden_lanes"] else "visible")
        if site["hidden_lanes"]:
            # the NumPy backend follows D3D10+ (saturate(NaN) = 0, min/max drop a NaN operand)
            t["d3d10+"] = t["numpy"]
            t["glsl"] = "not guaranteed: GLSL leaves clamp/min/max of NaN undefined"
