"""C007 unwritten-ps-input: a pixel shader input that the vertex shader of the same pass does not write.

## What it does
For every pass that binds both a vertex and a pixel shader, reports each pixel shader input (by semantic)
that is not among the vertex shader's outputs. VPOS and VFACE come from the rasterizer and are not checked.

## Why is this bad?
The input reads an interpolator nobody wrote: its value is undefined (often zero on one driver and garbage on
another). It is usually a semantic typo (TEXCOORD2 vs TEXCOORD3) or a stale struct shared between passes.

## Example
```hlsl
struct vs_out { float4 pos_clip : POSITION; float2 uv_texture : TEXCOORD0; };
float4 ps_main(float2 uv_texture : TEXCOORD0, float3 normal_world : TEXCOORD1) : COLOR { ... }
```
"""
from __future__ import annotations

from .. import linkage
from ..registry import rule

SYSTEM = {"VPOS", "VFACE"}


@rule("C007", "unwritten-ps-input")
def check(ctx):
    seen = set()
    for tech, p, _ in ctx.bindings:
        vs, ps = p.vertex_shader, p.pixel_shader
        if vs is None or ps is None or id(p) in seen:
            continue
        seen.add(id(p))
        written = {linkage.key(sem) for sem, *_ in linkage.outputs(vs.function, "vertex")}
        for sem, path, span, owner, param in linkage.inputs(ps.function, "pixel"):
            if sem.name in SYSTEM or linkage.key(sem) in written:
                continue
            k = (span, str(sem))
            if k in seen:
                continue
            seen.add(k)
            yield ctx.diag("C007", f"pixel shader input {sem} ({path}) is not written by vertex shader "
                                   f"'{vs.function.name}' in pass '{tech.name}/{p.name}'", span)
