"""C012 shadowed-name: a local or parameter that hides a global or an enclosing variable of the same name.

## What it does
Reports parameters and locals named like a global variable, and locals declared in an inner block with the
name of a local or parameter of an enclosing block.

## Why is this bad?
Code below the declaration silently uses the inner variable; edits meant for the uniform (or the outer value)
change nothing, and readers cannot tell which one a line means.

## Example
```hlsl
float3 light_world;
float4 ps_main(ps_in input) : COLOR {
   float3 light_world = normalize(input.light_world);   // hides the uniform
```
"""
from __future__ import annotations

from ..registry import rule
from ...ir import nodes as N


@rule("C012", "shadowed-name")
def check(ctx):
    globals_ = {g.name: g for g in ctx.effect.globals}
    for fn in ctx.defined_functions:
        for p in fn.params:
            if p.name in globals_:
                yield ctx.diag("C012", f"parameter '{p.name}' shadows the global '{p.name}'", p.span)
        scopes = [{p.name: p for p in fn.params}]
        found = []

        def declare(v):
            g = globals_.get(v.name)
            outer = None
            for i in range(len(scopes) - 2, -1, -1):  # the enclosing scopes, innermost first
                if v.name in scopes[i]:
                    outer = scopes[i][v.name]
                    break
            if outer is not None:
                found.append((v, f"local '{v.name}' shadows the {outer.kind if outer.kind == 'local' else 'parameter'}"
                                 f" '{v.name}' of an enclosing block"))
            elif g is not None:
                found.append((v, f"local '{v.name}' shadows the global '{v.name}'"))
            scopes[-1][v.name] = v

        def stmt(s, new_scope=True):
            kind = type(s)  # the node kinds are final classes: `type(s) is K` is `isinstance(s, K)`
            if kind is N.Block:
                if new_scope:
                    scopes.append({})
                for x in s.stmts:
                    stmt(x)
                if new_scope:
                    scopes.pop()
            elif kind is N.DeclStmt:
                for v in s.vars:
                    declare(v)
            elif kind is N.If:
                stmt(s.then)
                if s.otherwise is not None:
                    stmt(s.otherwise)
            elif kind is N.For or kind is N.While or kind is N.DoWhile:
                scopes.append({})
                if kind is N.For and s.init is not None:
                    stmt(s.init)
                stmt(s.body)
                scopes.pop()

        stmt(fn.body, new_scope=False)
        for v, msg in found:
            yield ctx.diag("C012", msg, v.span)
