"""C001 unused-uniform: a uniform (also a texture or sampler) that nothing in the effect reads.

## What it does
Reports uniform globals that no function, initializer, sampler state, shader binding or pass state refers
to; a texture bound only to unused samplers is unused too. Files without techniques (`.fxh` libraries) are not
checked: their users are elsewhere. What the host application uses counts as used: the FX Composer / SAS
`STANDARDSGLOBAL` parameter, parameters a `Script` annotation names (`RenderColorTarget0=gSceneTexture;`,
`ClearSetColor=gClearColor;`, `LoopByCount=gPasses;`) and parameters named by another parameter's
annotation (`string Target = "gSceneTexture";`, `texture gTex < string Object = "gLamp"; >`).

## Why is this bad?
The application keeps setting a parameter that does nothing; usually it was meant to be used (a typo picked
another variable) or is left over from an old version of the shader.

## Example
```hlsl
float4x4 object_to_world : WORLD;   // never used
float4x4 object_to_clip : WORLDVIEWPROJECTION;
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N


def host_used(effect) -> set:
    """Names of parameters the host application uses though no shader code reads them: the STANDARDSGLOBAL
    one, those that scripts name, and those an annotation of another parameter, a technique or a pass names
    (the SDK's `ConvertPixelsToTexels = "PixelKernel"`, `Parameter0 = "BloomScale"`)."""
    from ...proc import script
    used = script.named_parameters(effect)
    g = script.standards_global(effect)
    if g is not None:
        used.add(g.name)
    names = {v.name for v in effect.globals}
    owners = list(effect.globals) + list(effect.techniques) + [p for t in effect.techniques for p in t.passes]
    for owner in owners:
        for a in owner.annotations:
            for value in (a.value if isinstance(a.value, tuple) else (a.value,)):
                if isinstance(value, str) and value in names and value != owner.name:
                    used.add(value)
    return used


@rule("C001", "unused-uniform")
def check(ctx):
    if not ctx.effect.techniques:
        return
    host = host_used(ctx.effect)
    for g in ctx.effect.globals:
        if not g.is_uniform or ctx.writes(g) or ctx.maybe_used_where_lost(g.name) or g.name in host:
            continue
        reads = ctx.reads(g)
        # a texture read only by samplers that are themselves unused is unused too
        if all(isinstance(r, N.Variable) and not ctx.reads(r) and not ctx.maybe_used_where_lost(r.name)
               and r.name not in host for r in reads):
            yield ctx.diag("C001", f"uniform '{g.name}' is never used", g.span)
