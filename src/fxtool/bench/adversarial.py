"""Adversarial inputs derived from input domains (coincident, antiparallel, grazing, off-normal, ±1 ulp, zero,
denormal directions; extreme scalar uniforms) and a budgeted hill-climbing search for the largest error."""
from __future__ import annotations

from .domains import order, sample

# Scalar float uniforms also get these values (roughness 0 / tiny / denormal / huge).
UNIFORM_EXTREMES = (("zero", 0.0), ("tiny", 1e-8), ("denormal", 1e-40), ("huge", 1e20))


def _f32(a):
    import numpy as np
    return np.asarray(a, dtype=np.float64).astype(np.float32)


def _frame(normal):
    """Orthonormal tangents t1, t2 of a (float64, unit) normal."""
    import numpy as np
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(normal, helper)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(normal, t1)


def _nudge(v32, toward_larger: bool):
    """Each nonzero component moved by one float32 ulp away from (or toward) zero: length 1 ± ~1 ulp."""
    import numpy as np
    target = np.where(v32 > 0, np.inf, -np.inf) if toward_larger else np.zeros_like(v32)
    return np.where(v32 != 0, np.nextafter(v32, target.astype(np.float32)), v32).astype(np.float32)


def direction_cases(normal, rng) -> list:
    """(label, float32 direction) pairs relative to a unit normal (float64, length 3)."""
    import numpy as np
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    t1, t2 = _frame(n)
    n32 = _f32(n)
    rand = rng.standard_normal(3)
    rand = rand / np.linalg.norm(rand)
    if rand @ n < 0:
        rand = rand - 2 * (rand @ n) * n

    def unit(v):
        return _f32(v / np.linalg.norm(v))

    return [
        ("normal", n32), ("normal+1ulp", _nudge(n32, True)), ("normal-1ulp", _nudge(n32, False)),
        ("off_normal_1e-4", unit(np.cos(1e-4) * n + np.sin(1e-4) * t1)),
        ("off_normal_1e-7", unit(np.cos(1e-7) * n + np.sin(1e-7) * t1)),
        ("oblique_45", unit(n + t1)), ("grazing_t1", _f32(t1)), ("grazing_t2", _f32(t2)),
        ("grazing_-t1", _f32(-t1)), ("grazing_above_1e-8", unit(t1 + 1e-8 * n)),
        ("grazing_below_1e-8", unit(t1 - 1e-8 * n)), ("below_horizon", unit(t1 - n)), ("antinormal", _f32(-n)),
        ("zero", np.zeros(3, np.float32)), ("denormal", _f32(n * 1e-40)), ("random", unit(rand)),
    ]


NORMALS = (("z", (0.0, 0.0, 1.0)), ("tilted", (0.3, -0.5, 0.8124)), ("diagonal", (1.0, 1.0, 1.0)))


