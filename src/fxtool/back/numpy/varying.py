"""Which values of a function may differ per lane, and which functions retire lanes (return, discard).

The NumPy generator runs uniform control flow as plain Python and varying control flow under lane masks; these
scans tell the two apart, conservatively ('varying' is always safe).
"""
from __future__ import annotations

from ...ir import nodes as N


def retires(node, loop_level=True):
    """Does a statement contain return/discard (or break/continue targeting the enclosing loop)?"""
    stack = [(node, False)]
    while stack:
        n, in_loop = stack.pop()
        if isinstance(n, (N.Return, N.Discard)):
            return True
        if isinstance(n, (N.Break, N.Continue)) and not in_loop and loop_level:
            return True
        if isinstance(n, N.Stmt):
            inner = in_loop or isinstance(n, (N.For, N.While, N.DoWhile))
            for c in N.children(n):
                if isinstance(c, N.Stmt):
                    stack.append((c, inner))
    return False


def has_continue(body):
    """Does a loop body contain a continue of that loop (not of a loop nested in it)?"""
    stack = [body]
    while stack:
        n = stack.pop()
        if isinstance(n, N.Continue):
            return True
        if isinstance(n, (N.For, N.While, N.DoWhile)):
            continue
        stack.extend(c for c in N.children(n) if isinstance(c, N.Stmt))
    return False


class VaryingAnalysis:
    """Which variables may hold different values per lane (conservative: 'varying' is always safe)."""

    def __init__(self, fn, is_entry, masked_start, varying_globals):
        self.fn = fn
        self.varying_ids = set()
        self.varying_globals = varying_globals
        for p in fn.params:
            if not (is_entry and "uniform" in p.storage):
                self.varying_ids.add(id(p))
        self.masked_start = masked_start
        if fn.body is not None:
            for _ in range(50):
                before = len(self.varying_ids)
                self.after_retire = masked_start
                self.stmt(fn.body, masked_start)
                if len(self.varying_ids) == before:
                    break

    def varying(self, e) -> bool:
        for n in N.walk(e):
            if isinstance(n, N.VarRef):
                v = n.var
                if id(v) in self.varying_ids or (v.kind == "global" and id(v) in self.varying_globals):
                    return True
            elif isinstance(n, N.Call):
                return True
            elif isinstance(n, N.IntrinsicCall) and n.name.startswith("tex"):
                return True
        return False

    def loop_masked(self, s, ctx) -> bool:
        cond = s.cond
        if cond is not None and self.varying(cond):
            return True
        if has_continue(s.body):
            return True
        if ctx and retires(s.body):
            return True
        return self._retire_under_varying(s.body)

    def _retire_under_varying(self, body) -> bool:
        stack = [(body, False)]
        while stack:
            n, var = stack.pop()
            if isinstance(n, (N.Return, N.Discard, N.Break, N.Continue)) and var:
                return True
            if isinstance(n, N.If):
                v2 = var or self.varying(n.cond)
                stack.append((n.then, v2))
                if n.otherwise is not None:
                    stack.append((n.otherwise, v2))
            elif isinstance(n, (N.For, N.While, N.DoWhile)):
                v2 = var or (n.cond is not None and self.varying(n.cond))
                stack.append((n.body, v2))
            elif isinstance(n, N.Block):
                stack.extend((c, var) for c in n.stmts)
        return False

    def mark(self, target, ctx, value_varying):
        v = N.lvalue_var(target)
        if v is None:
            return
        if ctx or value_varying or self._index_varying(target):
            if v.kind == "global":
                self.varying_globals.add(id(v))
            self.varying_ids.add(id(v))

    def _index_varying(self, target):
        e = target
        while isinstance(e, (N.Swizzle, N.MatrixSwizzle, N.Member, N.Index)):
            if isinstance(e, N.Index) and self.varying(e.index):
                return True
            e = e.base
        return False

    def exprs(self, e, ctx):
        for n in N.walk(e):
            if isinstance(n, N.Assign):
                self.mark(n.target, ctx, self.varying(n.value) or (n.op != "=" and self.varying(n.target)))
            elif isinstance(n, N.IncDec):
                self.mark(n.target, ctx, self.varying(n.target))
            elif isinstance(n, N.Call):
                for a, p in zip(n.args, n.function.params):
                    if p.direction != "in" and a is not None:
                        self.mark(a, True, True)
            elif isinstance(n, N.IntrinsicCall) and n.name in ("sincos", "modf", "frexp"):
                vary = any(self.varying(a) for a in n.args[:1])
                for a in n.args[1:]:
                    self.mark(a, ctx, vary)

    def stmt(self, s, ctx):
        ctx = ctx or self.after_retire
        if isinstance(s, N.Block):
            for x in s.stmts:
                self.stmt(x, ctx or self.after_retire)
        elif isinstance(s, N.DeclStmt):
            for v in s.vars:
                if v.init is not None:
                    self.exprs(v.init, ctx)
                    if self.varying(v.init):
                        self.varying_ids.add(id(v))
        elif isinstance(s, N.ExprStmt):
            self.exprs(s.expr, ctx)
        elif isinstance(s, N.If):
            self.exprs(s.cond, ctx)
            c2 = ctx or self.varying(s.cond)
            self.stmt(s.then, c2)
            if s.otherwise is not None:
                self.stmt(s.otherwise, c2)
            if c2 and retires(s, loop_level=False):
                self.after_retire = True
        elif isinstance(s, (N.For, N.While, N.DoWhile)):
            if isinstance(s, N.For) and s.init is not None:
                self.stmt(s.init, ctx)
            masked = self.loop_masked(s, ctx)
            c2 = ctx or masked
            if s.cond is not None:
                self.exprs(s.cond, c2)
            self.stmt(s.body, c2)
            if isinstance(s, N.For) and s.step is not None:
                self.exprs(s.step, c2)
            if c2 and retires(s.body, loop_level=False):
                self.after_retire = True
        elif isinstance(s, N.Return):
            if s.value is not None:
                self.exprs(s.value, ctx)
            if ctx:
                self.after_retire = True
        elif isinstance(s, N.Discard):
            if ctx:
                self.after_retire = True



