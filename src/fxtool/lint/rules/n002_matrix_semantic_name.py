"""N002 matrix-semantic-name: a matrix with a standard semantic that does not carry the name the semantic implies.

## What it does
Checks that a matrix declared with a standard transform semantic is named for what it does: WORLD →
`object_to_world`, VIEW → `world_to_view`, PROJECTION → `view_to_clip`, WORLDVIEW → `object_to_view`,
VIEWPROJECTION → `world_to_clip`, WORLDVIEWPROJECTION → `object_to_clip`, and the inverses reversed
(WORLDINVERSE → `world_to_object`, VIEWINVERSE → `view_to_world`, ...). A size suffix (`object_to_world4x3`)
is accepted.

The fix renames the matrix and every reference to it (when all are in the file and the name is free).

## Why is this bad?
`wvp` says what the matrix is made of, not what it does. `object_to_clip` says it maps object space to clip
space, so `mul(pos_object, object_to_clip)` reads as correct and `mul(pos_world, object_to_clip)` as wrong.

## Example
```hlsl
float4x4 wvp : WORLDVIEWPROJECTION;
```

Use instead:
```hlsl
float4x4 object_to_clip : WORLDVIEWPROJECTION;
```
"""
from __future__ import annotations

from ..context import is_matrix
from ..naming import IMPLIED_NAMES, has_implied_name
from ..registry import RENAME_FIX_SAFETY, rule


@rule("N002", "matrix-semantic-name", fixable=True, fix_safety=RENAME_FIX_SAFETY)
def check(ctx):
    for g in ctx.effect.globals:
        if not is_matrix(g.type) or g.semantic is None:
            continue
        implied = IMPLIED_NAMES.get(g.semantic.name)
        if implied is None or has_implied_name(g.name, implied):
            continue
        fix = ctx.rename_fix(g, implied, f"rename '{g.name}' to '{implied}'")
        yield ctx.diag("N002", f"matrix '{g.name}' with semantic {g.semantic.raw or g.semantic.name} should be "
                               f"named '{implied}'", g.span, fix)
