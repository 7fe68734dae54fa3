"""Statements in generated NumPy code: blocks, lane masks, if, loops, return, discard, break and continue.

Control flow on uniform values stays plain Python. Under a varying condition both sides of an `if` run, each
under its lane mask; `return`/`discard`/`break` retire lanes; a masked loop runs while any lane is active.
"""
from __future__ import annotations

import re

from ...diagnostics import error
from ...ir import nodes as N
from ...ir.types import NumericType
from ...codes import E_UNSUPPORTED
from .exprs import paren
from .varying import has_continue, retires


class Frame:
    """A function or masked loop: `base` is the mask variable of its active lanes (None = all lanes)."""

    def __init__(self, kind, base=None, loop_mask=None, iter_mask=None, plain=False):
        self.kind = kind  # "function" | "loop"
        self.base = base
        self.loop_mask = loop_mask  # lanes still looping (a masked loop)
        self.iter_mask = iter_mask  # lanes still in this iteration (a masked loop with continue)
        self.plain = plain  # a plain Python loop (uniform condition, no masked exits)


class StmtWriter:
    """The function writer's statements and masks (a mixin of program.NumpyFunctionWriter; `stmt_<Node>`)."""

    # ------------------------------------------------------------------ masks
    def refresh_mask(self):
        parts = []
        base = self.frames[-1].base
        if base is not None:
            parts.append(base)
        parts.extend(self.conds)
        if not parts:
            self.mask = None
        elif len(parts) == 1 and re.fullmatch(r"\w+", parts[0]):
            self.mask = parts[0]
        else:
            name = self.new_tmp("_m")
            self.emit(f"{name} = {' & '.join(parts)}")
            self.mask = name

    def store_var(self, name, value, t, mask):
        if mask is None:
            self.emit(f"{name} = {value}")
        elif isinstance(t, NumericType):
            self.emit(f"{name} = _rt.select({mask}, {value}, {name})")  # the lane axis is last: masks broadcast
        else:
            self.emit(f"{name} = _rt.sel({mask}, {value}, {name}, {self.gen.desc(t)})")

    # ------------------------------------------------------------------ statements
    def block(self, s):
        if isinstance(s, N.Block):
            for x in s.stmts:
                self.stmt(x)
                if isinstance(x, (N.Return, N.Discard, N.Break, N.Continue)):
                    break  # the rest of the block is unreachable
        else:
            self.stmt(s)

    def body(self, s):
        start = len(self.lines)
        self.block(s)
        if len(self.lines) == start:
            self.emit("pass")

    def stmt(self, s):
        m = getattr(self, "stmt_" + type(s).__name__, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"statement '{type(s).__name__}' is not supported", s.span)
        m(s)

    def stmt_Block(self, s):
        self.block(s)

    def stmt_DeclStmt(self, s):
        for v in s.vars:
            name = self.name_of(v)
            if v.init is None:
                self.emit(f"{name} = {self.gen.zero(v.type)}")
            else:
                self.emit(f"{name} = {self.value_copy(v.init)}")

    def stmt_ExprStmt(self, s):
        self.expr_stmt(s.expr)

    def expr_stmt(self, e):
        if isinstance(e, N.Assign):
            self.assign(e)
        elif isinstance(e, N.IncDec):
            self.incdec(e, want_value=False)
        elif isinstance(e, N.Binary) and e.op == ",":
            self.expr_stmt(e.left)
            self.expr_stmt(e.right)
        elif isinstance(e, (N.Call, N.IntrinsicCall)):
            code = self.expr(e)
            if not re.fullmatch(r"\w+|_r\d+\[0\]", code):
                self.emit(code)
        else:
            self.expr(e)  # evaluated for nested side effects only

    def stmt_If(self, s):
        if not self.varying(s.cond):
            c = self.expr(s.cond)
            self.emit(f"if {c}:")
            self.depth += 1
            self.body(s.then)
            self.depth -= 1
            if s.otherwise is not None:
                self.emit("else:")
                self.depth += 1
                self.body(s.otherwise)
                self.depth -= 1
            if retires(s, loop_level=False) and self.mask is not None:
                self.refresh_mask()
            return
        c = self.new_tmp("_c")
        self.emit(f"{c} = _rt.as_mask({self.expr(s.cond)})")
        saved_conds, saved_mask = list(self.conds), self.mask
        self.conds = saved_conds + [c]
        self.refresh_mask()
        self.block(s.then)
        if s.otherwise is not None:
            self.conds = saved_conds + [f"~{c}"]
            self.refresh_mask()
            self.block(s.otherwise)
        self.conds = saved_conds
        if retires(s, loop_level=True):
            self.refresh_mask()
        else:
            self.mask = saved_mask

    def stmt_For(self, s):
        masked = self.analysis.loop_masked(s, self.mask is not None)
        if isinstance(s, N.For) and s.init is not None:
            self.stmt(s.init)
        guard = self.new_tmp("_g")
        self.emit(f"{guard} = 0")
        sp = s.span
        limit = f"if {guard} > _rt.MAX_LOOP_ITERATIONS: _rt.loop_limit({sp.file!r}, {sp.line}, {sp.col})"
        if masked:
            self.masked_loop(s, guard, limit)
        else:
            self.plain_loop(s, guard, limit)

    stmt_While = stmt_DoWhile = stmt_For

    def loop_head(self, guard, limit):
        """`while True:` and its iteration guard; the body follows one level deeper."""
        self.emit("while True:")
        self.depth += 1
        self.emit(f"{guard} += 1")
        self.emit(limit)

    def plain_loop(self, s, guard, limit):
        """A loop on a uniform condition with no masked exits: a plain Python loop."""
        self.frames.append(Frame("loop", base=self.frames[-1].base, plain=True))
        saved_conds = self.conds
        self.loop_head(guard, limit)
        if isinstance(s, N.DoWhile):
            self.body(s.body)
            c = self.expr(s.cond)
            self.emit(f"if not {paren(c)}:")
            self.emit("    break")
        else:
            if s.cond is not None:
                c = self.expr(s.cond)
                self.emit(f"if not {paren(c)}:")
                self.emit("    break")
            self.body(s.body)
            if isinstance(s, N.For) and s.step is not None:
                self.expr_stmt(s.step)
        self.depth -= 1
        self.frames.pop()
        self.conds = saved_conds
        if retires(s.body, loop_level=False):
            self.refresh_mask()

    def masked_loop(self, s, guard, limit):
        """A loop whose lanes leave at different iterations: it runs while any lane of its mask is active."""
        loop_mask = self.new_tmp("_lp")
        self.emit(f"{loop_mask} = _rt.ones(_n)" if self.mask is None else f"{loop_mask} = {self.mask}")
        iter_mask = self.new_tmp("_it") if has_continue(s.body) else None
        frame = Frame("loop", base=loop_mask, loop_mask=loop_mask, iter_mask=iter_mask)
        saved_conds = self.conds
        self.frames.append(frame)
        self.conds = []
        self.loop_head(guard, limit)
        if not isinstance(s, N.DoWhile) and s.cond is not None:
            self.loop_test(s, frame)
        self.emit(f"if not {loop_mask}.any():")
        self.emit("    break")
        if iter_mask:
            self.emit(f"{iter_mask} = {loop_mask}")
            frame.base = iter_mask
        self.refresh_mask()
        self.block(s.body)
        frame.base = loop_mask
        self.refresh_mask()
        if isinstance(s, N.For) and s.step is not None:
            self.expr_stmt(s.step)
        if isinstance(s, N.DoWhile):
            self.loop_test(s, frame)
            self.emit(f"if not {loop_mask}.any():")
            self.emit("    break")
        self.depth -= 1
        self.frames.pop()
        self.conds = saved_conds
        self.refresh_mask()

    def loop_test(self, s, frame):
        """A masked loop's condition: a varying one retires the lanes where it fails, a uniform one ends it."""
        frame.base = frame.loop_mask
        self.refresh_mask()
        c = self.expr(s.cond)
        if self.varying(s.cond):
            self.emit(f"{frame.loop_mask} = {frame.loop_mask} & {paren(c)}")
        else:
            self.emit(f"if not {paren(c)}:")
            self.emit("    break")

    def _retire_lanes(self, m):
        """Lanes under mask `m` leave the function: update _live and every enclosing masked loop."""
        self.uses_live = True
        self.emit(f"_live = _live & ~{m}")
        for f in self.frames[1:]:
            if f.loop_mask:
                self.emit(f"{f.loop_mask} = {f.loop_mask} & ~{m}")
            if f.iter_mask:
                self.emit(f"{f.iter_mask} = {f.iter_mask} & ~{m}")
        if self.frames[0].base is None:
            self.frames[0].base = "_live"
        for f in self.frames[1:]:
            if f.plain and f.base is None:
                f.base = "_live"

    def stmt_Return(self, s):
        m = self.mask
        value = None
        if s.value is not None:
            value = self.expr(s.value) if m is None else self.value_copy(s.value)
        if m is None:
            self.emit(f"return {self.ret_tuple(value if value is not None else 'None')}")
            return
        self.uses_ret = True
        if value is not None:
            self.store_var("_ret", value, self.fn.return_type, m)
        if s is self.final_return and len(self.frames) == 1 and not self.conds:
            self.emit(f"return {self.ret_tuple('_ret')}")
            return
        self._retire_lanes(m)
        self.emit("if not _live.any():")
        self.emit(f"    return {self.ret_tuple('_ret')}")

    def stmt_Discard(self, s):
        m = self.mask
        self.emit(f"_st.discard({m})")
        if m is None:
            self.uses_ret = True
            self.emit(f"return {self.ret_tuple('_ret')}")
            return
        self.uses_ret = True
        self._retire_lanes(m)
        self.emit("if not _live.any():")
        self.emit(f"    return {self.ret_tuple('_ret')}")

    def _loop_frame(self):
        for f in reversed(self.frames):
            if f.kind == "loop":
                return f
        return None

    def stmt_Break(self, s):
        f = self._loop_frame()
        if f.plain:
            self.emit("break")
            return
        m = self.mask
        self.emit(f"{f.loop_mask} = {f.loop_mask} & ~{m}")
        if f.iter_mask:
            self.emit(f"{f.iter_mask} = {f.iter_mask} & ~{m}")

    def stmt_Continue(self, s):
        f = self._loop_frame()
        if f.plain:
            self.emit("continue")
            return
        self.emit(f"{f.iter_mask} = {f.iter_mask} & ~{self.mask}")