def adversarial_inputs(domains: dict, sizes: dict, rng, max_lanes: int = 20000):
    """Float32 input lanes covering the special cases of every domain, with a label per lane.
    Returns (inputs: semantic -> float32 (N, k), labels: list[str])."""

    import numpy as np
    sems = order(domains)
    if not sems:  # no varying input in a domain: one lane stands for all (bench.runners.lane_count)
        return {}, ["no varying inputs"]
    normals = [s for s in sems if domains[s].kind == "unit"]
    hemis = {s: domains[s].of for s in sems if domains[s].kind == "hemisphere"}
    # Lanes are listed as groups (count, lane(i) -> (label, {sem: value})) and only the ones kept are built:
    # the direction cases of k hemispheres over one normal are 16^k combinations (3.1 million for five).
    groups: list = []

    def other_values(fixed: dict):
        """Values for semantics that are neither the current normal nor its hemispheres."""
        out = {}
        for s in sems:
            if s in fixed:
                continue
            d = domains[s]
            if d.kind == "range":
                out[s] = np.full(sizes.get(s, 1), (d.lo + d.hi) / 2, np.float32)
            else:  # directions of another normal: its axis
                out[s] = _f32(np.array([0.0, 0.0, 1.0])[: sizes.get(s, 3)])
        return out

    def product_group(nsem, nlabel, nvec, deps, cases):
        """The lanes of one normal value against every combination of `cases` for its hemispheres `deps`, in
        itertools.product order (the last hemisphere varies fastest)."""
        def lane(i):
            combo = []
            for _ in deps:
                i, digit = divmod(i, len(cases))
                combo.append(cases[digit])
            combo.reverse()
            vals = {nsem: nvec}
            vals.update({s: c[1] for s, c in zip(deps, combo)})
            label = ", ".join([f"{nsem}={nlabel}"] + [f"{s}={c[0]}" for s, c in zip(deps, combo)])
            vals.update(other_values(vals))
            return label, vals
        groups.append((len(cases) ** len(deps), lane))

    for nsem in normals or [None]:
        deps = [s for s, of in hemis.items() if of == nsem]
        if nsem is None:
            break
        for nlabel, nvec in NORMALS:
            nvec = np.asarray(nvec) / np.linalg.norm(nvec)
            product_group(nsem, nlabel, _f32(nvec), deps, direction_cases(nvec, rng))
        # degenerate normals against a few directions
        base = direction_cases(np.array([0.0, 0.0, 1.0]), rng)
        few = [c for c in base if c[0] in ("normal", "oblique_45", "grazing_t1", "random")]
        for nlabel, nvec in (("zero", np.zeros(3, np.float32)), ("denormal", _f32([0, 0, 1e-40])),
                             ("1+1ulp", _nudge(_f32([0, 0, 1.0]), True)), ("1-1ulp", _nudge(_f32([0, 0, 1.0]), False))):
            product_group(nsem, nlabel, nvec, deps, few)
    # scalar ranges: end points, midpoint, zero/tiny/denormal when inside
    for s in sems:
        d = domains[s]
        if d.kind != "range":
            continue
        for lab, x in (("lo", d.lo), ("hi", d.hi), ("mid", (d.lo + d.hi) / 2), ("zero", 0.0), ("tiny", 1e-8),
                       ("denormal", 1e-40)):
            if d.lo <= x <= d.hi:
                vals = {s: np.full(sizes.get(s, 1), x, np.float32)}
                vals.update(other_values(vals))
                groups.append((1, lambda i, lane=(f"{s}={lab}", vals): lane))
    total = sum(count for count, _ in groups)
    if not total:
        return {s: np.zeros((0, sizes.get(s, 3)), np.float32) for s in sems}, []
    pick = sorted(rng.choice(total, max_lanes, replace=False)) if total > max_lanes else range(total)
    lanes, first, g = [], 0, 0  # walk the groups along the sorted picks
    for i in pick:
        while i >= first + groups[g][0]:
            first += groups[g][0]
            g += 1
        lanes.append(groups[g][1](int(i) - first))
    inputs = {s: np.stack([np.asarray(v[s], np.float32).reshape(-1)[: sizes.get(s, 3)] for _, v in lanes])
              for s in sems}
    return inputs, [lab for lab, _ in lanes]


def uniform_cases(sweep: list, scalar_names) -> list:
    """(label, uniforms) batches: every sweep point, then each float scalar uniform at its extremes."""
    out = [(", ".join(f"{k}={_show(v)}" for k, v in u.items()) or "defaults", u) for u in sweep]
    base = sweep[0] if sweep else {}
    for name in scalar_names:
        for lab, x in UNIFORM_EXTREMES:
            u = dict(base)
            u[name] = x
            out.append((f"{name}={lab} ({x:g})", u))
    return out


def _show(v):
    """A uniform's value as a label: a number, or its components (a matrix's row by row) in brackets."""
    import numpy as np
    a = np.asarray(v, dtype=np.float64)
    if a.ndim == 0:
        return f"{float(a):g}"
    return "[" + ", ".join(f"{x:g}" for x in a.ravel().tolist()) + "]"


