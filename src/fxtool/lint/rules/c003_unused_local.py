"""C003 unused-local: a local variable that is never read.

## What it does
Reports locals that are declared (and maybe assigned) but never read.

## Why is this bad?
Either the value was meant to be used (and the shader computes something else than intended), or it is
dead code that costs reading time and, in unoptimised builds, instructions.

## Example
```hlsl
float3 halfway_world = normalize(light_world + view_world);   // never read
return float4(diffuse, 1);
```
"""
from __future__ import annotations

from ..registry import rule


@rule("C003", "unused-local")
def check(ctx):
    for fn in ctx.defined_functions:
        for v in fn.locals:
            if not ctx.reads(v):
                what = "assigned but never read" if ctx.writes(v) else "never used"
                yield ctx.diag("C003", f"local '{v.name}' is {what}", v.span)
