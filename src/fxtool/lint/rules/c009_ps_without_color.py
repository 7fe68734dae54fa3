"""C009 ps-without-color: a pixel shader that outputs no COLOR.

## What it does
Reports a function bound as a pixel shader whose outputs (return semantic, output struct fields, `out`
parameters) include no COLOR*n* (or SV_Target*n*) semantic.

## Why is this bad?
A DX9 pixel shader must write COLOR0 (a depth-only pass still writes a colour, masked by the render state);
without it fxc fails and translators have nothing to map to `gl_FragColor`.

## Example
```hlsl
float4 ps_main(ps_in input) { return float4(1, 1, 1, 1); }
```

Use instead:
```hlsl
float4 ps_main(ps_in input) : COLOR { return float4(1, 1, 1, 1); }
```
"""
from __future__ import annotations

from .. import linkage
from ..registry import rule


@rule("C009", "ps-without-color")
def check(ctx):
    seen = set()
    for _, _, b in ctx.bindings:
        fn = b.function
        if b.stage != "pixel" or id(fn) in seen:
            continue
        seen.add(id(fn))
        if not any(sem.name == "COLOR" for sem, *_ in linkage.outputs(fn, "pixel")):
            yield ctx.diag("C009", f"pixel shader '{fn.name}' has no COLOR output", fn.span)