def random_inputs(domains: dict, sizes: dict, n: int, rng) -> dict:
    """n random lanes from the domains, rounded to float32 (the reference then sees the same values)."""
    return {s: _f32(a) for s, a in sample(domains, sizes, n, rng).items()}


def perturb(inputs: dict, domains: dict, sizes: dict, rng, scale) -> dict:
    """One random step per lane: each semantic moves with probability 1/2 (at least one moves) by about `scale`
    (per lane, (N, 1)); directions are renormalised, hemispheres reflected above their normal."""
    import numpy as np
    sems = order(domains)
    n = len(next(iter(inputs.values()))) if inputs else 0
    moves = rng.random((n, len(sems))) < 0.5
    moves[np.arange(n), rng.integers(0, len(sems), n)] = True
    scale = scale * np.exp(rng.standard_normal((n, 1)))
    out = {}
    for j, s in enumerate(sems):
        d, x = domains[s], inputs[s].astype(np.float64)
        m = moves[:, j:j + 1]
        if d.kind == "range":
            y = np.clip(x + scale * (d.hi - d.lo) * rng.standard_normal(x.shape), d.lo, d.hi)
        else:
            y = x + scale * rng.standard_normal(x.shape)
            length = np.linalg.norm(y, axis=1, keepdims=True)
            y = np.where(length > 0, y / np.where(length > 0, length, 1), y)
            if d.kind == "hemisphere":
                nrm = out[d.of].astype(np.float64)[:, : x.shape[1]]
                nl = np.linalg.norm(nrm, axis=1, keepdims=True)
                nrm = nrm / np.where(nl > 0, nl, 1)
                side = np.sum(y * nrm, axis=1, keepdims=True)
                y = np.where(side < 0, y - 2 * side * nrm, y)
        out[s] = np.where(m, y, x).astype(np.float32)
    return out


def search_objective(err):
    """Errors for climbing: NaN/Inf outputs (err = +inf) rank first; undefined lanes (err NaN) last."""
    import numpy as np
    return np.where(np.isnan(err), -1.0, err)


def climb(error_of, domains: dict, sizes: dict, budget: int, rng, start: dict = None, population: int = 16):
    """Budgeted hill climbing toward the largest error. `error_of(inputs32) -> per-lane error` (float64; +inf for a
    non-finite output where the reference is finite, NaN where undefined). A quarter of the budget seeds the
    population (random lanes plus `start`), the rest climbs: each step perturbs every member with its own step
    size (doubled after a success, shrunk after a failure: a (1+1) evolution strategy per member) and keeps
    improvements. Returns (inputs32 of the final population, their errors, evaluations used)."""
    import numpy as np
    if budget <= 0:
        return {s: np.zeros((0, sizes.get(s, 3)), np.float32) for s in order(domains)}, np.zeros(0), 0
    population = min(population, budget)
    seed_n = max(population, budget // 4)
    seed = random_inputs(domains, sizes, seed_n, rng)
    if start:
        seed = {s: np.concatenate([start[s].astype(np.float32), seed[s]]) for s in seed}
    err = search_objective(error_of(seed))
    used = len(err)
    keep = np.argsort(-err, kind="stable")[:population]
    pop = {s: a[keep] for s, a in seed.items()}
    perr = err[keep]
    step = np.full((len(perr), 1), 0.1)
    while used + len(perr) <= budget:
        cand = perturb(pop, domains, sizes, rng, step)
        cerr = search_objective(error_of(cand))
        used += len(cerr)
        better = cerr > perr
        step = np.clip(np.where(better[:, None], step * 2.0, step * 0.75), 1e-12, 0.5)
        for s in pop:
            pop[s] = np.where(better[:, None], cand[s], pop[s])
        perr = np.where(better, cerr, perr)
    order_ = np.argsort(-perr, kind="stable")
    return {s: a[order_] for s, a in pop.items()}, perr[order_], used
