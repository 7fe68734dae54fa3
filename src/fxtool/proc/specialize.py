"""Specialisation: fixed uniforms become constants, constants fold, and dead branches and loops go away.

`specialize(effect, {"g_NumLights": 2})` returns a new Effect that shares every node the substitution does
not touch (the input is never modified). A fixed scalar, vector or matrix uniform is substituted at each use
and removed from the globals, so backends neither declare nor upload it; a fixed array becomes a
`static const` array (a dynamic index may still read it). Only expressions that read a fixed value are
folded (proc.constfold), so the rest of the code stays as written; an `if` or `?:` whose condition folds
keeps one side, a loop whose condition is false on entry is removed, and a loop with a small constant trip
count is unrolled where that does not grow the code (UNROLL_MAX_TRIPS).
"""
from __future__ import annotations

import copy
import dataclasses

from ..diagnostics import Span, error
from ..ir import nodes as N
from ..ir.types import ArrayType, NumericType
from . import constfold
from .reach import index_name, pass_entries, reach
from ..codes import E_FIXED

OPS = (N.Unary, N.Binary, N.Ternary, N.Assign, N.IncDec, N.Call, N.IntrinsicCall)
# A loop whose trip count is a constant n <= UNROLL_MAX_TRIPS is unrolled when its n copies (the index a
# constant in each, folded) hold no more operations than the loop with its condition and step: the code
# never grows. A `[loop]` attribute, a break/continue/return in the body or a write to the index keep it.
UNROLL_MAX_TRIPS = 8


def const_value(e):
    """The fold used by this pass (a seam: tests replace it with a wrong fold to see --verify fail)."""
    return constfold.const_value(e)


def flat_value(t, value, name: str, span: Span, code: str = E_FIXED, given: str = "the manifest") -> tuple:
    """A manifest value (number, bool, list, list of rows) as the flat components of type `t`; a value that does
    not fit is FxError `code` (`given` names where the value came from)."""
    def flatten(v):
        if hasattr(v, "tolist"):  # a NumPy array or scalar (render's library callers pass them)
            v = v.tolist()
        if isinstance(v, (list, tuple)):
            out = []
            for x in v:
                out.extend(flatten(x))
            return out
        return [v]
    comps = flatten(value)
    if isinstance(t, ArrayType):
        elem, n = t.elem, t.size
    else:
        elem, n = t, 1
    if not isinstance(elem, NumericType):
        raise error(code, f"uniform '{name}' is {t}: only numeric uniforms can be fixed", span)
    k = elem.components * n
    if len(comps) == 1 and k > 1 and not isinstance(t, ArrayType):
        comps = comps * k  # a scalar for a vector or matrix fills it, as HLSL's splat does
    if len(comps) != k:
        raise error(code, f"uniform '{name}' is {t} ({k} components), {given} gives {len(comps)}", span)
    out = []
    for c in comps:
        if elem.base in ("int", "uint") and isinstance(c, float) and not c.is_integer():
            raise error(code, f"uniform '{name}' is {t}: {c} is not an integer", span)
        out.append(constfold.cast_scalar(c, elem.base))
    return tuple(out)


def literal(t: NumericType, comps, span: Span) -> N.Expr:
    """A constant of type `t` from its flat components: a Literal, or a constructor of Literals."""
    scalar_t = NumericType(t.base)
    comps = comps if isinstance(comps, tuple) else (comps,)
    lits = [N.Literal(scalar_t, span, constfold.cast_scalar(c, t.base)) for c in comps]
    return lits[0] if t.is_scalar else N.Construct(t, span, lits)


def _is_literal_form(e) -> bool:
    return isinstance(e, N.Literal) or (isinstance(e, N.Construct) and all(isinstance(a, N.Literal) for a in e.args))


