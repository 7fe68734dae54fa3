"""C008 vs-without-position: a vertex shader that outputs no POSITION.

## What it does
Reports a function bound as a vertex shader whose outputs (return semantic, output struct fields, `out`
parameters) include no POSITION (or SV_Position) semantic.

## Why is this bad?
The rasterizer needs a clip-space position for every vertex; fxc rejects such a vertex shader for
vs_1_1-vs_3_0, and when it compiles through another path nothing is drawn.

## Example
```hlsl
struct vs_out { float4 pos_clip : TEXCOORD0; };
```

Use instead:
```hlsl
struct vs_out { float4 pos_clip : POSITION; };
```
"""
from __future__ import annotations

from .. import linkage
from ..registry import rule


@rule("C008", "vs-without-position")
def check(ctx):
    seen = set()
    for _, _, b in ctx.bindings:
        fn = b.function
        if b.stage != "vertex" or id(fn) in seen:
            continue
        seen.add(id(fn))
        if not any(sem.name in ("POSITION", "POSITIONT") for sem, *_ in linkage.outputs(fn, "vertex")):
            yield ctx.diag("C008", f"vertex shader '{fn.name}' has no POSITION output", fn.span)
