"""N001 vector-space-suffix: a position, direction, normal, tangent, light or view vector without a space suffix.

## What it does
Checks that every float vector (global, struct field, parameter or local) that holds a position, direction,
normal, tangent, binormal, light or view vector ends in a space suffix: `_object`, `_world`, `_view`,
`_clip`, `_tangent`, `_screen` or `_texture`. A vector is geometric when its semantic is POSITION, NORMAL,
TANGENT, BINORMAL or VPOS, or when the last word of its name is one of the recognised stems (`pos`,
`position`, `normal`, `tangent`, `binormal`, `light`, `view`, `eye`, `dir`, `direction`, `half`...).
`light_color` is not geometric (its last word is `color`).

The spaces and the stems are configurable (`spaces`, `vector-stems`, `extend-vector-stems` in
`[tool.fxtool.lint]`).

## Why is this bad?
A shader mixes the same quantity in several spaces; `pos` in the input and `pos` in the output of a vertex
shader are different vectors (object and clip space). The suffix makes every transformation readable, and
it is what lets fxtool check space data flow (S001-S003).

## Example
```hlsl
struct vs_in { float4 pos : POSITION; };
```

Use instead:
```hlsl
struct vs_in { float4 pos_object : POSITION; };
```
"""
from __future__ import annotations

from ..context import is_float_vector
from ..naming import VECTOR_SEMANTICS, name_space, tokens
from ..registry import rule


@rule("N001", "vector-space-suffix")
def check(ctx):
    stems = set(ctx.config.vector_stems)
    for name, typ, sem, span, owner in ctx.declarations():
        if not is_float_vector(typ) or name_space(name, ctx.config.spaces):
            continue
        toks = tokens(name)
        if sem is not None and sem.name in VECTOR_SEMANTICS:
            why = f"semantic {sem.raw or sem}"
        elif toks and toks[-1] in stems:
            why = f"'{toks[-1]}'"
        else:
            continue
        yield ctx.diag("N001", f"vector '{name}' ({why}) has no space suffix "
                               f"({', '.join('_' + s for s in ctx.config.spaces[:4])}, ...)", span)
