"""C014 loop-variable-after-loop: a `for`-init variable used after its loop.

## What it does
Reports the uses the front end accepted under HLSL's legacy scope rule (warning W0002): a variable declared
in a `for` statement's initializer and read or written after the loop has ended.

## Why is this bad?
fxc accepts it, but C, GLSL and every modern HLSL compiler (dxc) scope the variable to the loop, so the
code does not port as written, and a second `for (int i ...)` in the same block silently reuses the name.
fxtool's model already declares such a variable before its loop; the source should say so too.

## Example
```hlsl
for (int i = 0; i < count; i++) { if (done(i)) break; }
return i;
```

Use instead:
```hlsl
int i;
for (i = 0; i < count; i++) { if (done(i)) break; }
return i;
```
"""
from __future__ import annotations

from ...codes import W_LEGACY_FOR_SCOPE
from ..registry import rule


@rule("C014", "loop-variable-after-loop")
def check(ctx):
    for w in ctx.effect.warnings:
        if w.code == W_LEGACY_FOR_SCOPE:
            yield ctx.diag("C014", w.message, w.span)
