"""Input domains of a benchmark spec (`unit`, `hemisphere:<semantic>`, scalar ranges) and their random samplers."""
from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Span, error
from ..codes import E_DOMAIN


@dataclass(frozen=True)
class Domain:
    """kind: "unit" (uniform on the sphere), "hemisphere" (unit, dot(v, of) >= 0), "range" (uniform in [lo, hi])."""
    kind: str
    of: str = ""  # hemisphere: the semantic of the normal
    lo: float = 0.0
    hi: float = 1.0

    def describe(self) -> str:
        if self.kind == "hemisphere":
            return f"hemisphere:{self.of}"
        if self.kind == "range":
            return f"[{self.lo!r}, {self.hi!r}]"
        return self.kind


def parse_domain(value, where: str, span: Span) -> Domain:
    """`"unit"`, `"hemisphere:TEXCOORD0"`, `[lo, hi]` or `"range:lo:hi"`; FxError (E0801) otherwise."""
    def bad(msg):
        return error(E_DOMAIN, f"{where}: {msg}", span)
    if isinstance(value, list):
        if len(value) != 2 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            raise bad("a range is a list of two numbers [lo, hi]")
        lo, hi = float(value[0]), float(value[1])
        if not lo <= hi:
            raise bad(f"empty range [{lo}, {hi}]")
        return Domain("range", lo=lo, hi=hi)
    if not isinstance(value, str):
        raise bad("a domain is \"unit\", \"hemisphere:<semantic>\" or [lo, hi]")
    v = value.strip()
    if v == "unit":
        return Domain("unit")
    if v.startswith("hemisphere:"):
        of = v.split(":", 1)[1].strip().upper()
        if not of:
            raise bad("hemisphere needs the semantic of its normal, e.g. hemisphere:TEXCOORD0")
        if of[-1:].isalpha():
            of += "0"
        return Domain("hemisphere", of=of)
    if v.startswith("range:"):
        parts = v.split(":")
        try:
            if len(parts) != 3:
                raise ValueError
            lo, hi = float(parts[1]), float(parts[2])
        except ValueError:
            raise bad(f"bad range '{v}' (range:lo:hi)") from None
        return parse_domain([lo, hi], where, span)
    raise bad(f"unknown domain '{value}' (use unit, hemisphere:<semantic> or [lo, hi])")


def order(domains: dict) -> list:
    """Semantics in an order where each hemisphere comes after its normal; FxError on a missing or cyclic normal."""
    out, state = [], {}

    def visit(sem, chain):
        if state.get(sem) == 2:
            return
        if state.get(sem) == 1:
            raise error(E_DOMAIN, f"domains: cyclic hemisphere normals {' -> '.join(chain + [sem])}")
        state[sem] = 1
        d = domains[sem]
        if d.kind == "hemisphere":
            if d.of not in domains:
                raise error(E_DOMAIN, f"domains: {sem} is a hemisphere of {d.of}, which has no domain")
            visit(d.of, chain + [sem])
        state[sem] = 2
        out.append(sem)

    for s in domains:
        visit(s, [])
    return out


def unit_vectors(rng, n: int, k: int = 3):
    """n directions uniform on the unit sphere in k dimensions (float64)."""
    import numpy as np
    v = rng.standard_normal((n, k))
    length = np.linalg.norm(v, axis=1, keepdims=True)
    length[length == 0] = 1.0
    return v / length


def sample(domains: dict, sizes: dict, n: int, rng) -> dict:
    """Draw n lanes for every semantic (float64 arrays of shape (n, size)); sizes maps semantic -> components."""
    import numpy as np
    out = {}
    for sem in order(domains):
        d, k = domains[sem], sizes.get(sem, 3)
        if d.kind == "range":
            out[sem] = rng.uniform(d.lo, d.hi, (n, k))
        elif d.kind == "unit":
            out[sem] = unit_vectors(rng, n, k)
        else:
            normal = out[d.of][:, :k]
            normal = normal / np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
            v = unit_vectors(rng, n, k)
            side = np.sum(v * normal, axis=1, keepdims=True)
            out[sem] = np.where(side < 0, v - 2 * side * normal, v)  # reflect the lower half up
    return out
