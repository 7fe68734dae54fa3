"""S003 mixed-spaces: arithmetic that mixes vectors of two spaces.

## What it does
Reports `+`, `-`, `*`, `/`, `+=`, `-=`, `?:` and the intrinsics that combine vectors of one space (`dot`,
`cross`, `distance`, `reflect`, `lerp`, `min`, `max`...) when the operands are known to be in different
spaces, such as `pos_world - pos_view` or `dot(normal_world, light_view)`.

## Why is this bad?
The difference of a world-space and a view-space position is not a direction in either space; a dot product
across spaces is not a cosine. The numbers look plausible, so the bug hides.

## Example
```hlsl
float3 to_eye_world = eye_pos_world - pos_view.xyz;
```

Use instead:
```hlsl
float3 to_eye_world = eye_pos_world - pos_world.xyz;
```
"""
from __future__ import annotations

from ..registry import rule


@rule("S003", "mixed-spaces")
def check(ctx):
    for f in ctx.spaces.findings:
        if f.kind == "mix":
            yield ctx.diag("S003", f.message, f.node.span)
