"""C002 unused-function: a function that no technique pass reaches.

## What it does
Reports functions (definitions) that are neither bound as a shader in a pass nor called, directly or
indirectly, from one. Files without techniques (`.fxh` libraries) are not checked.

## Why is this bad?
Dead code is read, reviewed and ported for nothing, and it hides the fact that a technique meant to use it
does not.

## Example
```hlsl
float3 old_fog(float3 color) { return color; }   // no pass reaches it
```
"""
from __future__ import annotations

from ..registry import rule


@rule("C002", "unused-function")
def check(ctx):
    if not ctx.effect.techniques:
        return
    reach = ctx.reachable
    for fn in ctx.defined_functions:
        if id(fn) not in reach and not ctx.maybe_used_where_lost(fn.name):
            yield ctx.diag("C002", f"function '{fn.name}' is never used by any technique pass", fn.span)
