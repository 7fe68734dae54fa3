"""H001 normalize-zero-length: `normalize` of a vector whose length the range analysis shows can be 0.

## What it does
Uses the value-range analysis (intervals plus vector-length bounds through `normalize`, `saturate`, `dot`
of unit vectors, `max`, arithmetic...) and reports `normalize(v)` when the lower bound on `|v|` is 0. The
typical case is the projection of a unit vector onto a plane: `normalize(l - n * dot(n, l))` with unit `l`
and `n` is zero-length when `l == n` (head-on light). Vectors the analysis knows nothing about, such as
`normalize(input.normal_world)`, are not reported.

## Why is this bad?
`normalize(0)` divides 0 by 0: NaN. HLSL's `saturate(NaN)` happens to return 0 and may hide it; GLSL gives no
such promise, so the port shows black or flickering pixels exactly where the light is straight on.

## Example
```hlsl
float3 light_plane = normalize(light - cos_theta.x * normal);
```

Use instead (the dot form needs no normalize):
```hlsl
float s = dot(light, view) - dot(normal, light) * dot(normal, view);
```
"""
from __future__ import annotations

from ..registry import rule
from ...proc.spaces import expr_text


@rule("H001", "normalize-zero-length")
def check(ctx):
    for h in ctx.ranges.hazards:
        if h.kind == "normalize":
            r = h.range
            yield ctx.hazard_diag("H001", f"normalize of '{expr_text(h.operand)}' whose length can be 0 "
                                   f"(length in [{r.len_lo:.6g}, {r.len_hi:.6g}])",
                                  h, h.node.span)
