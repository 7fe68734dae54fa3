"""C100 unused-noqa: a `// noqa` directive that suppresses nothing.

## What it does
Reports `// noqa` and `// noqa: CODE, ...` comments (and codes in them) that matched no diagnostic on their
line, and codes in `// fxtool: noqa: CODE` that matched nothing in the file. A code that is not enabled
cannot match, so it is reported as "non-enabled or unused".

## Why is this bad?
Stale suppressions hide the next real finding on that line, and they mislead readers into thinking the line
has a problem.

## Example
```hlsl
float3 normal_world = normalize(input.normal_world);  // noqa: N001
```
"""
from __future__ import annotations

from ..registry import rule


@rule("C100", "unused-noqa")
def check(ctx):
    # The engine reports these after suppression (it needs every other rule's findings first).
    return ()
