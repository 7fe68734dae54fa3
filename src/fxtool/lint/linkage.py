"""Shader stage signatures for the correctness rules: the semantics a function writes (outputs) or reads (inputs)."""
from __future__ import annotations

from ..ir import nodes as N
from ..ir.types import struct_of
from ..proc.interface import interface


def _describe(fn: N.Function, s) -> str:
    """How a message names a slot: `'pos'`, `return value of 'vs_main'`, `vs_out.normal_world`."""
    if s.fields:
        root = s.param.type if s.param is not None else fn.return_type
        return ".".join([root.name] + [f.name for f in s.fields])
    return f"'{s.param.name}'" if s.param is not None else f"return value of '{fn.name}'"


def _owner(fn: N.Function, s):
    return s.fields[-1] if s.fields else s.param if s.param is not None else fn


def outputs(fn: N.Function, stage: str):
    """(Semantic, description, span, owner) of everything a shader function outputs."""
    for s in interface(fn, stage).outputs:
        if s.sem is not None:
            yield s.sem, _describe(fn, s), s.span, _owner(fn, s)


def inputs(fn: N.Function, stage: str):
    """(Semantic, description, span, owner, param) of every varying input of a shader function."""
    for s in interface(fn, stage).inputs:
        if s.sem is not None:
            yield s.sem, _describe(fn, s), s.span, _owner(fn, s), s.param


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
