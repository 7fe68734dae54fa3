"""`scene build --verify`: a specialised pass and its unspecialised form, run by the NumPy backend, must agree.

Both shaders of a pass get the same random varying inputs, random values for the uniforms that are not
fixed, random textures; the unspecialised form gets the fixed values as uniforms. They run in float32 and
must agree to within float32 rounding: what folding in double precision instead of float32 can change.
"""
from __future__ import annotations

from ..diagnostics import Diagnostic
from ..ir import nodes as N
from ..ir.types import ArrayType, NumericType, SamplerType
from ..proc.reach import reach

E_VERIFY = "E0909"
LANES = 64
RTOL = 2e-5  # relative: a few hundred float32 ulps, what a folded double constant can shift downstream
ATOL = 1e-5


def _random_value(rng, g: N.Variable):
    import numpy as np
    t = g.type
    n = t.size if isinstance(t, ArrayType) else None
    elem = t.elem if n else t
    shape = ((n,) if n else ()) + ((elem.rows, elem.cols) if elem.is_matrix else (elem.cols,) if elem.cols else ())
    if elem.base == "bool":
        return rng.integers(0, 2, size=shape).astype(bool)
    if elem.base in ("int", "uint"):
        return rng.integers(0, 4, size=shape).astype(np.float64)
    return rng.uniform(-1.0, 1.0, size=shape)


def _fixed_value(g: N.Variable, comps: tuple):
    import numpy as np
    t = g.type
    n = t.size if isinstance(t, ArrayType) else None
    elem = t.elem if n else t
    shape = ((n,) if n else ()) + ((elem.rows, elem.cols) if elem.is_matrix else (elem.cols,) if elem.cols else ())
    return np.asarray(comps, dtype=np.float64).reshape(shape)


def _texture(rng, g: N.Variable):
    dim = g.type.dim
    shape = {"1D": (8, 4), "3D": (4, 4, 4, 4), "CUBE": (6, 4, 4, 4)}.get(dim, (8, 8, 4))
    return rng.uniform(0.0, 1.0, size=shape)


def verify_pass(effect: N.Effect, spec: N.Effect, p: N.Pass, sp: N.Pass, fixed: dict, seed: int) -> list:
    """Diagnostics for every output of the pass's shaders that differs (empty when they agree)."""
    import numpy as np

    from ..back.numpy import compile_entry
    from ..bench.entry import entry_inputs
    from ..proc.specialize import flat_value
    rng = np.random.default_rng(seed)
    problems = []
    for b, sb in ((p.vertex_shader, sp.vertex_shader), (p.pixel_shader, sp.pixel_shader)):
        if b is None:
            continue
        inputs = {port.semantic: rng.uniform(-1.0, 1.0, size=(LANES, port.size)).astype(np.float32)
                  for port in entry_inputs(b.function, b.stage)}
        r = reach(effect, [b.function])
        uniforms, textures = {}, {}
        for g in r.globals:
            if isinstance(g.type, SamplerType):
                textures[g.name] = _texture(rng, g)
                continue
            elem = g.type.elem if isinstance(g.type, ArrayType) else g.type
            if not g.is_uniform or not isinstance(elem, NumericType):
                continue
            if g.name in fixed:
                uniforms[g.name] = _fixed_value(g, flat_value(g.type, fixed[g.name], g.name, g.span))
            elif g.init is None or _constant(g):
                uniforms[g.name] = _random_value(rng, g)
        ref = compile_entry(effect, b.function, stage=b.stage, binding=b)(inputs, uniforms, textures, LANES)
        spec_uniforms = {k: v for k, v in uniforms.items() if k not in fixed}
        got = compile_entry(spec, sb.function, stage=sb.stage, binding=sb)(inputs, spec_uniforms, textures, LANES)
        for name in sorted(set(ref) | set(got)):
            a, c = ref.get(name), got.get(name)
            if a is None or c is None:
                problems.append(f"{b.stage} shader {b.function.name}: output {name} exists in one form only")
                continue
            a, c = np.asarray(a, dtype=np.float64), np.asarray(c, dtype=np.float64)
            scale = max(1.0, float(np.nanmax(np.abs(a), initial=0.0, where=np.isfinite(a))))
            bad = ~np.isclose(a, c, rtol=RTOL, atol=ATOL * scale, equal_nan=True)
            if bad.any():
                i = np.argwhere(bad)[0]
                problems.append(f"{b.stage} shader {b.function.name}: output {name} differs from the "
                                f"unspecialised pass (lane {int(i[0])}: {a[tuple(i)]:.9g} vs {c[tuple(i)]:.9g})")
    return [Diagnostic(E_VERIFY, m, sp.span) for m in problems]


def _constant(g: N.Variable) -> bool:
    from ..proc.constfold import static_value
    return static_value(g.init) is not None
