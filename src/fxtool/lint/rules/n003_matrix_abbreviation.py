"""N003 matrix-abbreviation: a matrix named by an abbreviation such as `wvp`, `mvp`, `wv`, `vp`, `world` or `proj`.

## What it does
Checks matrices without a standard semantic (N002 covers those) whose name is a common abbreviation of a
transform: `wvp`/`mvp`/`worldViewProj` → `object_to_clip`, `wv`/`mv` → `object_to_view`, `vp`/`viewProj` →
`world_to_clip`, `world`/`model` → `object_to_world`, `view` → `world_to_view`, `proj`/`projection` →
`view_to_clip`, `viewInverse` → `view_to_world`. The message gives the suggested name; the fix renames the
matrix and all its references when that is safe.

## Why is this bad?
An abbreviation hides the direction of the transform; the convention's `<from>_to_<to>` names make a matrix
applied to a vector of the wrong space visible (S001).

## Example
```hlsl
float4x4 mvp;
```

Use instead:
```hlsl
float4x4 object_to_clip;
```
"""
from __future__ import annotations

from ..context import is_matrix
from ..naming import ABBREVIATIONS, IMPLIED_NAMES, squash
from ..registry import RENAME_FIX_SAFETY, rule


@rule("N003", "matrix-abbreviation", fixable=True, fix_safety=RENAME_FIX_SAFETY)
def check(ctx):
    for name, typ, sem, span, owner in ctx.declarations():
        if not is_matrix(typ) or (sem is not None and sem.name in IMPLIED_NAMES):
            continue
        suggested = ABBREVIATIONS.get(squash(name))
        if suggested is None:
            continue
        fix = None
        if hasattr(owner, "kind"):
            fix = ctx.rename_fix(owner, suggested, f"rename '{name}' to '{suggested}'")
        yield ctx.diag("N003", f"matrix '{name}' is an abbreviation; name it for what it does: '{suggested}'",
                       span, fix)
