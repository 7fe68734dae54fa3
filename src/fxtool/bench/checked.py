"""Adapter to the NumPy backend's checked mode (nan_checks=True): per lane, where a NaN/Inf was first born."""
from __future__ import annotations

from .runners import NumpyRunner, lane_count
from ..ir import nodes as N


def _ops_by_line(effect, entry) -> dict:
    """(file, line) -> [(column, op name)] of the intrinsic calls and divisions in the entry's call tree."""
    from ..proc.reach import reach
    fn = effect.function(entry)
    out: dict = {}
    for f in reach(effect, [fn]).functions:
        if f.body is None:
            continue
        for node in N.walk(f.body):
            if isinstance(node, N.IntrinsicCall):
                name = node.name
            elif isinstance(node, N.Binary) and node.op == "/":
                name = "/"
            else:
                continue
            out.setdefault((node.span.file, node.span.line), []).append((node.span.col, name))
    for v in out.values():
        v.sort()
    return out


def probe_factory(effect, entry: str, dtype: str, ports):
    """probe(inputs, uniforms) -> per lane None or {"file", "line", "column", "source", "op"}; None when the
    backend has no checked mode (or cannot compile the entry in it)."""
    import numpy as np
    try:  # the runner's inputs, uniforms held fixed and textures, in checked mode
        runner = NumpyRunner(effect, entry, dtype, nan_checks=True, ports=ports)
    except Exception:  # the entry does not compile in checked mode: the stress report says so
        return None
    shader = runner.shader
    ops = _ops_by_line(effect, entry)

    def probe(inputs, uniforms):
        n = lane_count(inputs)
        res = runner.call(inputs, uniforms)
        ids = res.get("nan_line") if isinstance(res, dict) else None
        if ids is None:
            return None
        ids = np.broadcast_to(np.asarray(ids), (n,))
        cache, out = {}, []
        for i in ids.tolist():
            if i not in cache:
                src = shader.nan_source(i)
                if src is None:
                    cache[i] = None
                else:
                    file, line, text = src
                    here = ops.get((file, line), [])
                    # the site is a line; name the intrinsics/divisions written on it (leftmost column)
                    cache[i] = {"file": file, "line": int(line), "column": int(here[0][0]) if here else 1,
                                "source": text, "op": ", ".join(dict.fromkeys(o[1] for o in here)),
                                "kind": "nan/inf"}
            out.append(cache[i])
        return out
    return probe
