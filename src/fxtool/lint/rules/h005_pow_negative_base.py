"""H005 pow-negative-base: `pow` of a base that the range analysis shows can be negative.

## What it does
Reports `pow(x, y)` when the range of `x` reaches below 0, such as `pow(dot(normal_world, halfway_world),
power)` with unit vectors (the dot product is in [-1, 1]). `pow(saturate(x), y)` and bases the analysis knows
nothing about are not reported.

## Why is this bad?
D3D9's `pow` instruction takes the absolute value of the base (`abs(x)^y`), so the sign is lost even for an
integer exponent (`pow(-2, 3)` is 8, not -8), and GLSL's `pow` of a negative base is undefined (NaN on many
drivers): the result of a negative base is wrong on D3D9 and differs between drivers elsewhere.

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
