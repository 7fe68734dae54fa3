"""`fxtool bench` as a library: sample the spec's domains, evaluate every variant per backend, time it, and
measure its error against its float64 reference. Returns the JSON-ready result (schema in docs/bench.md)."""
from __future__ import annotations

import math
import statistics

from ..diagnostics import FxError, error
from .adversarial import random_inputs
from .stats import error_stats
from ..codes import E_BENCH_INPUT

SCHEMA = "fxtool.bench/1"


def _plain(v):
    """JSON value of a number or array (float32 values printed exactly as their float64 repr)."""
    import numpy as np
    a = np.asarray(v)
    if a.ndim == 0:
        x = float(a)
        return x if math.isfinite(x) else repr(x)
    return [_plain(x) for x in a]


def input_sizes(ports, domains: dict, where: str) -> dict:
    sizes = {}
    for p in ports:
        if p.semantic in domains:
            sizes[p.semantic] = p.size
        elif p.semantic not in ("POSITION0", "VPOS0"):
            raise error(E_BENCH_INPUT, f"{where}: input {p.name} : {p.semantic} has no domain in [inputs]",
                                      p.span)
    for sem in domains:
        sizes.setdefault(sem, 3)
    return sizes


def run_bench(spec, make_runner, ports, sweep: list, backends=("numpy",), progress=None, data=None) -> dict:
    """make_runner(backend, entry, dtype) -> Runner (dtype "float64" is asked only of the "numpy" backend, for
    references); ports: the shared varying inputs; sweep: list of uniform dicts (from entry.bind_sweep).
    `data`, when a dict, receives the sampled batches, the references and every variant's outputs (for tests)."""
    import numpy as np
    sizes = input_sizes(ports, spec.inputs, spec.reference)
    rng = np.random.default_rng(spec.seed)
    per_point = max(1, math.ceil(spec.samples / len(sweep)))
    batches = [(random_inputs(spec.inputs, sizes, per_point, rng), u) for u in sweep]
    n_total = per_point * len(sweep)
    point_of_lane = np.repeat(np.arange(len(sweep)), per_point)
    lane_in_point = np.tile(np.arange(per_point), len(sweep))

    refs = {}
    ref_entries = list(dict.fromkeys(v.reference for v in spec.variants))
    steps = len(ref_entries) + len(backends) * (len(spec.variants) + 1)
    step = 0
    for entry in ref_entries:
        if progress:
            progress(step, steps, f"{entry} float64 reference")
        r = make_runner("numpy", entry, "float64")
        refs[entry] = np.concatenate([r.evaluate({k: a.astype(np.float64) for k, a in i.items()}, u)
                                      for i, u in batches])
        step += 1

    rows, skipped = [], []
    for backend in backends:
        runners = []
        for v in spec.variants:
            if progress:
                progress(step, steps, f"{v.entry} on {backend}: errors")
            step += 1
            try:
                runner = make_runner(backend, v.entry, "float32")
            except FxError as e:
                if backend == "numpy":
                    raise
                skipped.append({"backend": backend, "entry": v.entry, "reason": e.diagnostics[0].message})
                continue
            out = np.concatenate([runner.evaluate(i, u) for i, u in batches])
            if data is not None:
                data.setdefault("outputs", {})[(backend, v.entry)] = out
            st = error_stats(out, refs[v.reference], spec.rel_floor)
            worst = None
            if st["worst_lane"] is not None:
                lane = st["worst_lane"]
                p, i = int(point_of_lane[lane]), int(lane_in_point[lane])
                inputs, uniforms = batches[p]
                worst = {"inputs": {k: _plain(a[i]) for k, a in inputs.items()},
                         "uniforms": {k: _plain(x) for k, x in uniforms.items()},
                         "output": _plain(out[lane]), "reference": _plain(refs[v.reference][lane])}
            del st["worst_lane"]
            runners.append((v, runner, st, worst))
        # Timing: one untimed warm-up run each, then the runs round-robin over the variants, so that a slow
        # moment of a shared machine is spread over all of them instead of landing on one.
        times = {id(r): [] for _, r, _, _ in runners}
        lanes = {}
        for _, r, _, _ in runners:
            r.time(batches, 1)
        for k in range(spec.runs):
            if progress:
                progress(step, steps, f"{backend}: timing run {k + 1}/{spec.runs}")
            for _, r, _, _ in runners:
                t, lanes[id(r)] = r.time(batches, 1)
                times[id(r)].extend(t)
        step += 1
        base_time = None
        for v, r, st, worst in runners:
            per_sample = statistics.median(times[id(r)]) / lanes[id(r)]
            if v.entry == spec.reference:
                base_time = per_sample
            rows.append({"backend": backend, "entry": v.entry, "label": v.label, "reference": v.reference,
                         "dtype": r.dtype, "lanes_timed": lanes[id(r)], "runs": len(times[id(r)]),
                         "times_s": times[id(r)], "time_per_sample_s": per_sample, "speed_vs_reference": None,
                         "errors": st, "worst": worst, "device": getattr(r, "device", backend)})
        for row in rows:
            if row["backend"] == backend and base_time:
                row["speed_vs_reference"] = base_time / row["time_per_sample_s"]
    if data is not None:
        data.update(batches=batches, references=refs)
    if progress:
        progress(steps, steps, "done")
    return {"schema": SCHEMA, "spec": spec.path, "effect": spec.effect, "reference": spec.reference,
            "samples": n_total, "runs": spec.runs, "seed": spec.seed, "output": spec.output,
            "domains": {k: d.describe() for k, d in spec.inputs.items()},
            "sweep": [{k: _plain(x) for k, x in u.items()} for u in sweep],
            "backends": list(backends), "results": rows, "skipped": skipped}


def pareto(points: list) -> list:
    """Indices of (time, error) points not dominated by another (lower-or-equal in both, lower in one)."""
    front = []
    for i, (t, e) in enumerate(points):
        if not any((t2 <= t and e2 <= e) and (t2 < t or e2 < e) for j, (t2, e2) in enumerate(points) if j != i):
            front.append(i)
    return front


def make_runner_factory(effect, spec, gl_context=None):
    """(backend, entry, dtype) -> Runner, caching compiled entries."""
    from .entry import entry_inputs, find_entry
    from .runners import NumpyRunner
    cache = {}

    def make(backend, entry, dtype):
        key = (backend, entry, dtype)
        if key not in cache:
            fn = find_entry(effect, entry)
            ports = entry_inputs(fn)
            if backend == "numpy":
                cache[key] = NumpyRunner(effect, entry, dtype, spec.output, spec.components, ports=ports)
            else:
                from .gl import GLRunner
                cache[key] = GLRunner(effect, entry, spec.output, spec.components, ports=ports, size=spec.gl_size,
                                      context=gl_context)
        return cache[key]
    return make
