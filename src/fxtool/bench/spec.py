"""The benchmark/stress spec (TOML): effect, reference and variant entries, input domains, uniform sweeps, sizes."""
from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field

from ..diagnostics import FxError, Span, error
from .domains import order, parse_domain
from ..codes import E_BENCH_SPEC

DEFAULT_SAMPLES = 1_000_000
DEFAULT_RUNS = 5


@dataclass
class Variant:
    entry: str
    reference: str  # the entry whose float64 evaluation is this variant's exact reference
    label: str = ""


@dataclass
class Spec:
    path: str
    effect: str  # path of the .fx file (relative paths are relative to the spec)
    reference: str
    variants: list  # list[Variant] (the reference first)
    inputs: dict  # semantic -> Domain
    uniforms: dict  # name -> list of values (sweep); a single value is a one-point sweep
    samples: int = DEFAULT_SAMPLES
    runs: int = DEFAULT_RUNS
    seed: int = 1
    output: str = "COLOR0"
    components: int = 0  # compare the first n components of the output (0 = all)
    rel_floor: float = 1e-3
    gl_size: int = 2048
    defines: dict = field(default_factory=dict)

    def sweep(self) -> list:
        """Every combination of the uniform sweeps, as dicts name -> value."""
        names = list(self.uniforms)
        return [dict(zip(names, combo)) for combo in itertools.product(*(self.uniforms[n] for n in names))] or [{}]


def _err(path: str, msg: str) -> FxError:
    return error(E_BENCH_SPEC, msg, Span(path, 1, 1))


def load_spec(path: str) -> Spec:
    from ..tomlfile import TOMLDecodeError, loads
    try:
        with open(path, "rb") as f:
            data = loads(f.read().decode("utf-8"))
    except OSError as e:
        raise _err(path, f"cannot read spec: {e.strerror or e}") from None
    except (TOMLDecodeError, UnicodeDecodeError) as e:
        raise _err(path, f"spec is not valid TOML: {e}") from None
    return parse_spec(data, path)


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _uniform_values(name, v, path):
    """A sweep: a list of values (numbers or number lists); a bare number is one value. A flat list for a
    vector uniform of that length is one value (resolved against the uniform's type in `entry.bind_uniforms`)."""
    if _number(v):
        return [float(v)]
    if isinstance(v, list) and v and all(_number(x) or (isinstance(x, list) and x and all(_number(y) for y in x))
                                         for x in v):
        return [float(x) if _number(x) else [float(y) for y in x] for x in v]
    raise _err(path, f"uniforms.{name}: a sweep is a list of numbers or of number lists (vectors)")


def parse_spec(data: dict, path: str = "<spec>") -> Spec:
    known = {"effect", "reference", "variants", "inputs", "uniforms", "samples", "runs", "seed", "output",
             "components", "rel_floor", "gl_size", "defines"}
    extra = sorted(set(data) - known)
    if extra:
        raise _err(path, f"unknown spec key(s): {', '.join(extra)}")
    effect = data.get("effect")
    if not isinstance(effect, str) or not effect:
        raise _err(path, "spec needs `effect = \"file.fx\"`")
    if not os.path.isabs(effect):
        effect = os.path.join(os.path.dirname(os.path.abspath(path)) if path != "<spec>" else os.getcwd(), effect)
    ref = data.get("reference")
    if not isinstance(ref, str) or not ref:
        raise _err(path, "spec needs `reference = \"entry\"` (evaluated in float64)")
    variants = [Variant(ref, ref)]
    raw = data.get("variants", [])
    if not isinstance(raw, list):
        raise _err(path, "`variants` is a list of entry names or of [[variants]] tables")
    for i, v in enumerate(raw):
        if isinstance(v, str):
            v = {"entry": v}
        if not isinstance(v, dict) or not isinstance(v.get("entry"), str):
            raise _err(path, f"variants[{i}] needs an `entry`")
        bad = sorted(set(v) - {"entry", "reference", "label"})
        if bad:
            raise _err(path, f"variants[{i}]: unknown key(s) {', '.join(bad)}")
        if v["entry"] == ref and v.get("reference", ref) == ref:
            continue
        variants.append(Variant(v["entry"], str(v.get("reference", ref)), str(v.get("label", ""))))
    span = Span(path, 1, 1)
    inputs_raw = data.get("inputs", {})
    if not isinstance(inputs_raw, dict):
        raise _err(path, "`[inputs]` maps semantics to domains")
    inputs = {}
    for sem, dv in inputs_raw.items():
        key = sem.upper() + ("0" if sem[-1:].isalpha() else "")
        inputs[key] = parse_domain(dv, f"inputs.{sem}", span)
    order(inputs)  # validates hemisphere references
    uniforms_raw = data.get("uniforms", {})
    if not isinstance(uniforms_raw, dict):
        raise _err(path, "`[uniforms]` maps uniform names to sweeps")
    uniforms = {k: _uniform_values(k, v, path) for k, v in uniforms_raw.items()}
    ints = {}
    for k, lo in (("samples", 1), ("runs", 1), ("seed", 0), ("components", 0), ("gl_size", 1)):
        v = data.get(k)
        if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < lo):
            raise _err(path, f"`{k}` must be an integer >= {lo}")
        ints[k] = v
    rel_floor = data.get("rel_floor", 1e-3)
    if not _number(rel_floor) or rel_floor <= 0:
        raise _err(path, "`rel_floor` must be a positive number")
    defines = data.get("defines", {})
    if not isinstance(defines, dict):
        raise _err(path, "`[defines]` maps macro names to values")
    output = data.get("output", "COLOR0")
    if not isinstance(output, str):
        raise _err(path, "`output` is an output key such as \"COLOR0\"")
    return Spec(path=path, effect=effect, reference=ref, variants=variants, inputs=inputs, uniforms=uniforms,
                samples=ints["samples"] or DEFAULT_SAMPLES, runs=ints["runs"] or DEFAULT_RUNS,
                seed=ints["seed"] if ints["seed"] is not None else 1, output=output.upper(),
                components=ints["components"] or 0, rel_floor=float(rel_floor), gl_size=ints["gl_size"] or 2048,
                defines={str(k): str(v) for k, v in defines.items()})