class _Specializer:
    def __init__(self, effect: N.Effect, subst: dict):
        self.effect = effect
        self.subst = subst  # id(Variable) -> replacement Expr (or a new Variable for arrays)
        self.vars: dict = {}  # id(Variable) -> Variable (the same one when nothing changed)
        self.fns: dict = {}  # id(Function) -> Function
        self.folded = 0

    # ------------------------------------------------------------------ declarations
    def var(self, v: N.Variable):
        got = self.vars.get(id(v))
        if got is not None:
            return got
        self.vars[id(v)] = v  # while its initializer is transformed (no initializer reads itself)
        if v.init is not None:
            init = self.expr(v.init)
            if init is not v.init:
                nv = copy.copy(v)
                nv.init = init
                self.vars[id(v)] = nv
                return nv
        return v

    def function(self, f: N.Function) -> N.Function:
        got = self.fns.get(id(f))
        if got is not None:
            return got
        self.fns[id(f)] = f  # HLSL has no recursion: a callee never reaches its caller
        params = [self.var(p) for p in f.params]
        body = self.stmt(f.body) if f.body is not None else None
        if body is f.body and all(a is b for a, b in zip(params, f.params)):
            return f
        nf = copy.copy(f)
        nf.params = params
        nf.body = body if body is not None or f.body is None else N.Block(f.body.span, [])
        nf.locals = [self.var(v) for v in f.locals]
        self.fns[id(f)] = nf
        return nf

    # ------------------------------------------------------------------ expressions
    def exprs(self, items):
        out = [self.expr(x) if isinstance(x, N.Expr) else x for x in items]
        return out if any(a is not b for a, b in zip(out, items)) else items

    def expr(self, e):
        if e is None:
            return None
        if isinstance(e, N.VarRef):
            rep = self.subst.get(id(e.var))
            if isinstance(rep, N.Expr):
                return literal(rep.type, constfold.const_value(rep), e.span) if rep.type == e.type else rep
            if isinstance(rep, N.Variable):
                return N.VarRef(e.type, e.span, rep)
            nv = self.var(e.var)
            if nv is e.var:
                return e
            if nv.is_const and nv.kind == "local" and nv.init is not None and _is_literal_form(nv.init):
                return nv.init  # a local const of a fixed value folds like the value
            return N.VarRef(e.type, e.span, nv)
        changes = {}
        for name in (fld.name for fld in dataclasses.fields(e)):
            old = getattr(e, name)
            if isinstance(old, N.Expr):
                new = self.expr(old)
            elif isinstance(old, list):
                new = self.exprs(old)
            elif isinstance(old, N.Function):
                new = self.function(old)
            else:
                continue
            if new is not old:
                changes[name] = new
        if not changes:
            return e
        ne = copy.copy(e)
        for k, v in changes.items():
            setattr(ne, k, v)
        return self.fold(ne)

    def fold(self, e):
        """`e` had a part replaced: its value when that made it constant, a branch for a constant `?:`."""
        if isinstance(e, N.Ternary) and isinstance(e.cond, N.Literal):
            return e.then if e.cond.value else e.otherwise
        if not isinstance(e.type, NumericType) or _is_literal_form(e) or isinstance(e, (N.Assign, N.IncDec)):
            return e
        v = const_value(e)
        if v is None or (isinstance(v, tuple) and len(v) != e.type.components):
            return e
        self.folded += 1
        return literal(e.type, v, e.span)

    # ------------------------------------------------------------------ statements
    def stmt(self, s):
        """The transformed statement, or None where it is gone."""
        if s is None:
            return None
        if isinstance(s, N.Block):
            out = []
            for x in s.stmts:
                y = self.stmt(x)
                if y is not None:
                    out.append(y)
            if len(out) == len(s.stmts) and all(a is b for a, b in zip(out, s.stmts)):
                return s
            return N.Block(s.span, out)
        if isinstance(s, N.DeclStmt):
            vs = [self.var(v) for v in s.vars]
            return s if all(a is b for a, b in zip(vs, s.vars)) else N.DeclStmt(s.span, vs)
        if isinstance(s, N.ExprStmt):
            x = self.expr(s.expr)
            return s if x is s.expr else N.ExprStmt(s.span, x)
        if isinstance(s, N.Return):
            x = self.expr(s.value)
            return s if x is s.value else N.Return(s.span, x)
        if isinstance(s, N.If):
            cond = self.expr(s.cond)
            if isinstance(cond, N.Literal):
                self.folded += 1
                return self.branch(s.then if cond.value else s.otherwise)
            then, other = self.stmt(s.then), self.stmt(s.otherwise)
            if cond is s.cond and then is s.then and other is s.otherwise:
                return s
            return dataclasses.replace(s, cond=cond, then=then if then is not None else N.Block(s.span, []),
                                            otherwise=other)
        if isinstance(s, N.For):
            init, cond, step, body = self.stmt(s.init), self.expr(s.cond), self.expr(s.step), self.stmt(s.body)
            if (cond is not None and self.false_on_entry(init, cond)) or self.breaks_on_entry(init, body):
                self.folded += 1
                return self.leftover(init)
            if (init, cond, step, body) == (s.init, s.cond, s.step, s.body):
                return s
            unrolled = self.unroll(s, init, cond, step, body)
            if unrolled is not None:
                self.folded += 1
                return unrolled
            return dataclasses.replace(s, init=init, cond=cond, step=step,
                                            body=body if body is not None else N.Block(s.span, []))
        if isinstance(s, N.While):
            cond = self.expr(s.cond)
            if isinstance(cond, N.Literal) and not cond.value:
                self.folded += 1
                return None
            body = self.stmt(s.body)
            if cond is s.cond and body is s.body:
                return s
            return dataclasses.replace(s, cond=cond, body=body if body is not None else N.Block(s.span, []))
        if isinstance(s, N.DoWhile):
            cond, body = self.expr(s.cond), self.stmt(s.body)
            if cond is s.cond and body is s.body:
                return s
            return dataclasses.replace(s, cond=cond, body=body if body is not None else N.Block(s.span, []))
        return s  # break, continue, discard

    def unroll(self, loop, init, cond, step, body):
        """The loop as a block of body copies, one per iteration with the index a constant, or None."""
        if "loop" in loop.attributes or cond is None or body is None:
            return None
        if not isinstance(init, N.DeclStmt) or len(init.vars) != 1 or init.vars[0].init is None:
            return None
        v = init.vars[0]
        if not (isinstance(v.type, NumericType) and v.type.is_scalar and v.type.base in ("int", "uint")):
            return None
        start = constfold.const_value(v.init)
        if start is None or _writes(body, v) or any(isinstance(n, (N.Break, N.Continue, N.Return))
                                                   for n in N.walk(body)):
            return None
        delta = _step(step, v)
        if delta is None:
            return None
        values, i = [], start
        while True:
            probe = _Specializer(self.effect, {id(v): literal(v.type, i, v.span)}).expr(cond)
            if not isinstance(probe, N.Literal):
                return None
            if not probe.value:
                break
            values.append(i)
            if len(values) > UNROLL_MAX_TRIPS:
                return None
            i = constfold.cast_scalar(i + delta, v.type.base)
        copies = [_Specializer(self.effect, {id(v): literal(v.type, x, v.span)}).stmt(body) for x in values]
        copies = [c if isinstance(c, N.Block) else N.Block(loop.span, [c]) for c in copies if c is not None]
        size = sum(_ops(c) for c in copies)
        if size > _ops(body) + _ops(cond) + (_ops(step) if step is not None else 0):
            return None
        return N.Block(loop.span, copies)

    def branch(self, s):
        """The kept side of a folded `if`, transformed; a declaration keeps a block of its own (its scope)."""
        s = self.stmt(s)
        if isinstance(s, N.DeclStmt):
            return N.Block(s.span, [s])
        return s

    def breaks_on_entry(self, init, body) -> bool:
        """The body opens with `if (c) break;` (DX9's idiom for a uniform loop count) and c holds on entry."""
        first = body.stmts[0] if isinstance(body, N.Block) and body.stmts else body
        if not isinstance(first, N.If) or first.otherwise is not None:
            return False
        then = first.then.stmts[0] if isinstance(first.then, N.Block) and len(first.then.stmts) == 1 else first.then
        if isinstance(first.cond, N.Literal):
            return isinstance(then, N.Break) and bool(first.cond.value)
        if not isinstance(then, N.Break):
            return False
        probe = N.Unary(first.cond.type, first.cond.span, "!", first.cond)
        return self.false_on_entry(init, probe)

    def false_on_entry(self, init, cond) -> bool:
        """The loop condition is false before the first iteration (given the init's constant values)."""
        if isinstance(cond, N.Literal):
            return not cond.value
        env = {}
        if isinstance(init, N.DeclStmt):
            for v in init.vars:
                val = constfold.const_value(v.init) if v.init is not None else None
                if val is not None and isinstance(v.type, NumericType):
                    env[id(v)] = literal(v.type, val, v.span)
        if not env:
            return False
        probe = _Specializer(self.effect, env).expr(cond)
        return isinstance(probe, N.Literal) and not probe.value

    def leftover(self, init):
        """What stays of a loop that never runs: an init with effects (in a block: its scope was the loop)."""
        if init is None:
            return None
        if isinstance(init, N.DeclStmt):
            effects = any(N.has_effects(v.init) for v in init.vars if v.init is not None)
            return N.Block(init.span, [init]) if effects else None
        return init


