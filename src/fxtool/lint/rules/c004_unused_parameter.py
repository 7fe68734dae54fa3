"""C004 unused-parameter: a function parameter that the body never uses.

## What it does
Reports parameters of helper functions that the body neither reads nor writes. Parameters of functions
bound as shaders are not reported: their signature is set by the stage linkage, not by the body.

## Why is this bad?
An unused parameter usually means the function ignores an input its callers think matters (a light
direction, a roughness), or it is left over from a refactoring.

## Example
```hlsl
float diffuse(float3 normal_world, float3 light_world, float roughness) {
   return saturate(dot(normal_world, light_world));
}
```
"""
from __future__ import annotations

from ..registry import rule


@rule("C004", "unused-parameter")
def check(ctx):
    for fn in ctx.defined_functions:
        if id(fn) in ctx.entries or ctx.maybe_used_where_lost(fn.name):  # an entry of a lost technique
            continue
        for p in fn.params:
            if not ctx.reads(p) and not ctx.writes(p):
                yield ctx.diag("C004", f"parameter '{p.name}' of '{fn.name}' is never used", p.span)
