"""Hypothesis strategies for a compiled entry's inputs and uniforms over its declared stress domains.

The domains are those `fxtool stress` judges findings by (fxtool.bench.declared): UIMin/UIMax and colour
widgets for uniforms, unit vectors for inputs and uniforms whose names say direction or normal, else
[-1e4, 1e4]; `domains=` overrides any of them by semantic or name ("unit", "hemisphere:TEXCOORD0", [lo, hi]).
Values are drawn in the shader's dtype, so a float64 reference sees exactly what the shader saw:

    @given(strategies.arguments(ps))
    def test_never_nan(args):
        assert np.isfinite(ps(*args)["COLOR0"]).all()
"""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from ..bench.declared import declared_domains
from ..bench.domains import Domain, order, parse_domain
from ..bench.entry import entry_inputs, entry_uniforms
from ..diagnostics import Span
from ..ir.types import NumericType

__all__ = ["arguments", "inputs", "uniforms", "domains_of"]


def _parse(value, where):
    return value if isinstance(value, Domain) else parse_domain(value, where, Span("<strategies>", 1, 1))


def _uniform_vars(shader):
    fn, effect = shader.function, shader.effect
    out = list(entry_uniforms(effect, fn))
    out += [p for p in fn.params if "uniform" in p.storage and isinstance(p.type, NumericType)]
    return out


def domains_of(shader, domains=None):
    """(inputs: semantic -> (Domain, components), uniforms: name -> (Domain, variable)) of a compiled entry."""
    if getattr(shader, "function", None) is None:
        raise TypeError("strategies need a shader from effect.compile_numpy / fxtool.back.numpy.compile_entry")
    ports = [p for p in entry_inputs(shader.function, shader.stage) if p.semantic not in ("POSITION0", "VPOS0")
             or shader.stage == "vertex"]
    variables = _uniform_vars(shader)
    declared = declared_domains(ports, variables)
    given = dict(domains or {})
    by_name = {}
    for p in ports:
        by_name.update({p.semantic: p.semantic, p.name: p.semantic, p.name.rsplit(".", 1)[-1]: p.semantic})
    ins = {}
    for p in ports:
        d = declared.inputs.get(p.semantic, (Domain("range", lo=-1e4, hi=1e4), ""))[0]
        for key in (p.semantic, p.name, p.name.rsplit(".", 1)[-1]):
            if key in given:
                value = given[key]
                if isinstance(value, str) and value.startswith("hemisphere:"):  # its normal by name too
                    of = value.split(":", 1)[1].strip()
                    value = f"hemisphere:{by_name.get(of, of)}"
                d = _parse(value, key)
        ins[p.semantic] = (d, p.size)
    unis = {}
    for v in variables:
        d = _parse(given[v.name], v.name) if v.name in given else declared.uniforms[v.name][0]
        unis[v.name] = (d, v)
    return ins, unis


def _floats(lo, hi, dtype):
    width = 64 if np.dtype(dtype) == np.float64 else 32
    lo, hi = max(lo, -3.0e38), min(hi, 3.0e38)
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, width=width)


def _unit(k, dtype):
    comps = st.lists(st.floats(-1.0, 1.0, allow_nan=False, width=32), min_size=k, max_size=k)

    def normed(c):
        v = np.asarray(c, np.float64)
        return (v / np.linalg.norm(v)).astype(dtype)
    return comps.filter(lambda c: np.linalg.norm(np.asarray(c, np.float64)) > 1e-3).map(normed)


def _vector(d, k, dtype):
    if d.kind == "range":
        return st.lists(_floats(d.lo, d.hi, dtype), min_size=k, max_size=k).map(lambda c: np.asarray(c, dtype))
    return _unit(k, dtype)


@st.composite
def _inputs(draw, ins, lanes, dtype):
    n = draw(st.integers(lanes[0], lanes[1])) if isinstance(lanes, tuple) else int(lanes)
    domains = {s: d for s, (d, _) in ins.items()}
    out = {}
    for sem in order(domains):
        d, k = ins[sem]
        rows = np.stack([draw(_vector(d, k, dtype)) for _ in range(n)]) if n else np.zeros((0, k), dtype)
        if d.kind == "hemisphere":
            normal = out[d.of][:, :k].astype(np.float64)
            side = np.sum(rows * normal, axis=1, keepdims=True)
            rows = np.where(side < 0, -rows, rows).astype(dtype)  # the lower half turned up
        out[sem] = rows
    return out


def inputs(shader, lanes=(1, 8), domains=None):
    """Dicts of the entry's varying inputs by semantic, (N, k) arrays of the shader's dtype, N in `lanes` (an
    int, or a (min, max) range), every lane inside its domain."""
    ins, _ = domains_of(shader, domains)
    return _inputs(ins, lanes, shader.dtype)


def _uniform_value(d, var, dtype):
    t = var.type
    shape = (t.rows, t.cols) if t.is_matrix else (t.cols,) if t.is_vector else ()
    k = int(np.prod(shape)) if shape else 1
    if t.base == "bool":
        return st.lists(st.booleans(), min_size=k, max_size=k).map(lambda c: np.asarray(c).reshape(shape))
    lo, hi = (d.lo, d.hi) if d.kind == "range" else (-1.0, 1.0)
    if t.base in ("int", "uint"):
        low = int(np.ceil(max(lo, -2 ** 24 if t.base == "int" else 0)))
        ints = st.integers(low, max(int(np.floor(min(hi, 2 ** 24))), low))
        return st.lists(ints, min_size=k, max_size=k).map(lambda c: np.asarray(c, dtype).reshape(shape))
    values = _vector(d, k, dtype) if d.kind != "range" or k > 1 else _floats(lo, hi, dtype)
    return values.map(lambda v: np.asarray(v, dtype).reshape(shape))


def uniforms(shader, domains=None):
    """Dicts of the numeric uniforms the entry reads (globals and its uniform parameters) by name, each inside
    its domain."""
    _, unis = domains_of(shader, domains)
    return st.fixed_dictionaries({name: _uniform_value(d, v, shader.dtype) for name, (d, v) in unis.items()})


def arguments(shader, lanes=(1, 8), domains=None):
    """(inputs, uniforms) tuples: `shader(*args)` runs the entry on them."""
    return st.tuples(inputs(shader, lanes, domains), uniforms(shader, domains))
