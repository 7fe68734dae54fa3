"""Control-flow facts about statements of the typed model, shared by type checking, lint and range analysis."""
from __future__ import annotations

from ..ir import nodes as N


def always_exits(s, through_loops: bool = True) -> bool:
    """True when control can never reach the end of statement `s`: every path returns or discards, or (with
    `through_loops`) breaks or continues out of the enclosing loop."""
    if isinstance(s, (N.Return, N.Discard)):
        return True
    if isinstance(s, (N.Break, N.Continue)):
        return through_loops
    if isinstance(s, N.Block):
        for x in s.stmts:
            if always_exits(x, through_loops):
                return True
            if not through_loops and always_exits(x, True):
                return False  # leaves the loop on some path: the code after it is unreachable
        return False
    if isinstance(s, N.If):
        return s.otherwise is not None and always_exits(s.then, through_loops) \
            and always_exits(s.otherwise, through_loops)
    if isinstance(s, N.DoWhile):
        return always_exits(s.body, False)  # a break in the body ends the loop, not the code after it
    return False
