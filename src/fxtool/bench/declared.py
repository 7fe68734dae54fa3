"""The domain an entry is meant to receive (from the spec, annotations, names or a default), and lane membership.

`fxtool stress` searches beyond it on purpose (zero and denormal directions, 1e20 uniforms); every finding is
then marked inside or outside this declared domain, so that a CI gate (`--fail-on`) judges only what a shader
can receive. Each input's and uniform's domain comes from the first of:

1. the spec: `[inputs]` for inputs; for a uniform, the range of its `[uniforms]` sweep ([min, max] over every
   value and component);
2. annotations (uniforms): `UIMin`/`UIMax` (a missing side takes the default bound), `UIWidget = "Color"`
   gives [0, 1];
3. the naming convention: a vector whose name says direction or normal (its last word before the space
   suffix is `normal`, `dir`, `direction`, `light`, `view`, `eye`, `half`, `tangent`, `binormal` or
   `bitangent`: `normal_world`, `dir_to_light_world`) is a unit vector;
4. the default: every component in [-DEFAULT_BOUND, DEFAULT_BOUND].
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .domains import Domain

DEFAULT_BOUND = 1e4
UNIT_TOLERANCE = 1e-5  # |length - 1| and how far below a hemisphere's horizon: float32 rounding is ~1e-7
DIRECTION_WORDS = frozenset(["normal", "dir", "direction", "light", "view", "eye", "half", "tangent", "binormal",
                             "bitangent"])


@dataclass
class Declared:
    """semantic -> (Domain, source) for inputs, uniform name -> (Domain, source); source is "spec",
    "annotation", "name" or "default"."""
    inputs: dict = field(default_factory=dict)
    uniforms: dict = field(default_factory=dict)

    def describe(self) -> dict:
        return {"inputs": {k: {"domain": d.describe(), "source": s} for k, (d, s) in self.inputs.items()},
                "uniforms": {k: {"domain": d.describe(), "source": s} for k, (d, s) in self.uniforms.items()}}

    def lanes_inside(self, inputs: dict, uniforms: dict, n: int):
        """Per lane (bool array of n): every input and uniform inside its domain."""
        import numpy as np
        mask = np.ones(n, bool)
        for name, (d, _) in self.uniforms.items():
            if name in uniforms and not _inside(d, np.asarray(uniforms[name], np.float64).reshape(1, -1), {}).all():
                return np.zeros(n, bool)
        values = {k: np.asarray(v, np.float64).reshape(n, -1) for k, v in inputs.items()}
        for sem, (d, _) in self.inputs.items():
            if sem in values:
                mask &= _inside(d, values[sem], values)
        return mask


def _inside(d: Domain, v, others: dict):
    import numpy as np
    with np.errstate(invalid="ignore", over="ignore"):
        if d.kind == "range":
            return ((v >= d.lo) & (v <= d.hi)).all(axis=1)
        length = np.linalg.norm(v, axis=1)
        ok = np.abs(length - 1.0) <= UNIT_TOLERANCE
        if d.kind == "hemisphere" and d.of in others:
            normal = others[d.of][:, : v.shape[1]]
            nl = np.linalg.norm(normal, axis=1)
            side = np.sum(v * normal, axis=1) / np.where(nl > 0, nl, 1.0)
            ok &= side >= -UNIT_TOLERANCE
        return ok


def is_direction_name(name: str) -> bool:
    """`input.normal_world`, `dir_to_light_world`, `lightDir` name directions; `light_pos_world` does not."""
    from ..lint.naming import tokens
    from ..proc.spaces import DEFAULT_SPACES
    words = tokens(name.rsplit(".", 1)[-1])
    while len(words) > 1 and words[-1] in DEFAULT_SPACES:  # `view` alone is a direction
        words.pop()
    return bool(words) and words[-1] in DIRECTION_WORDS


DEFAULT = Domain("range", lo=-DEFAULT_BOUND, hi=DEFAULT_BOUND)


def _annotated(var):
    """The Domain that a uniform's UIMin/UIMax/UIWidget annotations give, or None."""
    notes = {a.name.lower(): a.value for a in var.annotations}
    widget = notes.get("uiwidget")
    if isinstance(widget, str) and widget.strip().lower() in ("color", "colour"):
        return Domain("range", lo=0.0, hi=1.0)
    lo, hi = notes.get("uimin"), notes.get("uimax")
    num = lambda x: isinstance(x, (int, float)) and not isinstance(x, bool)  # noqa: E731
    if not (num(lo) or num(hi)):
        return None
    lo = float(lo) if num(lo) else -DEFAULT_BOUND
    hi = float(hi) if num(hi) else DEFAULT_BOUND
    return Domain("range", lo=min(lo, hi), hi=max(lo, hi))


def declared_domains(ports, uniform_vars, spec=None) -> Declared:
    """The declared domain of an entry's inputs (`ports`, from bench.entry.entry_inputs) and of the uniforms
    it reads (`uniform_vars`, Variables), by the rules in this module's docstring."""
    out = Declared()
    spec_inputs = spec.inputs if spec is not None else {}
    for p in ports:
        if p.semantic in ("POSITION0", "VPOS0"):
            continue
        if p.semantic in spec_inputs:
            out.inputs[p.semantic] = (spec_inputs[p.semantic], "spec")
        elif p.size > 1 and is_direction_name(p.name):
            out.inputs[p.semantic] = (Domain("unit"), "name")
        else:
            out.inputs[p.semantic] = (DEFAULT, "default")
    sweeps = spec.uniforms if spec is not None else {}
    for var in uniform_vars:
        size = getattr(var.type, "components", 1)
        if var.name in sweeps:
            flat = [float(x) for v in sweeps[var.name] for x in (v if isinstance(v, list) else [v])]
            out.uniforms[var.name] = (Domain("range", lo=min(flat), hi=max(flat)), "spec")
            continue
        d = _annotated(var)
        if d is not None:
            out.uniforms[var.name] = (d, "annotation")
        elif size > 1 and is_direction_name(var.name):
            out.uniforms[var.name] = (Domain("unit"), "name")
        else:
            out.uniforms[var.name] = (DEFAULT, "default")
    return out
