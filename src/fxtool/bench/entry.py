"""An entry point's varying inputs and uniforms as the benchmark sees them, and runners that evaluate it."""
from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Span, error
from ..ir import nodes as N
from ..ir.types import NumericType
from ..proc import select
from ..proc.interface import d3d9_registers, interface
from ..codes import E_BENCH_ENTRY, E_BENCH_UNIFORM


@dataclass
class Port:
    semantic: str  # "TEXCOORD0"
    size: int  # components (1 for scalars)
    name: str  # `input.normal_world`
    span: Span


def find_entry(effect: N.Effect, name: str) -> N.Function:
    return select.find_entry(effect, name, E_BENCH_ENTRY)


def entry_inputs(fn: N.Function, stage: str = "pixel", pack_matrix: str = "column_major") -> list:
    """The varying inputs of an entry (parameters and struct fields with semantics), in declaration order; an
    array or a matrix as the D3D9 registers the NumPy backend binds it from (one port per element, register)."""
    slots = d3d9_registers(interface(fn, stage).inputs, pack_matrix, matrices=True)
    return [Port(s.semantic, s.type.components, s.path, s.span) for s in slots
            if s.sem is not None and isinstance(s.type, NumericType)]


def entry_uniforms(effect: N.Effect, fn: N.Function) -> list:
    """The uniform globals an entry reads (numeric only), in declaration order."""
    from ..proc.reach import reach
    return [g for g in reach(effect, [fn]).globals if g.is_uniform and isinstance(g.type, NumericType)]


def default_value(var: N.Variable):
    """The initializer's constant value of a uniform, or None."""
    from ..proc.constfold import const_value
    if var.init is None:
        return None
    try:
        v = const_value(var.init)
    except Exception:  # a non-constant initializer (preshader) has no default here
        return None
    return v


def _shape_value(var: N.Variable, value, where: str):
    import numpy as np
    t = var.type
    a = np.asarray(value, dtype=np.float64)
    k = t.components
    if a.size == 1 and k > 1:
        a = np.full(k, float(a.reshape(-1)[0]))
    if a.size != k:
        raise error(E_BENCH_UNIFORM, f"{where}: '{var.name}' is {t} ({k} components), got {a.size} value(s)",
                                  var.span)
    return a.reshape((t.rows, t.cols) if t.is_matrix else (k,) if k > 1 else ())


def bind_sweep(effect: N.Effect, fns: list, spec_uniforms: dict) -> list:
    """The uniform sweep as a list of dicts name -> float64 array shaped like the uniform, covering every
    uniform the functions read (unspecified ones take their initializer, else zeros)."""
    import itertools

    import numpy as np
    used = {}
    for fn in fns:
        for g in entry_uniforms(effect, fn):
            used.setdefault(g.name, g)
    sweeps = {}
    for name, values in spec_uniforms.items():
        var = used.get(name) or effect.global_(name)
        if var is None or not var.is_uniform:
            raise error(E_BENCH_UNIFORM, f"uniforms: no uniform '{name}' in {effect.filename}",
                                      Span(effect.filename, 1, 1))
        if not isinstance(var.type, NumericType):
            raise error(E_BENCH_UNIFORM, f"uniforms: '{name}' is not numeric ({var.type})", var.span)
        k = var.type.components
        if k > 1 and len(values) == k and all(isinstance(v, float) for v in values):
            values = [values]  # `albedo = [0.8, 0.8, 0.8]`: one vector, not a sweep of scalars
        sweeps[name] = [_shape_value(var, v, f"uniforms.{name}") for v in values]
    for name, var in used.items():
        if name not in sweeps:
            d = default_value(var)
            sweeps[name] = [_shape_value(var, d, f"uniform {name}") if d is not None
                            else np.zeros(_shape_value(var, 0.0, "").shape)]
    names = list(sweeps)
    return [dict(zip(names, c)) for c in itertools.product(*(sweeps[n] for n in names))] or [{}]


def scalar_float_uniforms(effect: N.Effect, fn: N.Function) -> list:
    return [g.name for g in entry_uniforms(effect, fn) if g.type.is_scalar and g.type.is_float]
