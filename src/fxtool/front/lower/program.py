"""The Lowerer assembled from its seam mixins, with scopes, diagnostics, the whole-program checks and `lower()`."""
from __future__ import annotations

import re

from ...diagnostics import Diagnostic, FxError, Span
from ...ir import nodes as N
from ...ir.types import ERROR, Type
from ...proc.profiles import profile_error
from ...proc.reach import first_reachable
from ..lalr import Token, Tree
from ...codes import (E_CONST, E_NO_FUNCTION, E_RECURSION, E_REDEFINED, E_SYNTAX, E_TECH_FUNCTION, E_UNDECLARED,
                      E_VS_DISCARD, W_LEGACY_FOR_SCOPE)
from .calls import CallLowering
from .decls import DeclLowering
from .effect import EffectLowering
from .exprs import ExprLowering
from .intrinsics import IntrinsicLowering
from .lvalues import LvalueLowering
from .stmts import StmtLowering

_KEYWORD_NAMES = frozenset(("technique10", "technique11", "fxgroup", "string", "String"))

# names of these errors are quoted in the message: a name lost to a syntax error (lint mode) reports nothing
_UNKNOWN_NAME = (E_UNDECLARED, E_NO_FUNCTION, E_TECH_FUNCTION)
_QUOTED = re.compile(r"'(\w+)'")


