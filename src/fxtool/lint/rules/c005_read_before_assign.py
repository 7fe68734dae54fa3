"""C005 read-before-assign: a variable read before any assignment to it.

## What it does
Follows each function in statement order and reports the first read of a local declared without an
initializer, or of an `out` parameter, when no assignment to it (whole or partial) can have happened
before. Writes anywhere in a loop body count for the whole loop, and writes in either branch of an `if`
count after it, so only reads that are certainly of an unassigned value are reported.

## Why is this bad?
The value is undefined: drivers return zero, garbage, or the value from a previous invocation, so the
shader works on one GPU and not on another.

## Example
```hlsl
float3 result;
result *= saturate(dot(normal_world, light_world));
```

Use instead:
```hlsl
float3 result = light_color;
result *= saturate(dot(normal_world, light_world));
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N


def _writes_in(ctx, stmt) -> set:
    """The variables written anywhere in `stmt` (a statement, or the expression of a loop's step): by its
    expressions' accesses (ctx.accesses_of, shared with usage; an expression's writes include those of every
    expression inside it) and by declarations with an initializer."""
    out = set()
    stack = [stmt]
    while stack:
        s = stack.pop()
        if isinstance(s, N.Expr):
            out.update(var for kind, var, _ in ctx.accesses_of(s) if kind == "write")
            continue
        if isinstance(s, N.DeclStmt):
            out.update(v for v in s.vars if v.init is not None)
        stack.extend(c for c in N.children(s) if c is not None)
    return out


@rule("C005", "read-before-assign")
def check(ctx):
    for fn in ctx.defined_functions:
        pending = {p for p in fn.params if p.direction == "out"}
        assigned: set = set()
        reported: set = set()
        found = []

        def expr(e):
            for kind, var, node in ctx.accesses_of(e):
                if kind == "write":
                    assigned.add(var)
                elif var in pending and var not in assigned and var not in reported:
                    reported.add(var)
                    found.append((var, node))

        def stmt(s):
            kind = type(s)  # the node kinds are final classes: `type(s) is K` is `isinstance(s, K)`
            if kind is N.Block:
                for x in s.stmts:
                    stmt(x)
            elif kind is N.DeclStmt:
                for v in s.vars:
                    if v.init is not None:
                        expr(v.init)
                        assigned.add(v)
                    else:
                        pending.add(v)
            elif kind is N.ExprStmt:
                expr(s.expr)
            elif kind is N.If:
                expr(s.cond)
                stmt(s.then)
                if s.otherwise is not None:
                    stmt(s.otherwise)
            elif kind is N.For or kind is N.While or kind is N.DoWhile:
                if kind is N.For and s.init is not None:
                    stmt(s.init)
                assigned.update(_writes_in(ctx, s.body))
                if kind is N.For and s.step is not None:
                    assigned.update(_writes_in(ctx, s.step))
                if s.cond is not None:
                    expr(s.cond)
                stmt(s.body)
                if kind is N.For and s.step is not None:
                    expr(s.step)
            elif kind is N.Return:
                if s.value is not None:
                    expr(s.value)

        stmt(fn.body)
        for var, node in found:
            what = "out parameter" if var.kind == "param" else "local"
            yield ctx.diag("C005", f"{what} '{var.name}' is read before it is assigned", node.span)
