"""Error statistics of a float32 (or GL) output against a float64 reference: abs/rel/p99.9/ULP, NaN/Inf, worst input."""
from __future__ import annotations

# Relative error is taken over components whose |reference| >= REL_FLOOR: near an exact zero of the
# reference it measures nothing but the zero (the absolute and ULP figures cover those lanes).
REL_FLOOR = 1e-3


def as_lanes(a):
    """(N,) or (N, c) -> (N, c) float64."""
    import numpy as np
    a = np.asarray(a, dtype=np.float64)
    return a.reshape(a.shape[0], -1) if a.ndim != 1 else a[:, None]


def ulp32(ref):
    """Size of one float32 ULP at each reference value (|ref| floored at the smallest normal float32)."""
    import numpy as np
    mag = np.abs(ref).astype(np.float32)
    mag = np.maximum(mag, np.finfo(np.float32).tiny)
    mag = np.where(np.isfinite(mag), mag, np.finfo(np.float32).max)
    return np.spacing(mag).astype(np.float64)


def lane_errors(out, ref):
    """Per-lane absolute error (max over components); NaN where either side is not finite."""
    import numpy as np
    out, ref = as_lanes(out), as_lanes(ref)
    with np.errstate(invalid="ignore", over="ignore"):
        err = np.abs(out - ref)
    ok = np.isfinite(out).all(axis=1) & np.isfinite(ref).all(axis=1)
    e = np.where(ok[:, None], err, 0.0).max(axis=1)
    return np.where(ok, e, np.nan)


def error_stats(out, ref, rel_floor: float = REL_FLOOR) -> dict:
    """Statistics of `out` against `ref` over all lanes. Error figures cover lanes where both are finite;
    `nan`/`inf` count lanes whose output has a NaN/Inf component; `negative` lanes with a component < 0."""
    import numpy as np
    out, ref = as_lanes(out), as_lanes(ref)
    n = out.shape[0]
    nan_lane = np.isnan(out).any(axis=1)
    inf_lane = np.isinf(out).any(axis=1)
    with np.errstate(invalid="ignore"):
        neg_lane = (out < 0).any(axis=1)
    ref_bad = ~np.isfinite(ref).all(axis=1)
    ok = ~(nan_lane | inf_lane | ref_bad)
    res = {"lanes": int(n), "finite_lanes": int(ok.sum()), "nan": int(nan_lane.sum()), "inf": int(inf_lane.sum()),
           "negative": int(neg_lane.sum()), "reference_nonfinite": int(ref_bad.sum()),
           "max_abs": None, "max_rel": None, "p999_abs": None, "ulp_median": None, "ulp_max": None,
           "worst_lane": None}
    if not ok.any():
        return res
    o, r = out[ok], ref[ok]
    abs_c = np.abs(o - r)
    rel_c = np.where(np.abs(r) >= rel_floor, abs_c / np.maximum(np.abs(r), rel_floor), 0.0)
    ulp_c = abs_c / ulp32(r)
    abs_l, rel_l, ulp_l = abs_c.max(axis=1), rel_c.max(axis=1), ulp_c.max(axis=1)
    worst = int(np.argmax(abs_l))
    res.update(max_abs=float(abs_l.max()), max_rel=float(rel_l.max()),
               p999_abs=float(np.percentile(abs_l, 99.9)), ulp_median=float(np.median(ulp_l)),
               ulp_max=float(ulp_l.max()), worst_lane=int(np.flatnonzero(ok)[worst]))
    return res