def discarding_functions(functions) -> set:
    """ids of the functions that may discard a lane (discard, clip, or a call of such a function): they take the
    caller's mask and run masked from their start."""
    out = set()
    changed = True
    while changed:
        changed = False
        for f in functions:
            if id(f) in out or f.body is None:
                continue
            for n in N.walk(f.body):
                if isinstance(n, N.Discard) or (isinstance(n, N.IntrinsicCall) and n.name == "clip") \
                        or (isinstance(n, N.Call) and id(n.function) in out):
                    out.add(id(f))
                    changed = True
                    break
    return out


def global_writes(functions) -> dict:
    """id(function) -> ids of the globals it writes (by assignment, ++/--, or as an out argument of a call)."""
    out = {}
    for f in functions:
        if f.body is None:
            continue
        written = set()
        for n in N.walk(f.body):
            if isinstance(n, (N.Assign, N.IncDec)):
                v = N.lvalue_var(n.target)
                if v is not None and v.kind == "global":
                    written.add(id(v))
            if isinstance(n, N.Call):
                for a, p in zip(n.args, n.function.params):
                    if p.direction != "in" and a is not None:
                        v = N.lvalue_var(a)
                        if v is not None and v.kind == "global":
                            written.add(id(v))
        out[id(f)] = written
    return out


def add_computed_globals(globals_, varying_globals: set) -> None:
    """A global initialized by a function call (or from one that is) may hold one value per lane."""
    for g in globals_:
        if g.init is not None and any(
                isinstance(n, N.Call) or (isinstance(n, N.IntrinsicCall) and n.name.startswith("tex"))
                or (isinstance(n, N.VarRef) and id(n.var) in varying_globals) for n in N.walk(g.init)):
            varying_globals.add(id(g))
