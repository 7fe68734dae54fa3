"""C001 unused-uniform: a uniform (also a texture or sampler) that nothing in the effect reads.

## What it does
Reports uniform globals that no function, initializer, sampler state, shader binding or pass state refers
to; a texture bound only to unused samplers is unused too. Files without techniques (`.fxh` libraries) are not
checked: their users are elsewhere.

## Why is this bad?
The application keeps setting a parameter that does nothing; usually it was meant to be used (a typo picked
another variable) or is left over from an old version of the shader.

## Example
```hlsl
float4x4 object_to_world : WORLD;   // never used
float4x4 object_to_clip : WORLDVIEWPROJECTION;
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N


@rule("C001", "unused-uniform")
def check(ctx):
    if not ctx.effect.techniques:
        return
    for g in ctx.effect.globals:
        if not g.is_uniform or ctx.writes(g) or ctx.maybe_used_where_lost(g.name):
            continue
        reads = ctx.reads(g)
        # a texture read only by samplers that are themselves unused is unused too
        if all(isinstance(r, N.Variable) and not ctx.reads(r) and not ctx.maybe_used_where_lost(r.name) for r in reads):
            yield ctx.diag("C001", f"uniform '{g.name}' is never used", g.span)
