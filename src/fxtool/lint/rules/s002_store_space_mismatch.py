"""S002 store-space-mismatch: a value stored under (or passed as) a name of another space.

## What it does
Reports an assignment, initialisation or argument whose value the space analysis places in one space while
the name it is stored in declares another: `float4 pos_view = mul(pos_object, object_to_clip);` stores a
clip-space value under a view-space name. Matrices stored under a `<from>_to_<to>` name that does not match
are reported too.

## Why is this bad?
Every later use trusts the name. A clip-space position called `pos_view` will be lit, fogged or compared as if
it were in view space.

## Example
```hlsl
float4 pos_view = mul(input.pos_object, object_to_clip);
```

Use instead:
```hlsl
float4 pos_clip = mul(input.pos_object, object_to_clip);
```
"""
from __future__ import annotations

from ..registry import rule


@rule("S002", "store-space-mismatch")
def check(ctx):
    for f in ctx.spaces.findings:
        if f.kind == "store":
            yield ctx.diag("S002", f.message, f.node.span)