def _ops(node) -> int:
    return sum(1 for n in N.walk(node) if isinstance(n, OPS))


def _is_var(e, v) -> bool:
    return isinstance(e, N.VarRef) and e.var is v


def _writes(body, v) -> bool:
    """`body` may change `v`: an assignment or ++/-- on it, or passed to an out/inout parameter."""
    for n in N.walk(body):
        if isinstance(n, (N.Assign, N.IncDec)):
            if any(_is_var(x, v) for x in N.walk(n.target)):
                return True
        elif isinstance(n, N.Call):
            for p, a in zip(n.function.params, n.args):
                if p.direction != "in" and any(_is_var(x, v) for x in N.walk(a)):
                    return True
    return False


def _step(step, v):
    """The constant the loop step adds to `v` (`i++`, `--i`, `i += 2`, `i -= 1`), or None."""
    if isinstance(step, N.IncDec) and _is_var(step.target, v):
        return 1 if step.op == "++" else -1
    if isinstance(step, N.Assign) and _is_var(step.target, v) and step.op in ("+=", "-="):
        k = constfold.const_value(step.value)
        if isinstance(k, (int, float)) and not isinstance(k, bool) and float(k).is_integer() and k:
            return int(k) if step.op == "+=" else -int(k)
    return None


def specialize(effect: N.Effect, fixed: dict, spans=None) -> N.Effect:
    """A copy of `effect` with the uniforms in `fixed` (name -> manifest value) as constants.

    A name that is not a uniform of the effect is ignored (the caller reports it); a value that does not
    fit its uniform raises FxError E0906 at `spans[name]` (the manifest line)."""
    spans = spans or {}
    subst: dict = {}
    replaced: dict = {}
    for name, value in fixed.items():
        g = effect.global_(name)
        if g is None or not g.is_uniform:
            continue
        span = spans.get(name, g.span)
        comps = flat_value(g.type, value, name, span)
        if isinstance(g.type, ArrayType):
            scalar_t = NumericType(g.type.elem.base)
            elems = [N.Literal(scalar_t, g.span, c) for c in comps]  # an InitList holds the flat components
            nv = N.Variable(g.name, g.type, "global", g.span, storage=frozenset({"static", "const"}),
                            init=N.InitList(g.type, g.span, elems), annotations=g.annotations)
            subst[id(g)] = replaced[id(g)] = nv
        else:
            subst[id(g)] = literal(g.type, comps if len(comps) > 1 else comps[0], g.span)
            replaced[id(g)] = None
    if not subst:
        return effect
    sp = _Specializer(effect, subst)
    globals_ = []
    for g in effect.globals:
        if id(g) in replaced:
            if replaced[id(g)] is not None:
                globals_.append(replaced[id(g)])
            continue
        globals_.append(sp.var(g))
    functions = [sp.function(f) for f in effect.functions]
    techniques = [_technique(sp, t) for t in effect.techniques]
    out = copy.copy(effect)
    out.globals, out.functions, out.techniques = globals_, functions, techniques
    return out


