"""Stage entries of plain shader files (.vsh/.psh/.hlsl, no techniques): the functions whose output semantics
make them a vertex shader (POSITION out) or a pixel shader (COLORn or DEPTH out)."""
from __future__ import annotations

from ..ir import nodes as N
from ..ir.types import ArrayType, StructType


def _out_semantics(fn: N.Function) -> list:
    out = []

    def add(t, sem):
        while isinstance(t, ArrayType):
            t = t.elem
        if isinstance(t, StructType):
            for f in t.fields:
                add(f.type, f.semantic)
        elif sem is not None:
            out.append(sem.name.upper())

    if fn.return_type.hlsl != "void":
        add(fn.return_type, fn.return_semantic)
    for p in fn.params:
        if p.direction in ("out", "inout") and "uniform" not in p.storage:
            add(p.type, p.semantic)
    return out


def entry_stage(fn: N.Function):
    """'vertex', 'pixel' or None, from what the function writes."""
    sems = _out_semantics(fn)
    if any(s in ("POSITION", "SV_POSITION") for s in sems):
        return "vertex"
    if sems and all(s in ("COLOR", "DEPTH", "SV_TARGET", "SV_DEPTH") for s in sems):
        return "pixel"
    return None


def stage_entries(effect: N.Effect, bodies: dict | None = None) -> list:
    """(function, stage) for every defined function that is a stage entry and that no other function calls
    (a helper returning a POSITION struct is not an entry), in source order. `bodies`: reach.body_nodes of the
    effect's functions, where the caller has them."""
    called = set()
    for f in effect.functions:
        if f.body is not None:
            nodes = bodies[id(f)] if bodies is not None else N.walk(f.body)
            called.update(id(n.function) for n in nodes if isinstance(n, N.Call))
    out = []
    for f in effect.functions:
        if f.body is None or id(f) in called:
            continue
        stage = entry_stage(f)
        if stage is not None:
            out.append((f, stage))
    return out
