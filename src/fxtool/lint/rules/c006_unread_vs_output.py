"""C006 unread-vs-output: a vertex shader output that the pixel shader of the same pass does not read.

## What it does
For every pass that binds both a vertex and a pixel shader, compares the vertex shader's outputs (return
value, output struct fields, `out` parameters, by semantic) with what the pixel shader reads. An output
whose semantic the pixel shader does not declare, or declares but never reads, is reported at its
declaration. POSITION, PSIZE and FOG go to fixed-function stages and are not checked.

## Why is this bad?
Each varying costs an interpolator (SM 2 has 8 TEXCOORDs, SM 3 has 10); an unread one is wasted work and
usually a sign that the pixel shader uses the wrong input.

## Example
```hlsl
struct vs_out { float4 pos_clip : POSITION; float3 view_world : TEXCOORD3; };
float4 ps_main(float3 normal_world : TEXCOORD1) : COLOR { ... }   // TEXCOORD3 never read
```
"""
from __future__ import annotations

from .. import linkage
from ..registry import rule

SYSTEM = {"POSITION", "POSITIONT", "PSIZE", "FOG"}


@rule("C006", "unread-vs-output")
def check(ctx):
    seen = set()
    for tech, p, _ in ctx.bindings:
        vs, ps = p.vertex_shader, p.pixel_shader
        if vs is None or ps is None or (id(p), "C006") in seen:
            continue
        seen.add((id(p), "C006"))
        read = set()
        for sem, path, span, owner, param in linkage.inputs(ps.function, "pixel"):
            fields = linkage.read_fields(ctx, ps.function, param) if owner is not param else None
            if owner is param:
                if ctx.reads(param):
                    read.add(linkage.key(sem))
            elif fields is None or id(owner) in fields:
                read.add(linkage.key(sem))
        for sem, path, span, owner in linkage.outputs(vs.function, "vertex"):
            if sem.name in SYSTEM or linkage.key(sem) in read:
                continue
            k = (span, str(sem))
            if k in seen:
                continue
            seen.add(k)
            yield ctx.diag("C006", f"vertex shader output {sem} ({path}) is not read by pixel shader "
                                   f"'{ps.function.name}' in pass '{tech.name}/{p.name}'", span)
