"""H004 acos-asin-domain: `acos`/`asin` of a value whose range reaches outside [-1, 1].

## What it does
Reports `acos(x)` and `asin(x)` when the range analysis shows `x` can be below -1 or above 1. `acos(dot(n,
l))` with unit `n` and `l` is in range; `acos(dot(n, l) * 1.5)` or `acos` of a dot product of vectors that are
not normalized is not.

## Why is this bad?
Outside [-1, 1] the result is NaN; with dot products of unnormalised (or rounding-inflated) vectors this
happens at the angles that matter most (0 and 180 degrees).

## Example
```hlsl
float theta = acos(dot(normal_world, light_world) * 1.01);
```

Use instead:
```hlsl
float theta = acos(clamp(dot(normal_world, light_world), -1, 1));
```
"""
from __future__ import annotations

from ..registry import rule
from ...proc.spaces import expr_text


@rule("H004", "acos-asin-domain")
def check(ctx):
    for h in ctx.ranges.hazards:
        if h.kind in ("acos", "asin"):
            yield ctx.hazard_diag("H004", f"{h.kind} of '{expr_text(h.operand)}' whose range {h.range} leaves [-1, 1]",
                                  h, h.node.span)
