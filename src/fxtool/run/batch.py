"""Robustness runs of NumPy shaders: a complete random batch for an entry point read off the typed model (every
varying input by semantic, every uniform and texture it reaches), and a check that a call keeps the documented
contract (docs/numpy.md: outputs of the documented shapes, or FxError, or a ValueError naming what is missing)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..diagnostics import FxError
from ..ir.types import ArrayType, NumericType, SamplerType, StructType
from ..proc.interface import d3d9_registers, interface
from ..proc.reach import reach, sampler_dim
from ..proc.reads import input_read, read_paths


@dataclass
class Batch:
    inputs: dict = field(default_factory=dict)  # semantic key -> (N, k) array
    uniforms: dict = field(default_factory=dict)  # HLSL name -> value
    textures: dict = field(default_factory=dict)  # sampler name -> (…, 4) array
    n: int = 0
    fn: object = None  # the entry (ir Function) and the stage it runs as
    stage: str = "pixel"
    # the names a caller may leave out without a ValueError: uniforms with an initializer, POSITION of a pixel shader,
    # inputs the code never reads
    optional: set = field(default_factory=set)


def _shape(t) -> tuple:
    return (t.rows, t.cols) if t.is_matrix else (t.cols,) if t.is_vector else ()


def _value(t, rng):
    if isinstance(t, NumericType):
        shape = _shape(t)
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
    b = Batch(n=n, fn=fn, stage=stage)
    face = interface(fn, stage, binding.args if binding is not None else ())
    reached = reach(effect, [fn], binding.args if binding is not None else ())
    reads = read_paths(reached.functions)
    for slot in d3d9_registers(face.inputs, effect.pack_matrix, matrices=True):  # arrays, matrices: by register
        if slot.sem is not None and isinstance(slot.type, NumericType):
            b.inputs[slot.semantic] = rng.uniform(-1.0, 1.0, (n, slot.type.components)).astype(np.float32)
            if stage == "pixel" and slot.name == "POSITION" or slot.part is None and not input_read(slot, reads):
                b.optional.add(slot.semantic)  # a matrix's registers stay required, as the backend binds them
    for g in reached.globals:  # compile args read too
        if isinstance(g.type, SamplerType):
            shape = _TEXTURE_SHAPE.get(sampler_dim(g, reached.functions), (4, 4))
            b.textures[g.name] = rng.uniform(0.0, 1.0, shape + (4,)).astype(np.float32)
        elif g.is_uniform:
            v = _value(g.type, rng)
            if v is not None:
                b.uniforms[g.name] = v
                if g.init is not None:
                    b.optional.add(g.name)
    for p, arg in face.uniforms:
        if arg is None and isinstance(p.type, SamplerType):  # an unbound sampler parameter reads its own texture
            shape = _TEXTURE_SHAPE.get(sampler_dim(p, reached.functions), (4, 4))
            b.textures[p.name] = rng.uniform(0.0, 1.0, shape + (4,)).astype(np.float32)
        elif arg is None:
            b.uniforms[p.name] = _value(p.type, rng)
            if p.init is not None:
                b.optional.add(p.name)
    return b


def pass_entries(effect) -> list:
    """The distinct (ShaderBinding, stage) of an effect's passes, in order."""
    seen, out = set(), []
    for t in effect.techniques:
        for p in t.passes:
            for b, stage in ((p.vertex_shader, "vertex"), (p.pixel_shader, "pixel")):
                key = b and (id(b.function), stage, repr(b.args))
                if b is not None and key not in seen:
                    seen.add(key)
                    out.append((b, stage))
    return out


def output_shapes(fn, stage) -> dict:
    """Output key -> per-lane shape, read off the entry's interface."""
    return {s.semantic: _shape(s.type) for s in d3d9_registers(interface(fn, stage).outputs)  # an array: each element
            if s.sem is not None and isinstance(s.type, NumericType)}


def check_run(shader, batch: Batch, missing=None, quads=False):
    """Call `shader` on `batch` (without the input, uniform or texture named `missing`): None when it keeps the
    contract, else (what went wrong, the exception or None)."""
    parts = [batch.inputs, batch.uniforms, batch.textures]
    if missing is not None:
        parts = [{k: v for k, v in d.items() if k != missing} for d in parts]
    try:
        out = shader(*parts, n=batch.n, quads=quads)
    except FxError:
        return None
    except ValueError as e:
        if missing is not None and f"'{missing}'" in str(e):
            return None
        return (f"ValueError not naming {missing!r}: {e}" if missing else f"ValueError with nothing missing: {e}"), e
    except Exception as e:  # noqa: BLE001 - an exception from inside generated code is what this looks for
        return f"{type(e).__name__} escaped: {e}", e
    if missing is not None and missing not in batch.optional:
        return f"ran without {missing!r}, which has no default", None
    want = output_shapes(batch.fn, batch.stage)
    if shader.can_discard:
        want["discarded"] = ()
    if shader.namespace["NAN_CHECKS"]:
        want["nan_line"] = ()
    got = {k: np.shape(v) for k, v in out.items()}
    if {k: s[1:] for k, s in got.items()} != want or any(s[:1] != (batch.n,) for s in got.values()):
        return f"outputs {got}, expected (N, ...) of {want}", None
    return None
