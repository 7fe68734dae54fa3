"""C011 integer-division: an integer division whose result is used as a float.

## What it does
Reports `a / b` with integer operands whose result is then converted to a floating-point type, such as
`float ratio = 1 / 2;` or `float t = index / count;` with `int` operands.

## Why is this bad?
The division truncates before the conversion: `1 / 2` is 0, not 0.5. It is almost always meant as a float
division.

## Example
```hlsl
float weight = 1 / 9;
```

Use instead:
```hlsl
float weight = 1.0 / 9;
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N
from ...ir.types import NumericType


def _is_int(t) -> bool:
    return isinstance(t, NumericType) and t.base in ("int", "uint")


@rule("C011", "integer-division")
def check(ctx):
    roots = [N.walk(g.init) for g in ctx.effect.globals if g.init is not None]
    roots += [ctx.scan_nodes[id(fn)] for fn in ctx.defined_functions]  # the conversions are among them
    for nodes in roots:
        for n in nodes:
            if isinstance(n, N.Convert) and n.kind == "base" and isinstance(n.type, NumericType) \
                    and n.type.is_float:
                e = n.expr
                if isinstance(e, N.Binary) and e.op == "/" and _is_int(e.type):
                    yield ctx.diag("C011", f"integer division converted to '{n.type}'; "
                                           f"write a float operand to divide in floating point", e.span)
