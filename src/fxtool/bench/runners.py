"""Backends for `bench`/`stress`: evaluate an entry on float32 input lanes and time it (NumPy; Mesa GL in gl.py)."""
from __future__ import annotations

import time

from ..back.numpy import compile_entry
from ..diagnostics import Span, error
from ..codes import E_BENCH_OUTPUT


def keep_freed_memory() -> bool:
    """Make this process's glibc malloc keep what is freed (M_TRIM_THRESHOLD 1 GiB) and serve blocks up to 32 MiB
    from the heap (M_MMAP_THRESHOLD). By default glibc adapts both thresholds to what the process freed before,
    so whether a timed call page-faults its temporaries in again depends on the heap's history: one shader's
    time at 10^4 lanes moved 2x with nothing but the heap's layout changed. Process-wide, so only the bench
    command and the benchmarks call it. False where the C library has no mallopt (not glibc)."""
    import ctypes
    import ctypes.util
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    m_trim_threshold, m_mmap_threshold = -1, -3
    return bool(mallopt(m_trim_threshold, 2**30)) and bool(mallopt(m_mmap_threshold, 32 * 2**20))


def fill_values(effect, entry: str) -> tuple:
    """(uniforms, textures) for what a bench or stress run of `entry` does not set itself: every uniform it
    reaches that has no initializer (values in [-1, 1]) and a smooth random 4x4 texture per sampler, the same on
    every call (seed 0), so that the float32 run, its float64 reference and the checked probe see the same ones.
    The entry is compiled on its own, so its uniform parameters default to the first pass's compile arguments
    (back.numpy.default_binding): the globals those read are filled too."""
    from ..back.numpy import default_binding, infer_stage
    from ..run.batch import random_batch
    fn = effect.function(entry)
    stage = infer_stage(effect, fn)
    batch = random_batch(effect, fn, stage, n=1, binding=default_binding(effect, fn, stage))
    return {k: v for k, v in batch.uniforms.items() if k not in batch.optional}, batch.textures


def lane_count(inputs: dict) -> int:
    """Lanes in a batch (semantic -> (N, k) array): N of its inputs; 1 for an entry without varying inputs,
    whose one value is every lane's value."""
    for v in inputs.values():
        return len(v)
    return 1


class Runner:
    """evaluate(inputs, uniforms) -> (N, c) float array of the chosen output; time(batches, runs) -> (seconds per
    run, lanes per run). `inputs` maps semantics to (N, k) arrays, `uniforms` names to arrays."""
    backend = "?"
    dtype = "float32"

    def evaluate(self, inputs: dict, uniforms: dict):
        raise NotImplementedError

    def time(self, batches: list, runs: int):
        """batches: list of (inputs, uniforms); every run evaluates all of them."""
        times, lanes = [], sum(lane_count(b[0]) for b in batches)
        for _ in range(runs):
            t0 = time.perf_counter()
            for inputs, uniforms in batches:
                self.evaluate(inputs, uniforms)
            times.append(time.perf_counter() - t0)
        return times, lanes


def pick_output(result, key: str, components: int, where: str):
    """The output array of a shader result dict (key like COLOR0), as (N, c)."""
    import numpy as np
    if isinstance(result, dict):
        if key not in result:
            raise error(E_BENCH_OUTPUT, f"{where}: no output '{key}' (outputs: {', '.join(result)})",
                                      Span("<bench>", 1, 1))
        out = result[key]
    else:
        out = result
    out = np.asarray(out)
    out = out.reshape(out.shape[0], -1) if out.ndim > 1 else out[:, None]
    return out[:, :components] if components else out


class CallableRunner(Runner):
    """A plain Python function fn(inputs, uniforms) -> array or dict (tests, and references written by hand)."""
    backend = "python"

    def __init__(self, fn, dtype="float32", output="COLOR0", components=0):
        self.fn, self.dtype, self.output, self.components = fn, dtype, output, components

    def evaluate(self, inputs, uniforms):
        import numpy as np
        cast = {k: np.asarray(v, dtype=self.dtype) for k, v in inputs.items()}
        ucast = {k: np.asarray(v, dtype=self.dtype) for k, v in uniforms.items()}
        with np.errstate(all="ignore"):
            return pick_output(self.fn(cast, ucast), self.output, self.components, "function")


class NumpyRunner(Runner):
    """The NumPy backend: `back.numpy.compile_entry(effect, entry, dtype=...)` called on whole batches."""
    backend = "numpy"

    def __init__(self, effect, entry: str, dtype="float32", output="COLOR0", components=0, nan_checks=False,
                 ports=None):
        self.effect, self.entry, self.dtype = effect, entry, dtype
        self.output, self.components = output, components
        self.shader = compile_entry(effect, entry, dtype=dtype, nan_checks=nan_checks)
        self.ports = ports or []
        self.last_result = None
        self.fill_uniforms, self.textures = fill_values(effect, entry)

    def _inputs(self, inputs):
        import numpy as np
        n = lane_count(inputs)
        out = {k: np.ascontiguousarray(v, dtype=self.dtype) for k, v in inputs.items()}
        for p in self.ports:  # semantics without a domain (POSITION read by a PS): zeros
            if p.semantic not in out:
                out[p.semantic] = np.zeros((n, p.size), dtype=self.dtype)
        return out

    def _uniforms(self, uniforms):
        import numpy as np
        return {k: np.asarray(v, dtype=self.dtype) for k, v in {**self.fill_uniforms, **uniforms}.items()}

    def call(self, inputs, uniforms):
        import numpy as np
        with np.errstate(all="ignore"):
            self.last_result = self.shader(self._inputs(inputs), self._uniforms(uniforms), self.textures)
        return self.last_result

    def evaluate(self, inputs, uniforms):
        return pick_output(self.call(inputs, uniforms), self.output, self.components, self.entry)

    def time(self, batches, runs):
        prepared = [(self._inputs(i), self._uniforms(u)) for i, u in batches]
        import numpy as np
        times, lanes = [], sum(lane_count(b[0]) for b in prepared)
        for _ in range(runs):
            t0 = time.perf_counter()
            with np.errstate(all="ignore"):
                for inputs, uniforms in prepared:
                    self.shader(inputs, uniforms, self.textures)
            times.append(time.perf_counter() - t0)
        return times, lanes
