"""`assert_close`: shader outputs against expected values per lane, with rtol/atol or units in the last place.

A value passes where |actual - expected| <= atol + rtol * |expected|, or (with `ulp`) where the two are at most
`ulp` representable numbers apart in the actual value's dtype (the expected value rounded to it first). NaN
matches NaN and an infinity the same infinity. A lane (a row: axis 0) fails when any of its components fails;
the message shows the worst lanes, with the inputs that gave them.
"""
from __future__ import annotations


def _ordered(x, np):
    """The float values of `x` as integers in the order of the floats (so that ULP distances subtract)."""
    ints = {2: np.int16, 4: np.int32, 8: np.int64}[x.dtype.itemsize]
    i = x.view(ints).astype(np.int64)
    return np.where(i < 0, np.iinfo(ints).min - i, i)


def ulp_distance(actual, expected):
    """How many representable numbers of actual's float dtype lie between actual and expected (rounded to it)."""
    import numpy as np
    a = np.asarray(actual)
    dt = a.dtype if a.dtype.kind == "f" else np.dtype(np.float64)
    a = a.astype(dt)
    e = np.asarray(expected).astype(dt)
    a, e = np.broadcast_arrays(a, e)
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.abs(_ordered(np.ascontiguousarray(a), np) - _ordered(np.ascontiguousarray(e), np))
    return d


def _bad(actual, expected, rtol, atol, ulp, np):
    """Per element: fails the test; and how far off (in units of the allowed error) for ranking the worst."""
    a = np.asarray(actual, np.float64)
    e = np.asarray(expected, np.float64)
    a, e = np.broadcast_arrays(a, e)
    with np.errstate(invalid="ignore", over="ignore"):
        err = np.abs(a - e)
        allowed = atol + rtol * np.abs(e)
        finite = np.isfinite(a) & np.isfinite(e)  # an infinite expected value allows no error: only itself
        ok = finite & (err <= allowed)
        if ulp is not None:
            ok |= finite & (ulp_distance(actual, np.broadcast_to(np.asarray(expected), a.shape)) <= ulp)
        same_special = (np.isnan(a) & np.isnan(e)) | (np.isinf(a) & (a == e))
        ok |= same_special
        score = np.where(ok, 0.0, np.where(np.isfinite(err), err / np.where(allowed > 0, allowed, 1e-300), np.inf))
    return ~ok, score


def _largest(a, e, np) -> float:
    """The largest |actual - expected| (NaN where every difference is NaN)."""
    with np.errstate(invalid="ignore"):
        d = np.abs(a.astype(np.float64) - e)
    return float(np.nanmax(d)) if np.isfinite(d).any() or np.isinf(d).any() else float("nan")


def _lane_text(i, a, e, inputs, np):
    def fmt(v):
        return np.array2string(np.asarray(v), precision=8, separator=", ", max_line_width=200)
    parts = [f"  lane {i}: actual {fmt(a[i])}, expected {fmt(e[i])}"]
    for k, v in (inputs or {}).items():
        v = np.asarray(v)
        if v.ndim and len(v) == len(a):
            parts.append(f"      {k} = {fmt(v[i])}")
    return "\n".join(parts)


def _one(key, actual, expected, rtol, atol, ulp, inputs, worst, np):
    a = np.asarray(actual)
    e = np.asarray(expected)
    try:
        fits = np.broadcast_shapes(a.shape, e.shape) == a.shape
    except ValueError:
        fits = False
    if not fits:
        return f"{key}: actual shape {a.shape} does not match expected shape {e.shape}"
    e = np.broadcast_to(e, a.shape)
    bad, score = _bad(a, e, rtol, atol, ulp, np)
    if not bad.any():
        return None
    lanes_bad = bad.reshape(len(a), -1).any(1) if a.ndim else bad.reshape(1)
    lane_score = score.reshape(len(a), -1).max(1) if a.ndim else score.reshape(1)
    order = np.argsort(-lane_score, kind="stable")[:min(worst, int(lanes_bad.sum()))]
    crit = f"atol={atol} + rtol={rtol}*|expected|" + (f" or within {ulp} ulp" if ulp is not None else "")
    head = (f"{key}: {int(lanes_bad.sum())} of {len(lanes_bad)} lanes differ ({crit}); "
            f"max |actual - expected| = {_largest(a, e, np)!r}; worst lanes:")
    if not a.ndim:
        return f"{key}: actual {a!r}, expected {e!r} ({crit})"
    return "\n".join([head] + [_lane_text(int(i), a, e, inputs, np) for i in order])


def assert_close(actual, expected, rtol=1e-5, atol=1e-6, ulp=None, inputs=None, worst=5):
    """Raise AssertionError unless every lane of `actual` is close to `expected`. Both are arrays (lanes on axis
    0) or dicts by output (`COLOR0`); a dict `expected` checks the outputs it names. `inputs` (a dict of
    per-lane arrays, by any key) is shown for the worst lanes."""
    __tracebackhide__ = True
    import numpy as np
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            raise TypeError("expected is a dict of outputs: actual must be one too")
        missing = [k for k in expected if k not in actual]
        if missing:
            raise AssertionError(f"outputs {missing} are missing (actual has {sorted(actual)})")
        pairs = [(k, actual[k], expected[k]) for k in expected]
    else:
        pairs = [("output", actual, expected)]
    problems = [p for k, a, e in pairs if (p := _one(k, a, e, rtol, atol, ulp, inputs, worst, np))]
    if problems:
        raise AssertionError("\n".join(problems))
