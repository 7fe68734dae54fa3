"""N001 vector-space-suffix: a position, direction, normal, tangent, light or view vector without a space suffix.

## What it does
Checks that every float vector (global, struct field, parameter or local) that holds a position, direction,
normal, tangent, binormal, light or view vector ends in a space suffix: `_object`, `_world`, `_view`,
`_clip`, `_tangent`, `_screen` or `_texture`. A vector is geometric when its semantic is POSITION, NORMAL,
TANGENT, BINORMAL or VPOS, or when the last word of its name is one of the recognised stems (`pos`,
`position`, `normal`, `tangent`, `binormal`, `light`, `view`, `eye`, `dir`, `direction`, `half`...).
`light_color` is not geometric (its last word is `color`).

When the space analysis knows the space of an unsuffixed local, parameter or struct field (every value
stored in it is in one space: through locals, struct fields, swizzles and function returns; a helper's
parameter from the calls, which all pass one space; a pixel shader's input from the vertex shader output
of the same pass under the same semantic), any float vector is reported with the name it should have, and
the fix renames it (every use in its function, or every `x.field` of its struct):
`'LightDir' holds a world-space vector: name it 'LightDir_world'`. Vectors whose space is not known this
way (uniforms, shader inputs from the application) are judged by their semantic and name as above.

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

```hlsl
float3 L = normalize(light_pos_world - pos_world);   // 'L' holds a world-space vector: name it 'L_world'
```

Use instead:
```hlsl
struct vs_in { float4 pos_object : POSITION; };
float3 L_world = normalize(light_pos_world - pos_world);
```
"""
from __future__ import annotations

from ..context import is_float_vector
from ..naming import VECTOR_SEMANTICS, name_space, tokens
from ..registry import RENAME_FIX_SAFETY, rule


@rule("N001", "vector-space-suffix", fixable=True, fix_safety=RENAME_FIX_SAFETY)
def check(ctx):
    stems = set(ctx.config.vector_stems)
    inferred = ctx.spaces.inferred
    owners = {id(f): st for st in ctx.effect.structs for f in st.fields}
    for name, typ, sem, span, owner in ctx.declarations():
        if not is_float_vector(typ) or name_space(name, ctx.config.spaces):
            continue
        known = inferred.get(id(owner))
        if known is not None and getattr(owner, "kind", "field") != "global":
            space = known[1]
            new = f"{name}_{space}"
            msg = f"rename '{name}' to '{new}'"
            if id(owner) in owners:
                fix = ctx.field_rename_fix(owners[id(owner)], owner, new, msg)
            else:
                fix = ctx.rename_fix(owner, new, msg)
            article = "an" if space[0] in "aeiou" else "a"
            yield ctx.diag("N001", f"'{name}' holds {article} {space}-space vector: name it '{new}'", span, fix)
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
