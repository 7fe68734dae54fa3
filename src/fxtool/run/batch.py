"""A complete random batch for an entry point, read off the typed model: every varying input by semantic, every
uniform and every texture the entry reaches (docs/numpy.md's calling convention), for robustness runs."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..bench.entry import entry_inputs
from ..ir.types import ArrayType, NumericType, SamplerType, StructType
from ..proc.interface import interface
from ..proc.reach import reach


@dataclass
class Batch:
    inputs: dict = field(default_factory=dict)  # semantic key -> (N, k) array
    uniforms: dict = field(default_factory=dict)  # HLSL name -> value
    textures: dict = field(default_factory=dict)  # sampler name -> (…, 4) array
    n: int = 0
    # the names a caller may leave out without a ValueError: uniforms with an initializer, POSITION of a pixel shader
    optional: set = field(default_factory=set)


def _value(t, rng):
    if isinstance(t, NumericType):
        shape = (t.rows, t.cols) if t.is_matrix else (t.cols,) if t.is_vector else ()
        if t.base == "bool":
            return rng.random(shape) < 0.5
        if t.base in ("int", "uint"):
            return rng.integers(0, 4, shape)
        return rng.uniform(-1.0, 1.0, shape)
    if isinstance(t, ArrayType):
        if isinstance(t.elem, NumericType):
            return np.stack([_value(t.elem, rng) for _ in range(t.size)])
        return [_value(t.elem, rng) for _ in range(t.size)]
    if isinstance(t, StructType):
        return {f.name: _value(f.type, rng) for f in t.fields}
    return None


_TEXTURE_SHAPE = {"1D": (4,), "2D": (4, 4), "3D": (3, 4, 4), "CUBE": (6, 4, 4)}


def random_batch(effect, fn, stage, n=4, binding=None, seed=0) -> Batch:
    """Inputs (uniform in [-1, 1], unit-free), uniforms (the reached globals and the entry's uniform parameters
    that `binding` does not set) and 4x4 textures (by sampler name) for `fn` run as `stage`."""
    rng = np.random.default_rng(seed)
    b = Batch(n=n)
    for port in entry_inputs(fn, stage):
        b.inputs[port.semantic] = rng.uniform(-1.0, 1.0, (n, port.size)).astype(np.float32)
        if stage == "pixel" and port.semantic.startswith("POSITION"):
            b.optional.add(port.semantic)
    for g in reach(effect, [fn]).globals:
        if isinstance(g.type, SamplerType):
            shape = _TEXTURE_SHAPE.get(g.type.dim, (4, 4))
            b.textures[g.name] = rng.uniform(0.0, 1.0, shape + (4,)).astype(np.float32)
        elif g.is_uniform:
            v = _value(g.type, rng)
            if v is not None:
                b.uniforms[g.name] = v
                if g.init is not None:
                    b.optional.add(g.name)
    for p, arg in interface(fn, stage, binding.args if binding is not None else ()).uniforms:
        if arg is None:
            b.uniforms[p.name] = _value(p.type, rng)
            if p.init is not None:
                b.optional.add(p.name)
    return b
