"""Reachability: which functions, globals and structs an entry point (or a pass) needs, in dependency order."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..ir import nodes as N
from ..ir.types import ArrayType, StructType, Type
from .constfold import const_value


@dataclass
class Reach:
    functions: list = field(default_factory=list)  # callees before callers; the entries last
    globals: list = field(default_factory=list)  # globals read or written (incl. through initializers), decl order
    structs: list = field(default_factory=list)  # struct types used, dependencies first
    samplers: list = field(default_factory=list)  # sampler globals used
    intrinsics: set = field(default_factory=set)  # intrinsic names called
    discards: bool = False  # some reachable function contains `discard` or `clip`


def _struct_deps(t: Type, out: list, seen: set):
    while isinstance(t, ArrayType):
        t = t.elem
    if isinstance(t, StructType) and id(t) not in seen:
        seen.add(id(t))
        for f in t.fields:
            _struct_deps(f.type, out, seen)
        out.append(t)


def index_name(choice: N.ShaderChoice):
    """The variable a shader-array index reads (`vsArray[CurNumBones]` -> "CurNumBones"; through an element of a
    uniform array, `vsArray[VSIndices[ShaderIndex]]` -> "ShaderIndex"), or None."""
    e = choice.index
    while isinstance(e, (N.Convert, N.Index)):
        e = e.expr if isinstance(e, N.Convert) else e.index
    return e.var.name if isinstance(e, N.VarRef) else None


def reach(effect: N.Effect, entries, roots=()) -> Reach:
    """Everything reachable from the given entry functions and from `roots`, further expressions the entries
    need (a pass's compile arguments: `compile vs_2_0 f(WorldXf)` reads WorldXf)."""
    r = Reach()
    done: set = set()
    used_globals: set = set()
    types: list = []

    def visit_fn(fn: N.Function):
        if id(fn) in done:
            return
        done.add(id(fn))
        types.append(fn.return_type)
        types.extend(p.type for p in fn.params)
        for p in fn.params:
            if p.init is not None:
                scan(p.init)
        if fn.body is not None:
            scan(fn.body)
        r.functions.append(fn)

    def scan(node):
        for n in N.walk(node):
            if isinstance(n, N.Call):
                visit_fn(n.function)
            elif isinstance(n, N.VarRef) and n.var.kind == "global":
                use_global(n.var)
            elif isinstance(n, N.IntrinsicCall):
                r.intrinsics.add(n.name)
                if n.name == "clip":
                    r.discards = True
            elif isinstance(n, N.Discard):
                r.discards = True
            elif isinstance(n, N.DeclStmt):
                types.extend(v.type for v in n.vars)
            elif isinstance(n, N.Expr):
                types.append(n.type)

    def use_global(g: N.Variable):
        if id(g) in used_globals:
            return
        used_globals.add(id(g))
        types.append(g.type)
        if g.init is not None:
            scan(g.init)
        if g.texture is not None:
            use_global(g.texture)

    for e in entries:
        visit_fn(e)
    for x in roots:
        scan(x)
    r.globals = [g for g in effect.globals if id(g) in used_globals]
    r.samplers = [g for g in r.globals if g.type.__class__.__name__ == "SamplerType"]
    seen: set = set()
    for t in types:
        _struct_deps(t, r.structs, seen)
    return r


def body_nodes(functions) -> dict:
    """id(Function) -> every node of its body (N.walk's order), for the defined ones: walked once for analyses
    that read a body's nodes several times."""
    return {id(f): N.walk_list(f.body) for f in functions if f.body is not None}


# The kinds of node that the body scans of call_order, proc.entries.stage_entries, the space analysis's
# convention detection and lint's C011 look for: calls, variable references, intrinsic calls, conversions.
SCANNED_KINDS = frozenset((N.Call, N.VarRef, N.IntrinsicCall, N.Convert))


def body_scan_nodes(functions) -> dict:
    """body_nodes less every node that is not of SCANNED_KINDS (same order): for those scans, which pass over
    the other nodes, a list a few times shorter, made in the same one walk."""
    return {id(f): N.walk_list(f.body, SCANNED_KINDS) for f in functions if f.body is not None}


def call_order(functions, bodies: dict) -> list:
    """The functions reach(effect, functions) gives, in its order (callees before callers), found from the calls
    alone: in bodies (body_nodes, or body_scan_nodes), parameters' defaults and the initializers of the globals
    they read."""
    order: list = []
    done: set = set()
    used: set = set()

    def visit_fn(fn):
        if id(fn) in done:
            return
        done.add(id(fn))
        for p in fn.params:
            if p.init is not None:
                scan(N.walk(p.init))
        if fn.body is not None:
            scan(bodies[id(fn)] if id(fn) in bodies else N.walk(fn.body))
        order.append(fn)

    def scan(nodes):
        for n in nodes:
            if isinstance(n, N.Call):
                visit_fn(n.function)
            elif isinstance(n, N.VarRef) and n.var.kind == "global":
                use_global(n.var)

    def use_global(g):
        if id(g) in used:
            return
        used.add(id(g))
        if g.init is not None:
            scan(N.walk(g.init))
        if g.texture is not None:
            use_global(g.texture)

    for f in functions:
        visit_fn(f)
    return order


def first_reachable(fn: N.Function, pred, done=None):
    """The first node for which `pred` holds in `fn` or in a function it calls (depth first), or None."""
    done = set() if done is None else done
    if id(fn) in done or fn.body is None:
        return None
    done.add(id(fn))
    for n in N.walk(fn.body):
        if pred(n):
            return n
        if isinstance(n, N.Call):
            found = first_reachable(n.function, pred, done)
            if found is not None:
                return found
    return None


def binding_reach(effect: N.Effect, binding: N.ShaderBinding) -> Reach:
    """What one compiled shader needs: its entry function and its compile arguments."""
    return reach(effect, [binding.function], binding.args)


def pass_entries(p: N.Pass) -> list:
    return [b.function for b in (p.vertex_shader, p.pixel_shader) if b is not None]


def sampler_dim(g: N.Variable, functions, element: int | None = None) -> str:
    """A sampler global's dimension ("1D", "2D", "3D", "CUBE"): the declared one, or for a generic `sampler` that
    of the first lookup in `functions` that samples it (texCUBE(s, ...) makes it a cube sampler); of a sampler
    array, that of its `element`'s first lookup (`sam[1]`)."""
    from ..ir.intrinsics import TEXTURE_FUNCS
    t = g.type.elem if element is not None else g.type
    if t.kind != "sampler":
        return t.dim

    def samples_g(a) -> bool:
        if element is None:
            return isinstance(a, N.VarRef) and a.var is g
        return (isinstance(a, N.Index) and isinstance(a.base, N.VarRef) and a.base.var is g
                and const_value(a.index) == element)
    for f in functions:
        for n in N.walk(f.body) if f.body else ():
            if isinstance(n, N.IntrinsicCall) and n.name in TEXTURE_FUNCS and n.args and samples_g(n.args[0]):
                return TEXTURE_FUNCS[n.name][0]
    return t.dim


def elements_read(g: N.Variable, functions) -> set:
    """The elements of the global array `g` that `functions` read: the constant indices, or all of them where
    an index is not constant (a sampler array's elements that need a texture, and registers)."""
    size = g.type.size or 1
    out: set = set()
    for f in functions:
        for n in N.walk(f.body) if f.body else ():
            if isinstance(n, N.Index) and isinstance(n.base, N.VarRef) and n.base.var is g:
                i = const_value(n.index)
                if not isinstance(i, int) or isinstance(i, bool) or not 0 <= i < size:
                    return set(range(size))
                out.add(i)
    return out
