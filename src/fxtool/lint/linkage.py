"""Shader stage signatures for the correctness rules: the semantics a function writes (outputs) or reads (inputs)."""
from __future__ import annotations

from ..ir.semantics import stage_semantic
from ..ir import nodes as N
from .context import struct_of


def _fields(t, prefix):
    """(semantic, path, span) of every field with a semantic in a struct type (nested structs flattened)."""
    st = struct_of(t)
    if st is None:
        return
    for f in st.fields:
        if f.semantic is not None:
            yield f.semantic, f"{prefix}.{f.name}", f.span, f
        elif struct_of(f.type) is not None:
            yield from _fields(f.type, f"{prefix}.{f.name}")


def outputs(fn: N.Function):
    """(Semantic, description, span, owner) of everything a shader function outputs."""
    if fn.return_semantic is not None:
        yield fn.return_semantic, f"return value of '{fn.name}'", fn.span, fn
    else:
        yield from _fields(fn.return_type, getattr(fn.return_type, "name", "return"))
    for p in fn.params:
        if p.direction in ("out", "inout") and "uniform" not in p.storage:
            if p.semantic is not None:
                yield p.semantic, f"'{p.name}'", p.span, p
            else:
                yield from _fields(p.type, getattr(p.type, "name", p.name))


def inputs(fn: N.Function, stage: str):
    """(Semantic, description, span, owner, param) of every varying input of a shader function."""
    for p in fn.params:
        if p.direction in ("in", "inout") and "uniform" not in p.storage:
            if p.semantic is not None:
                yield stage_semantic(p.semantic, stage, "in"), f"'{p.name}'", p.span, p, p
            else:
                for sem, path, span, f in _fields(p.type, getattr(p.type, "name", p.name)):
                    yield stage_semantic(sem, stage, "in"), path, span, f, p


def read_fields(ctx, fn: N.Function, param: N.Variable):
    """The struct fields of `param` the function reads, or None when the whole struct escapes (copied/passed)."""
    out = set()
    if fn.body is None:
        return out
    parents = {}
    for n in N.walk(fn.body):
        for c in N.children(n):
            parents[id(c)] = n
    for node in ctx.reads(param):
        if not isinstance(node, N.VarRef):
            continue
        parent = parents.get(id(node))
        if isinstance(parent, N.Member) and parent.base is node:
            out.add(id(parent.field))
            # nested struct member read as a whole: count its fields too
            inner = struct_of(parent.field.type)
            if inner is not None:
                grand = parents.get(id(parent))
                if not (isinstance(grand, N.Member) and grand.base is parent):
                    return None
                out.add(id(grand.field))
        else:
            return None
    return out


def key(sem) -> tuple:
    return (sem.name, sem.index)
