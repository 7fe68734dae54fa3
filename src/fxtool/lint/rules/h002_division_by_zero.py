"""H002 division-by-zero: a division (or `rcp`, `%`, `/=`) by an expression whose range contains 0.

## What it does
Reports divisions whose divisor the value-range analysis bounds to a range containing 0: `x /
max(cos_theta.x, cos_theta.y)` with `cos_theta = saturate(...)` is a division by a value in [0, 1].
`x / max(y, 1e-6)` is safe (its range is at least 1e-6) and divisors the analysis knows nothing about are not
reported.

## Why is this bad?
Division by zero gives Inf or NaN (0/0), which spread through the rest of the shader and the blend; they
appear only for some inputs (grazing angles), so tests with typical values miss them.

## Example
```hlsl
float term = cos_phi * sin_theta / max(cos_theta.x, cos_theta.y);
```

Use instead:
```hlsl
float term = cos_phi * sin_theta / max(max(cos_theta.x, cos_theta.y), 1e-6);
```
"""
from __future__ import annotations

from ..registry import rule
from ...proc.spaces import expr_text


@rule("H002", "division-by-zero")
def check(ctx):
    for h in ctx.ranges.hazards:
        if h.kind == "divide":
            yield ctx.hazard_diag("H002", f"division by '{expr_text(h.operand)}' whose range {h.range} contains 0",
                                  h, h.operand.span)