class Lowerer(DeclLowering, StmtLowering, ExprLowering, LvalueLowering, CallLowering, IntrinsicLowering,
              EffectLowering):
    """Lowers one parse tree: the seam mixins hold the `top_`, `stmt_` and `expr_` handlers, this class the state
    they share (scopes, the function being lowered, pending temporaries) and the whole-program checks."""

    def __init__(self, pre, filename: str, recover: bool = False, lost_names=frozenset()):
        self.preprocessed = pre
        self.pack_pragmas: list = []
        self.recover = recover  # lint mode: errors go to effect.errors instead of raising
        self.lost_names = lost_names  # declared by declarations lost to syntax errors (lint mode)
        self.filename = filename
        self.diags: list = []
        self.warnings: list = list(getattr(pre, "warnings", []))
        self.scopes: list = [{}]
        self.types: dict = {}  # struct and typedef names -> Type
        self.typedef_majority: dict = {}  # matrix typedef name -> the row_major/column_major it was declared with
        self.array_typedefs: set = set()  # typedef names of array types (a majority modifier cannot apply)
        self.functions: dict = {}  # name -> list[Function]
        self.effect = N.Effect(filename, [], [], [], [])
        self.func: N.Function | None = None
        self.loop_depth = 0
        self.switch_depth = 0  # > 0 while lowering a switch body outside any loop nested in it
        self.looped_switches = 0  # switches being lowered that a loop holds (their returns, continues: SM 4)
        self.temp_count = 0
        self.uniform_defaults_read: list = []  # (uniform, VarRef in its initializer)
        self.sampler_dims: dict = {}  # id of a plain `sampler` -> (dimension, the first lookup reading it)
        self.bindings: list = []  # every compile <profile> entry(...), checked against its profile at the end
        self.pending: list = []  # temporaries the statement being lowered needs declared before it (components)
        self.hoisted: set = set()  # ids of for-init variables used after their loop
        self.written_uniforms: dict = {}  # id -> uniform globals that functions write (W0004)
        # plain shader files (.vsh/.psh/.hlsl) are not effects: a write to a uniform is an error there
        self.plain_file = filename.lower().endswith((".vsh", ".psh", ".hlsl", ".vs", ".ps"))

    def span(self, node) -> Span:
        if isinstance(node, Token):
            return self.preprocessed.span(node.line, node.column, node.end_line or node.line,
                                          node.end_column or node.column + len(node.value))
        m = node.meta
        if getattr(m, "empty", True):
            for c in node.children:
                if isinstance(c, (Tree, Token)):
                    return self.span(c)
            return Span(self.filename, 1, 1)
        return self.preprocessed.span(m.line, m.column, m.end_line, m.end_column)

    def error(self, code: str, msg: str, span: Span, notes=()) -> None:
        if code in _UNKNOWN_NAME and self.lost_names:
            m = _QUOTED.search(msg)
            if m and m.group(1) in self.lost_names:
                return  # a follow-on error of the syntax error that lost the declaration
        self.diags.append(Diagnostic(code, msg, span, "error", list(notes)))

    def warn(self, code: str, msg: str, span: Span) -> None:
        self.warnings.append(Diagnostic(code, msg, span, "warning"))

    def lookup(self, name: str) -> N.Variable | None:
        for scope in reversed(self.scopes):
            v = scope.get(name)
            if v is not None:
                return v
            v = scope.get(("loop", name))
            if v is not None:
                # fxc's legacy scope: a for-init variable is still visible after its loop
                if id(v) not in self.hoisted:
                    self.hoisted.add(id(v))
                    self.warn(W_LEGACY_FOR_SCOPE, f"'{name}' is used after the for loop that declares it (legacy HLSL "
                                       "scope, which fxc accepts): the declaration is moved before the loop", v.span)
                return v
        return None

    def reserved_name(self, name: str, sp: Span) -> None:
        """fxc's lexer reads these as keywords wherever they stand (`technique` in any case), so a variable or type
        of that name is a syntax error there; fxtool's contextual lexer reads them as names."""
        if name.lower() == "technique" or name in _KEYWORD_NAMES:
            self.error(E_SYNTAX, f"'{name}' is a keyword and cannot name a variable or type", sp)

    def declare(self, var: N.Variable) -> None:
        self.reserved_name(var.name, var.span)
        scope = self.scopes[-1]
        old = scope.get(var.name)
        if old is not None:
            self.error(E_REDEFINED, f"redefinition of '{var.name}'", var.span,
                       [(old.span, f"'{var.name}' was first declared here")])
            return
        if len(self.scopes) == 1 and var.name in self.functions:
            self.error(E_REDEFINED, f"'{var.name}' is already declared as a function", var.span)
            return
        scope[var.name] = var

    def temp(self, ty: Type, init: N.Expr | None, sp: Span) -> N.Variable:
        """A compiler temporary local, `fx_tmpN` (a plain name, as GLSL and Python need one)."""
        self.temp_count += 1
        var = N.Variable(f"fx_tmp{self.temp_count}", ty, "local", sp, frozenset(), init=init, synthetic=True)
        if self.func is not None:
            self.func.locals.append(var)
        return var

    def packing_at(self, sp: Span) -> str:
        """The matrix packing a declaration at `sp` gets from the #pragma pack_matrix lines before it (fxc applies
        each to what follows); column_major before any."""
        mode = "column_major"
        for p, m in self.pack_pragmas:
            if p.file == sp.file and (p.line, p.col) < (sp.line, sp.col):
                mode = m
        return mode

    def bad(self, sp: Span, *parts) -> N.Expr:
        """The expression of an error: type ERROR (no follow-on errors), keeping the operands that lowered."""
        return N.Invalid(ERROR, sp,
                         [p for p in parts if p is not None and not (isinstance(p, N.Invalid) and not p.parts)])

    def lower(self, tree: Tree, memo=None) -> N.Effect:
        """The Effect of `tree`. `memo`: an object that keeps the record of the last lowering of the same document
        (an editor's buffer: front.incremental.Pieces), from which only the function bodies an edit changed are
        lowered again (reuse.py); the result is the same."""
        self.read_pragmas()
        items = [item for item in tree.children if isinstance(item, Tree)]
        if memo is None:
            for item in items:
                self.top(item)
        else:
            from .reuse import lower_items
            lower_items(self, items, memo)
        return self.finish()

    def read_pragmas(self) -> None:
        self.pack_pragmas = []  # (span, mode) of each #pragma pack_matrix: it packs the declarations after it
        for pragma_span, text in self.preprocessed.pragmas:
            t = text.replace(" ", "").lower()
            if t.startswith("pack_matrix("):
                mode = t[len("pack_matrix("):].rstrip(")")
                if mode in ("row_major", "column_major"):
                    self.effect.pack_matrix = mode
                    self.pack_pragmas.append((pragma_span, mode))

    def top(self, item: Tree) -> None:
        """Lower one top-level declaration."""
        handler = getattr(self, "top_" + item.data, None)
        if handler is not None:
            handler(item)

    def finish(self) -> N.Effect:
        """The whole-program checks after every declaration is lowered, then the Effect with its diagnostics."""
        self.check_recursion()
        if not self.effect.techniques:  # a plain ps_/vs_ shader; fx_2_0's rule is unknown (docs/language.md)
            for var, read in self.uniform_defaults_read:
                self.error(E_CONST, f"the initial value of uniform '{var.name}' reads '{read.var.name}': it must be "
                           "a literal expression", read.span)
        self.check_vertex_discards()
        self.check_profiles()
        self.copy_written_uniforms()
        self.effect.warnings = self.warnings
        self.effect.files = self.preprocessed.files
        self.effect.source = self.preprocessed
        diags = sorted(self.diags, key=lambda d: (d.span.file != self.filename, d.span.file, d.span.line, d.span.col))
        if diags and not self.recover:
            raise FxError(diags)
        self.effect.errors = diags
        return self.effect

    def check_recursion(self):
        """HLSL has no recursion (every call is inlined): a function that can reach itself is an error."""
        calls = {id(f): [n for n in N.walk(f.body) if isinstance(n, N.Call)] for f in self.effect.functions
                 if f.body is not None}
        state: dict = {}  # id -> 1 on the stack, 2 done
        reported: set = set()

        def visit(f):
            state[id(f)] = 1
            for c in calls.get(id(f), ()):
                g = c.function
                if state.get(id(g)) == 1:
                    if id(c) not in reported:
                        reported.add(id(c))
                        self.error(E_RECURSION, f"recursive call to '{g.name}' (HLSL functions cannot recurse)",
                                   c.span)
                elif id(g) not in state:
                    visit(g)
            state[id(f)] = 2

        for f in self.effect.functions:
            if f.body is not None and id(f) not in state:
                visit(f)
        # a prototype called but never defined: fxc has nothing to inline
        for c in (c for cs in calls.values() for c in cs):
            if c.function.body is None:
                self.error(E_NO_FUNCTION, f"function '{c.function.name}' is called but never defined", c.span)

    def check_vertex_discards(self):
        """`discard` and `clip` exist only in pixel shaders: a vertex shader that reaches one is an error."""
        seen: set = set()
        for tech in self.effect.techniques:
            for ps in tech.passes:
                b = ps.vertex_shader
                if b is None or b.function is None or id(b.function) in seen:
                    continue
                seen.add(id(b.function))
                site = first_reachable(b.function, _is_discard)
                if site is not None:
                    what = "discard" if isinstance(site, N.Discard) else "clip"
                    self.error(E_VS_DISCARD, f"'{what}' in vertex shader '{b.function.name}' (only pixel shaders "
                                             "can discard)", site.span)

    def check_profiles(self):
        """What each `compile <profile> entry(...)` cannot compile for its profile (proc/profiles.py)."""
        seen: set = set()
        reported: set = set()  # (code, span): bindings of one entry share its sites
        for b in self.bindings:
            key = (id(b.function), b.profile)
            if key in seen:
                continue
            seen.add(key)
            err = profile_error(b.function, b.profile, b.args)
            if err is not None and (err.diagnostics[0].code, err.diagnostics[0].span) not in reported:
                reported.add((err.diagnostics[0].code, err.diagnostics[0].span))
                self.diags.extend(err.diagnostics)

    def copy_written_uniforms(self) -> None:
        """Each uniform a function writes (W0004) gets a static copy initialized from it; the functions read
        and write the copy, so every backend sees ordinary static globals."""
        if not self.written_uniforms:
            return
        copies = {}
        for v in self.written_uniforms.values():
            name = v.name + "_copy"
            while self.lookup(name) is not None or name in self.functions:
                name += "_"
            c = N.Variable(name, v.type, "global", v.span, frozenset({"static"}))
            c.init = N.VarRef(v.type, v.span, v)
            copies[id(v)] = c
            self.effect.globals.insert(self.effect.globals.index(v) + 1, c)
        for f in self.effect.functions:
            for n in N.walk(f.body) if f.body is not None else ():
                if isinstance(n, N.VarRef) and id(n.var) in copies:
                    n.var = copies[id(n.var)]


def _is_discard(n) -> bool:
    return isinstance(n, N.Discard) or (isinstance(n, N.IntrinsicCall) and n.name == "clip")


def lower(tree, pre, filename: str, recover: bool = False, lost_names=frozenset(), memo=None) -> N.Effect:
    return Lowerer(pre, filename, recover, lost_names).lower(tree, memo)
