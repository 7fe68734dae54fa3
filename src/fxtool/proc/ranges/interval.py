"""Intervals with bounds on a vector's length (`Range`), and the bound arithmetic the range analysis uses."""
from __future__ import annotations

import math
from dataclasses import dataclass

INF = math.inf


@dataclass(slots=True)
class Range:
    """Treated as immutable (not frozen only because frozen dataclasses construct slowly)."""
    lo: float = -INF
    hi: float = INF
    top: bool = False
    len_lo: float = 0.0  # bounds on the Euclidean length (vectors; for scalars |x|)
    len_hi: float = INF
    zero_if_unknown: bool = False  # 0 is reached only where an unknown input is exactly 0 (`x * x`, `dot(v, v)`)

    @property
    def unit(self) -> bool:
        return self.len_lo == 1.0 and self.len_hi == 1.0 and not self.top

    def contains(self, x: float) -> bool:
        return self.lo <= x <= self.hi

    def __str__(self) -> str:
        return f"[{_num(self.lo)}, {_num(self.hi)}]"


def _num(x: float) -> str:
    if x == INF:
        return "inf"
    if x == -INF:
        return "-inf"
    return f"{x:.6g}"


TOP = Range(top=True)
BOOLS = Range(0.0, 1.0)


def abs_bounds(lo: float, hi: float) -> tuple:
    if lo <= 0 <= hi:
        return 0.0, max(-lo, hi)
    a, b = abs(lo), abs(hi)
    return min(a, b), max(a, b)


def scalar(lo: float, hi: float, top: bool = False) -> Range:
    if math.isnan(lo) or math.isnan(hi):
        return TOP
    a, b = abs_bounds(lo, hi)
    return Range(lo, hi, top, a, b)


def vec(lo: float, hi: float, n: int, top: bool = False, len_lo: float = 0.0, len_hi: float = INF) -> Range:
    """A vector of n components in [lo, hi], intersected with the given length bounds."""
    if math.isnan(lo) or math.isnan(hi):
        return TOP
    a, b = abs_bounds(lo, hi)
    r = math.sqrt(n)
    return Range(lo, hi, top, max(len_lo, a * r if a > 0 else 0.0), min(len_hi, b * r))


def mul(a: float, b: float) -> float:
    if (a == 0 and math.isinf(b)) or (b == 0 and math.isinf(a)):
        return 0.0
    return a * b


def product_bounds(a: Range, b: Range) -> tuple:
    ps = [mul(x, y) for x in (a.lo, a.hi) for y in (b.lo, b.hi)]
    return min(ps), max(ps)


def zero_if(r: Range, flag: bool) -> Range:
    if not flag or r.top:
        return r
    return Range(r.lo, r.hi, False, r.len_lo, r.len_hi, True)
