"""`scene build --verify`: a specialised pass and its unspecialised form, run by the NumPy backend, must agree.

Both shaders of a pass get the same random batch (fxtool.run.batch: varying inputs, the uniforms that are not
fixed, textures); the unspecialised form gets the fixed values as uniforms. They run in float32 and
must agree to within float32 rounding: what folding in double precision instead of float32 can change.
"""
from __future__ import annotations

from ..diagnostics import Diagnostic
from ..ir import nodes as N
from ..ir.types import ArrayType
from ..proc.reach import binding_reach
from ..codes import E_VERIFY

LANES = 64
RTOL = 2e-5  # relative: a few hundred float32 ulps, what a folded double constant can shift downstream
ATOL = 1e-5


def _fixed_value(g: N.Variable, comps: tuple):
    import numpy as np
    t = g.type
    n = t.size if isinstance(t, ArrayType) else None
    elem = t.elem if n else t
    shape = ((n,) if n else ()) + ((elem.rows, elem.cols) if elem.is_matrix else (elem.cols,) if elem.cols else ())
    return np.asarray(comps, dtype=np.float64).reshape(shape)


def verify_pass(effect: N.Effect, spec: N.Effect, p: N.Pass, sp: N.Pass, fixed: dict, seed: int) -> list:
    """Diagnostics for every output of the pass's shaders that differs (empty when they agree)."""
    import numpy as np

    from ..back.numpy import compile_entry
    from ..proc.specialize import flat_value
    from ..run.batch import random_batch
    problems = []
    for b, sb in ((p.vertex_shader, sp.vertex_shader), (p.pixel_shader, sp.pixel_shader)):
        if b is None:
            continue
        batch = random_batch(effect, b.function, b.stage, n=LANES, binding=b, seed=seed)
        inputs, textures, uniforms = batch.inputs, batch.textures, dict(batch.uniforms)
        for g in binding_reach(effect, b).globals:  # the compile arguments' too (gTimeNow = gTimer * k)
            if g.name in fixed:
                uniforms[g.name] = _fixed_value(g, flat_value(g.type, fixed[g.name], g.name, g.span))
            elif g.init is not None and not _constant(g):
                uniforms.pop(g.name, None)  # a preshader: computed from the others, as the application would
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
