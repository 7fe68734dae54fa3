"""C013 unreachable-code: statements after `return`, `discard`, `break` or `continue`.

## What it does
Reports the first statement of a block that follows a `return`, `discard`, `break` or `continue` (or an `if`
whose branches all end in one of them).

## Why is this bad?
The code never runs; it is either dead or was meant to run before the early exit. (`discard` in DX9 may let
the hardware keep executing, but the results are thrown away.)

## Example
```hlsl
if (alpha < 0.5) {
   discard;
   alpha = 0;
}
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N
from ...proc.flow import always_exits

_EXITS = (N.Return, N.Discard, N.Break, N.Continue)


# The statements directly inside a statement, in N.children's order (its expressions left out: they hold none).
_INNER_STATEMENTS = {
    N.Block: lambda s: s.stmts,
    N.If: lambda s: (s.then,) if s.otherwise is None else (s.then, s.otherwise),
    N.For: lambda s: (s.body,) if s.init is None else (s.init, s.body),
    N.While: lambda s: (s.body,), N.DoWhile: lambda s: (s.body,),
}


def _blocks(body):
    """Every Block of a function body (statements only: expressions hold no blocks)."""
    stack = [body]
    while stack:
        s = stack.pop()
        inner = _INNER_STATEMENTS.get(type(s))
        if inner is not None:
            if type(s) is N.Block:
                yield s
            stack.extend(inner(s))


@rule("C013", "unreachable-code")
def check(ctx):
    for fn in ctx.defined_functions:
        for n in _blocks(fn.body):
            for i, s in enumerate(n.stmts[:-1]):
                if always_exits(s):
                    what = type(s).__name__.lower() if isinstance(s, _EXITS) else "branches that all exit"
                    yield ctx.diag("C013", f"unreachable code after {what}", n.stmts[i + 1].span)
                    break
