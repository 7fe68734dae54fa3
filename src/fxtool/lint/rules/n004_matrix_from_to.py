"""N004 matrix-from-to-name: a matrix whose name is not of the form `<from>_to_<to>`.

## What it does
Checks that every matrix (global, struct field, parameter or local, arrays included) is named for the
transform it performs, `<from>_to_<to>` (`object_to_world`, `tangent_to_world3x3`, `bone_to_object`).
Matrices reported by N002 or N003 are not reported again, nor matrices whose name says they are not space
transforms (`color_matrix`, `blur_kernel`, `sh_coeffs`).

## Why is this bad?
A matrix named `tbn` or `m` leaves the reader to work out which space a product is in; `tangent_to_world`
states it, and lets the space analysis follow the transform.

## Example
```hlsl
float3x3 tbn = float3x3(tangent_object, binormal_object, normal_object);
```

Use instead:
```hlsl
float3x3 tangent_to_object = float3x3(tangent_object, binormal_object, normal_object);
```
"""
from __future__ import annotations

import re

from ..context import is_matrix
from ..naming import ABBREVIATIONS, IMPLIED_NAMES, squash, tokens
from ..registry import rule
from ...ir.types import ArrayType

_FROM_TO = re.compile(r"[A-Za-z0-9]_to_[A-Za-z0-9]")
# Matrices that are not space transforms (colour matrices, filter kernels) are not held to the convention.
_NOT_TRANSFORMS = frozenset("color colour tint grade kernel weights coeffs coefficients sh".split())


@rule("N004", "matrix-from-to-name")
def check(ctx):
    for name, typ, sem, span, owner in ctx.declarations():
        while isinstance(typ, ArrayType):
            typ = typ.elem
        if not is_matrix(typ) or _FROM_TO.search(name):
            continue
        if sem is not None and sem.name in IMPLIED_NAMES:
            continue  # N002
        if squash(name) in ABBREVIATIONS:
            continue  # N003
        if _NOT_TRANSFORMS & set(tokens(name)):
            continue
        yield ctx.diag("N004", f"matrix '{name}' is not named '<from>_to_<to>'", span)