def _technique(sp: _Specializer, t: N.Technique) -> N.Technique:
    passes = []
    for p in t.passes:
        vs, ps = _binding(sp, p.vertex_shader), _binding(sp, p.pixel_shader)
        if vs is p.vertex_shader and ps is p.pixel_shader:
            passes.append(p)
            continue
        states = [dataclasses.replace(s, value=vs if s.value is p.vertex_shader else ps)
                  if isinstance(s.value, N.ShaderBinding) and s.value in (p.vertex_shader, p.pixel_shader) else s
                  for s in p.states]
        passes.append(dataclasses.replace(p, vertex_shader=vs, pixel_shader=ps, states=states))
    if all(a is b for a, b in zip(passes, t.passes)):
        return t
    return dataclasses.replace(t, passes=passes)


def _binding(sp: _Specializer, b):
    if b is None:
        return None
    fn, args = sp.function(b.function), sp.exprs(b.args)
    if fn is b.function and args is b.args:
        return b
    return dataclasses.replace(b, function=fn, args=list(args))


def fixed_read_by(effect: N.Effect, p: N.Pass, fixed: dict) -> dict:
    """The fixed values (name -> value) a pass reads or selects its shaders with: the reflection lists them as
    `fixed_uniforms`, values the application no longer uploads."""
    read = {g.name for g in reach(effect, pass_entries(p)).globals} | {index_name(c) for c in p.choices.values()}
    return {k: list(v) if isinstance(v, tuple) else v for k, v in fixed.items() if k in read}


def operation_count(effect: N.Effect, p: N.Pass) -> int:
    """Operations in the code a pass runs (operators, assignments, calls), each counted once where written."""
    r = reach(effect, pass_entries(p))
    return sum(1 for f in r.functions if f.body is not None for n in N.walk(f.body) if isinstance(n, OPS))
