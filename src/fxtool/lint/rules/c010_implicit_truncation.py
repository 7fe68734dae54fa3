"""C010 implicit-truncation: a vector or matrix silently truncated to fewer components.

## What it does
Reports the implicit truncations the front end found (warning W0001): a `float4` assigned to a `float3`, a
`float4` passed for a `float2` parameter, and so on. Explicit casts (`(float3)v`) and swizzles (`v.xyz`) are
not reported.

## Why is this bad?
fxc only warns; the dropped component is often the one that mattered (`w` of a position), and GLSL rejects
the implicit conversion outright, so the shader does not port.

## Example
```hlsl
float3 pos_world = mul(input.pos_object, object_to_world);
```

Use instead:
```hlsl
float3 pos_world = mul(input.pos_object, object_to_world).xyz;
```
"""
from __future__ import annotations

from ...codes import W_TRUNCATION
from ..registry import rule


@rule("C010", "implicit-truncation")
def check(ctx):
    for w in ctx.effect.warnings:
        if w.code == W_TRUNCATION:
            yield ctx.diag("C010", w.message, w.span)
