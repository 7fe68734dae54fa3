"""H003 sqrt-log-domain: `sqrt` of a value that can be negative, or `rsqrt`/`log` of a value that can be <= 0.

## What it does
Reports `sqrt(x)` when the range analysis shows `x` can be below 0, and `rsqrt`, `log`, `log2`, `log10` when
it can be 0 or below. The classic case is `sqrt(1 - c*c)` with an unclamped cosine `c`: rounding makes `c`
slightly larger than 1 and the argument negative. `sqrt(1 - c*c)` with `c = saturate(...)` is fine.

## Why is this bad?
`sqrt` of a negative number is NaN, `rsqrt(0)` and `log(0)` are infinite; both poison everything downstream.

## Example
```hlsl
float sin_theta = sqrt(1 - cos_theta * cos_theta);
```

Use instead:
```hlsl
float sin_theta = sqrt(saturate(1 - cos_theta * cos_theta));
```
"""
from __future__ import annotations

from ..registry import rule
from ...proc.spaces import expr_text


@rule("H003", "sqrt-log-domain")
def check(ctx):
    for h in ctx.ranges.hazards:
        if h.kind in ("sqrt", "rsqrt", "log"):
            bad = "negative" if h.kind == "sqrt" else "<= 0"
            yield ctx.hazard_diag("H003",
                                  f"{h.node.name} of '{expr_text(h.operand)}' whose range {h.range} can be {bad}",
                                  h, h.node.span)
