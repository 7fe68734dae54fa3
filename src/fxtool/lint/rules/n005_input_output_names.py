"""N005 input-output-names: shader inputs and outputs named `in`/`out`/`IN`/`OUT`/`i`/`o` instead of `input`/`output`.

## What it does
Checks the parameters and locals that hold a shader's input or output structure (a struct-typed variable, or
any parameter of a function bound as a vertex or pixel shader) and reports the short names `IN`, `OUT`,
`In`, `Out`, `i`, `o` (and `in`/`out`, which are HLSL keywords). Integer loop counters named `i` are not
reported. The fix renames the variable and every reference to `input` (`IN`, `i`) or `output` (`OUT`, `o`),
unless that name is already used in the function.

## Why is this bad?
`IN.pos` and `OUT.pos` are easy to confuse in a diff; `input` and `output` read as words, as the seed's
convention asks.

## Example
```hlsl
vs_out vs_main(vs_in IN) { vs_out OUT; OUT.pos_clip = mul(IN.pos_object, object_to_clip); return OUT; }
```

Use instead:
```hlsl
vs_out vs_main(vs_in input) { vs_out output; output.pos_clip = mul(input.pos_object, object_to_clip); return output; }
```
"""
from __future__ import annotations

from ...ir.types import struct_of
from ..registry import RENAME_FIX_SAFETY, rule

_SHORT = {"in": "input", "IN": "input", "In": "input", "i": "input",
          "out": "output", "OUT": "output", "Out": "output", "o": "output"}


@rule("N005", "input-output-names", fixable=True, fix_safety=RENAME_FIX_SAFETY)
def check(ctx):
    for fn in ctx.defined_functions:
        entry = id(fn) in ctx.entries
        for v in list(fn.params) + list(fn.locals):
            new = _SHORT.get(v.name)
            if new is None:
                continue
            if struct_of(v.type) is None and not (entry and v.kind == "param"):
                continue
            if v.kind == "param" and v.direction == "out":
                new = "output"
            fix = ctx.rename_fix(v, new, f"rename '{v.name}' to '{new}'")
            yield ctx.diag("N005", f"shader {new} '{v.name}' should be named '{new}'", v.span, fix)
