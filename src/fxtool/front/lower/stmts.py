"""Lowering of statements: blocks and scopes, if/for/while/do, `switch` with its breaks, and hoisting."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import nodes as N
from ...ir.types import BOOL, ERROR, INT, VOID, NumericType, vector
from ...proc.constfold import const_value
from ..lalr import Tree
from ...codes import (E_ARGS, E_ATTRIBUTE, E_BAD_STMT, E_CONST, E_LVALUE, E_REDEFINED, E_SWITCH_EXIT, E_TYPE,
                      E_UNROLL)
from .util import counted_trips, is_void


class StmtLowering:
    """Statements: the `stmt_<rule>` handlers, blocks and scopes, `switch` as an if-chain, and the hoisting of
    legacy-scoped loop variables and case declarations."""

    def block(self, t: Tree, new_scope: bool = True) -> N.Block:
        if new_scope:
            self.scopes.append({})
        stmts = []
        for c in t.children:
            stmts.extend(self.stmts(c))
        if self.hoisted:
            stmts = self.hoist_loop_vars(stmts)
        if new_scope:
            self.scopes.pop()
        return N.Block(self.span(t), stmts)

    def hoist_loop_vars(self, stmts: list) -> list:
        """Legacy scope made standard: a loop whose init variable is used after it is declared before it."""
        out = []
        for s in stmts:
            if isinstance(s, N.For) and isinstance(s.init, N.DeclStmt) \
                    and any(id(v) in self.hoisted for v in s.init.vars):
                out.append(s.init)
                s.init = None
            out.append(s)
        return out

    def stmts(self, t) -> list:
        """A statement, preceded by the declaration of the temporaries its expressions need (components)."""
        outer, self.pending = self.pending, []
        try:
            handler = getattr(self, "stmt_" + t.data, None)
            if handler is None:
                raise AssertionError(t.data)
            s = handler(t)
            temps = self.pending
        finally:
            self.pending = outer
        out = [N.DeclStmt(self.span(t), temps)] if temps else []
        return out + ([s] if s is not None else [])

    def stmt(self, t) -> N.Stmt | None:
        """A statement in a place that holds one (its temporaries' declaration in a block with it)."""
        out = self.stmts(t)
        return out[0] if len(out) == 1 else N.Block(self.span(t), out) if out else None

    def stmt_block(self, t) -> N.Block:
        return self.block(t)

    def stmt_local_decl(self, t) -> N.DeclStmt:
        return self.local_decl(t)

    def stmt_typedef_decl(self, t) -> None:
        """`typedef T name;` in a function: the name holds to the function's end (top_function)."""
        self.top_typedef_decl(t)
        return None

    def stmt_local_struct(self, t) -> None:
        """`struct S { ... };` in a function."""
        self.top_struct_def(t.children[0])
        return None

    def stmt_local_struct_decl(self, t) -> N.DeclStmt:
        """`struct S { ... } s;` in a function: the struct (type_of defines it), then locals of it."""
        return self.local_decl(Tree("local_decl", t.children, t.meta))

    def stmt_expr_stmt(self, t) -> N.Stmt:
        sp = self.span(t)
        node = t.children[0]
        if isinstance(node, Tree) and node.data == "assign" and isinstance(node.children[0], Tree) \
                and node.children[0].data == "construct":
            return self.construct_assign(node, sp)
        return N.ExprStmt(sp, self.expr(node))

    def stmt_empty_stmt(self, t) -> None:
        return None

    def stmt_if_stmt(self, t) -> N.If:
        sp = self.span(t)
        attrs = self.attributes(t.children[0])
        cond = self.condition(t.children[1])
        then = self.sub_stmt(t.children[2])
        other = self.sub_stmt(t.children[3]) if len(t.children) > 3 and t.children[3] is not None else None
        return N.If(sp, cond, then, other, attrs)

    def stmt_for_stmt(self, t) -> N.For:
        sp = self.span(t)
        attrs = self.attributes(t.children[0])
        self.scopes.append({})
        init_node = t.children[1]
        if init_node.data == "local_decl":
            init = self.local_decl(init_node)
        else:
            e = init_node.children[0] if init_node.children else None
            init = N.ExprStmt(self.span(e), self.expr(e)) if e is not None else None
        cond = self.condition(t.children[2]) if t.children[2] is not None else None
        step = self.expr(t.children[3]) if t.children[3] is not None else None
        count = self.unroll_count(t.children[0])
        if count is not None and self.func is not None:
            # fxc unrolls [unroll(n)] n times: the loop ends there even if its condition holds (unroll.shader_test)
            counter = self.temp(INT, N.Literal(INT, sp, 0), sp)
            if isinstance(init, N.DeclStmt):
                init.vars.append(counter)  # declared with the loop's own variables
            else:
                self.pending.append(counter)
            within = N.Binary(BOOL, sp, "<", N.VarRef(INT, sp, counter), N.Literal(INT, sp, count))
            cond = within if cond is None else N.Binary(BOOL, sp, "&&", cond, within)
            bump = N.IncDec(INT, sp, "++", N.VarRef(INT, sp, counter), False)
            step = bump if step is None else N.Binary(step.type, sp, ",", step, bump)
        body = self.loop_body(t.children[4])
        self.scopes.pop()
        if isinstance(init, N.DeclStmt):
            for v in init.vars:
                self.scopes[-1][("loop", v.name)] = v
        loop = N.For(sp, init, cond, step, body, attrs)
        bare_unroll = any(str(a.children[0]).lower() == "unroll" and len(a.children) == 1
                          for a in (t.children[0].children if t.children[0] is not None else ()))
        if bare_unroll and counted_trips(loop, UNROLL_LIMIT) == UNROLL_LIMIT:
            self.error(E_UNROLL, f"[unroll] of a loop of {UNROLL_LIMIT} iterations or more: fxc gives up (give the "
                       "count, [unroll(n)], or use [loop])", sp)
        return loop

    def stmt_while_stmt(self, t) -> N.While:
        sp = self.span(t)
        attrs = self.attributes(t.children[0])
        cond = self.condition(t.children[1])
        body = self.loop_body(t.children[2])
        return N.While(sp, cond, body, attrs)

    def stmt_do_stmt(self, t) -> N.DoWhile:
        sp = self.span(t)
        attrs = self.attributes(t.children[0])
        body = self.loop_body(t.children[1])
        return N.DoWhile(sp, body, self.condition(t.children[2]), attrs)

    def loop_body(self, t) -> N.Stmt:
        """A loop's body: `break` and `continue` in it belong to the loop, not to a switch around it."""
        self.loop_depth += 1
        outer_switch, self.switch_depth = self.switch_depth, 0
        body = self.sub_stmt(t)
        self.loop_depth -= 1
        self.switch_depth = outer_switch
        return body

    def stmt_break_stmt(self, t) -> N.Break:
        sp = self.span(t)
        if self.switch_depth:
            return N.Break(sp)  # ends the innermost switch (see stmt_switch_stmt)
        self.check_in_loop("break", sp)
        return N.Break(sp)

    def stmt_continue_stmt(self, t) -> N.Continue:
        sp = self.span(t)
        self.check_in_loop("continue", sp)
        if self.switch_depth and self.loop_depth:  # fxc before SM 6: a switch has no `continue`
            self.error(E_SWITCH_EXIT, "'continue' inside a switch (fxc before shader model 6 refuses it; move it "
                       "after the switch)", sp)
        return N.Continue(sp, self.looped_switches > 0)

    def check_in_loop(self, word: str, sp: Span) -> None:
        if self.loop_depth == 0:
            self.error(E_BAD_STMT, f"'{word}' outside a loop", sp)

    def stmt_return_stmt(self, t) -> N.Return:
        sp = self.span(t)
        value = t.children[0] if t.children else None
        ret = self.func.return_type if self.func else VOID
        if value is None:
            if not is_void(ret) and ret is not ERROR:
                self.error(E_TYPE, f"function must return a value of type '{ret}'", sp)
            return N.Return(sp, None, self.looped_switches > 0)
        e = self.expr(value)
        if is_void(ret):
            self.error(E_TYPE, "void function cannot return a value", e.span)
            return N.Return(sp, e, self.looped_switches > 0)
        return N.Return(sp, self.convert(e, ret), self.looped_switches > 0)

    def stmt_discard_stmt(self, t) -> N.Discard:
        return N.Discard(self.span(t))

    def stmt_switch_stmt(self, t: Tree) -> N.Stmt:
        """`switch` lowered to an if-chain with C fall-through: a flag `go` turns on at the matching label (or at
        `default` when no label matches) and stays on through later groups until a `break` ends the switch.
        Each group runs under `if (go)`; a `break` switches `go` off, and what follows a statement that can
        break runs under `if (go)` too (an early break skips the rest of its case and the later groups)."""
        sp = self.span(t)
        sel = self.expr(t.children[1])
        if sel.type is ERROR:
            return None
        if not (isinstance(sel.type, NumericType) and sel.type.is_scalar):
            self.error(E_TYPE, f"switch selector must be a scalar, not '{sel.type}'", sel.span)
            return None
        if sel.type.is_float:
            self.error(E_TYPE, f"switch selector must be an integer, not '{sel.type}'", sel.span)
            return None
        sel = self.convert(sel, INT)
        groups = []  # [labels (int values or "default"), statements]
        self.switch_depth += 1
        looped = self.loop_depth > 0
        self.looped_switches += looped
        self.scopes.append({})
        for item in t.children[2:]:
            if isinstance(item, Tree) and item.data in ("case_label", "default_label"):
                if not groups or groups[-1][1]:
                    groups.append([[], []])
                if item.data == "default_label":
                    groups[-1][0].append("default")
                    continue
                e = self.expr(item.children[0])
                v = const_value(e)
                if e.type is not ERROR and not isinstance(v, (int, float)):
                    self.error(E_CONST, "case label must be a constant", e.span)
                    continue
                groups[-1][0].append(int(v) if v is not None else 0)
            elif groups:
                groups[-1][1].extend(self.stmts(item))
            else:
                self.error(E_BAD_STMT, "statement in a switch before any case label", self.span(item))
        self.scopes.pop()
        self.switch_depth -= 1
        self.looped_switches -= looped
        self.check_case_ends(groups, sp)
        labels = [x for g in groups for x in g[0] if x != "default"]
        if len(set(labels)) != len(labels):
            self.error(E_REDEFINED, "duplicate case label in switch", sp)
        if sum(x == "default" for g in groups for x in g[0]) > 1:
            self.error(E_REDEFINED, "more than one default label in switch", sp)
        sel_var = self.temp(INT, sel, sp)
        go_var = self.temp(BOOL, N.Literal(BOOL, sp, False), sp)
        ref = lambda v: N.VarRef(v.type, sp, v)  # noqa: E731
        set_go = lambda value: N.ExprStmt(sp, N.Assign(BOOL, sp, "=", ref(go_var), N.Literal(BOOL, sp, value)))  # noqa: E731

        def equals(values):
            cond = None
            for c in values:
                test = N.Binary(BOOL, sp, "==", ref(sel_var), N.Literal(INT, sp, c))
                cond = test if cond is None else N.Binary(BOOL, sp, "||", cond, test)
            return cond

        out = [N.DeclStmt(sp, [sel_var, go_var])]
        # the cases share one scope (C): their declarations move before the chain, initializers stay in place
        for g in groups:
            g[1] = [x for st in g[1] for x in self.hoist_case_decl(st, out[0])]
        for values, stmts in groups:
            cond = equals([v for v in values if v != "default"])
            if "default" in values:
                none = equals(labels)
                default = N.Literal(BOOL, sp, True) if none is None else N.Unary(BOOL, sp, "!", none)
                cond = default if cond is None else N.Binary(BOOL, sp, "||", cond, default)
            out.append(N.If(sp, cond, set_go(True), None))
            stmts = _lower_breaks(stmts, lambda: set_go(False), lambda: ref(go_var))
            out.append(N.If(sp, ref(go_var), N.Block(sp, stmts), None))
        if any("default" in g[0] for g in groups) and \
                not any(next(_switch_breaks(x), None) for g in groups for x in g[1]):
            # with a default and no break, `go` is on by the last group: run it as it is, so a switch whose
            # cases all return is seen to return on every path
            out[-1] = out[-1].then
        return N.Block(sp, out)

    def check_case_ends(self, groups: list, sp) -> None:
        """fxc's switch rules before SM 6, as far as vkd3d's suite shows them: a case group that can only fall
        into the next one (no `break`, not ending in `return` or `continue`) is refused, as is a last group
        ending in `discard` without a `break`, and a last label without a statement. (A last group of other
        statements without a `break`: accepted, fxc's answer unknown; docs/language.md.)"""
        for i, (values, stmts) in enumerate(groups):
            last = i == len(groups) - 1
            if not stmts:
                self.error(E_BAD_STMT, "the last case of a switch needs a statement ('break;')", sp)
                continue
            if any(next(_switch_breaks(x), None) for x in stmts) or isinstance(stmts[-1], (N.Return, N.Continue)):
                continue
            if not last or isinstance(stmts[-1], N.Discard):
                self.error(E_BAD_STMT, "a case without a 'break' must end with 'return' (fxc refuses a case that "
                           "can only fall through)", stmts[-1].span)

    def hoist_case_decl(self, st: N.Stmt, decl: N.DeclStmt) -> list:
        """A declaration of a switch case moved to `decl` (so a later case sees it), leaving the assignments of
        its initializers; const declarations stay (they need their initializer)."""
        if not isinstance(st, N.DeclStmt) or any(v.is_const for v in st.vars):
            return [st]
        out = []
        for v in st.vars:
            decl.vars.append(v)
            if v.init is not None:
                init, v.init = v.init, None
                out.append(N.ExprStmt(st.span, N.Assign(v.type, st.span, "=", N.VarRef(v.type, st.span, v), init)))
        return out

    def construct_assign(self, node: Tree, sp: Span) -> N.Stmt:
        """`float4(a, b) = value;` (fxc accepts a constructor of l-values as a target): a temporary holds the
        value, then each argument is assigned its components, in order."""
        target, op_tok, value_node = node.children
        if str(op_tok) != "=":
            self.error(E_LVALUE, f"'{op_tok}' on a constructor target: only '=' can spread a value", sp)
            return N.ExprStmt(sp, self.bad(sp))
        ty = self.type_of(target.children[0])
        parts = [self.expr(a) for a in target.children[1].children if a is not None]
        value = self.expr(value_node)
        if ty is ERROR or value.type is ERROR or any(p.type is ERROR for p in parts):
            return N.ExprStmt(sp, self.bad(sp))
        if not isinstance(ty, NumericType) or not all(isinstance(p.type, NumericType) for p in parts):
            self.error(E_TYPE, "a constructor target must build a numeric vector from numeric l-values", sp)
            return N.ExprStmt(sp, self.bad(sp))
        total = sum(p.type.components for p in parts)
        if total != ty.components:
            self.error(E_ARGS, f"'{ty}' needs {ty.components} components, {total} given", sp)
            return N.ExprStmt(sp, self.bad(sp))
        if not all(self.check_lvalue(p) for p in parts):
            return N.ExprStmt(sp, self.bad(sp))
        tmp = self.temp(ty, self.convert(value, ty), sp)
        out: list = [N.DeclStmt(sp, [tmp])]
        at = 0
        for p in parts:
            n = p.type.components
            src = N.VarRef(ty, sp, tmp)
            piece = N.Swizzle(vector(ty.base, n), sp, src,
                              tuple(range(at, at + n)), "xyzw"[at:at + n])
            out.append(N.ExprStmt(sp, N.Assign(p.type, sp, "=", p, self.convert(piece, p.type))))
            at += n
        return N.Block(sp, out)

    def sub_stmt(self, t) -> N.Stmt:
        """A statement that forms its own scope (if/loop bodies)."""
        self.scopes.append({})
        s = self.stmt(t)
        self.scopes.pop()
        return s if s is not None else N.Block(self.span(t), [])

    def attributes(self, t) -> tuple:
        out = []
        for a in t.children if t is not None else ():
            name = str(a.children[0]).lower()
            clash = next((o for o in out if o == name or frozenset((o, name)) in _CONTRADICTING_ATTRIBUTES), None)
            if clash is not None:  # fxc refuses both (X3524 and a duplicate-attribute error)
                what = "given twice" if clash == name else f"contradicts [{clash}]"
                self.error(E_ATTRIBUTE, f"attribute [{name}] {what}", self.span(a))
            out.append(name)
        return tuple(out)

    def unroll_count(self, t) -> int | None:
        """n of an `[unroll(n)]` attribute with a constant positive n, else None."""
        for a in t.children if t is not None else ():
            if str(a.children[0]).lower() == "unroll" and len(a.children) > 1 and a.children[1] is not None:
                k = const_value(self.expr(a.children[1]))
                if isinstance(k, int) and not isinstance(k, bool) and k > 0:
                    return k
        return None

    def condition(self, t) -> N.Expr:
        e = self.expr(t)
        if e.type is ERROR:
            return e
        if isinstance(e.type, NumericType) and e.type.is_scalar:
            return self.convert(e, BOOL)
        # fxc refuses a vector condition: an if/while/for/do condition converts to bool without truncating
        self.error(E_TYPE, f"condition must be a scalar, not '{e.type}'", e.span)
        return self.bad(e.span)


UNROLL_LIMIT = 1024  # fxc's X3511: a bare [unroll] gives up at 1024 iterations (unroll.shader_test)
_CONTRADICTING_ATTRIBUTES = {frozenset(p) for p in (("branch", "flatten"), ("loop", "unroll"), ("fastopt", "unroll"))}


def _switch_breaks(s):
    """`break` statements of a switch case that would end the switch (not those of loops inside it)."""
    if isinstance(s, N.Break):
        yield s
    elif isinstance(s, N.Block):
        for x in s.stmts:
            yield from _switch_breaks(x)
    elif isinstance(s, N.If):
        yield from _switch_breaks(s.then)
        if s.otherwise is not None:
            yield from _switch_breaks(s.otherwise)


def _lower_breaks(stmts: list, stop, go) -> list:
    """A switch case's statements with each `break` that ends the switch replaced by `stop()` (go = false):
    what follows a break is dropped, what follows a statement that may break runs under `if (go())`."""
    out = []
    for i, s in enumerate(stmts):
        if isinstance(s, N.Break):
            out.append(stop())
            return out
        if next(_switch_breaks(s), None) is None:
            out.append(s)
            continue
        out.append(_lower_break_stmt(s, stop, go))
        rest = _lower_breaks(stmts[i + 1:], stop, go)
        if rest:
            out.append(N.If(s.span, go(), N.Block(s.span, rest), None))
        return out
    return out


def _lower_break_stmt(s, stop, go):
    if isinstance(s, N.Break):
        return stop()
    if isinstance(s, N.Block):
        return N.Block(s.span, _lower_breaks(s.stmts, stop, go))
    if isinstance(s, N.If):
        otherwise = None if s.otherwise is None else _lower_break_stmt(s.otherwise, stop, go)
        return N.If(s.span, s.cond, _lower_break_stmt(s.then, stop, go), otherwise, s.attributes)
    return s
