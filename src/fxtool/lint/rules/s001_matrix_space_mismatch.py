"""S001 matrix-space-mismatch: a matrix applied to a vector of another space.

## What it does
Follows spaces through the code (names with a space suffix, `<from>_to_<to>` matrices and standard matrix
semantics, then locals, struct fields, swizzles, casts and function returns) and reports `mul(x_a, b_to_c)`
where `a` is not `b` (and `mul(b_to_c, x_a)` when the file uses column vectors, i.e. puts named matrices
first in most products), as well as a product of two matrices whose spaces do not chain.

## Why is this bad?
The result is in no meaningful space: `mul(pos_world, object_to_clip)` applies the world transform twice.
Nothing fails to compile; the picture is just wrong, often only for some objects.

## Example
```hlsl
float4 pos_world = mul(input.pos_object, object_to_world);
output.pos_clip = mul(pos_world, object_to_clip);
```

Use instead:
```hlsl
output.pos_clip = mul(input.pos_object, object_to_clip);
```
"""
from __future__ import annotations

from ..registry import rule


@rule("S001", "matrix-space-mismatch")
def check(ctx):
    for f in ctx.spaces.findings:
        if f.kind == "matrix":
            yield ctx.diag("S001", f.message, f.node.span)
