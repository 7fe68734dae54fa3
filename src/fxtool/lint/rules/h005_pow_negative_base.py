"""H005 pow-negative-base: `pow` of a base that the range analysis shows can be negative.

## What it does
Reports `pow(x, y)` when the range of `x` reaches below 0, such as `pow(dot(normal_world, halfway_world),
power)` with unit vectors (the dot product is in [-1, 1]). `pow(saturate(x), y)` and bases the analysis knows
nothing about are not reported.

## Why is this bad?
GPUs compute `pow(x, y)` as `exp2(y * log2(x))`: a negative base gives NaN whatever the exponent, even an
integer one, and behaviour differs between fxc, drivers and GLSL.

## Example
```hlsl
float specular = pow(dot(normal_world, halfway_world), specular_power);
```

Use instead:
```hlsl
float specular = pow(saturate(dot(normal_world, halfway_world)), specular_power);
```
"""
from __future__ import annotations

from ..registry import rule
from ...proc.spaces import expr_text


@rule("H005", "pow-negative-base")
def check(ctx):
    for h in ctx.ranges.hazards:
        if h.kind == "pow":
            yield ctx.hazard_diag("H005", f"pow of '{expr_text(h.operand)}' whose range {h.range} can be negative",
                                  h, h.node.span)
