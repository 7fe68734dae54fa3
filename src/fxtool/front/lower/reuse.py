"""Lowering an edited buffer again: only the function bodies an edit changed, every other declaration taken over.

The language server lowers a document after each edit, and most edits fall inside one function body. A run with a
memo (front.incremental.Pieces) records, for each top-level declaration, the diagnostics and warnings it gave and,
for each function body, the lowerer's state it was lowered in. The next run takes the last model over when every
declaration is the same parse at the same line (the incremental parser hands back the same tree) except function
definitions whose header (every token before the body, positions included) is the same; those bodies alone are
lowered again, each in the state the last run lowered it in, and put into the same Function object (callers and
passes hold it). That is the cold result only if the body changes no state that later declarations read, so a body
qualifies only where neither its last lowering nor the new one adds a global, a struct or typedef, a sampler's
dimension, a written uniform, a binding, or a different number of compiler temporaries; anything else (and any
change outside function bodies, or lines that moved) lowers everything and records afresh. The whole-program checks
(recursion, discards in vertex shaders, profiles) run on every run. The record of the run before the last is kept
too: typing passes through syntax errors, and a run that lost a declaration to one cannot be patched into the
next. tests/front/test_incremental.py compares the
model and the lint findings with a cold lowering after edits on every sample and corpus effect."""
from __future__ import annotations

import dataclasses

from ...ir import nodes as N
from ..lalr import Tree

MAX_CHANGED = 4  # more changed bodies than this: as cheap to lower everything


class _Entry:
    """The lowerer's state where the last run came to a function definition, and what lowering it gave."""
    __slots__ = ("scope", "types", "majority", "array_typedefs", "sampler_dims", "globals", "structs", "typedefs",
                 "n_techniques", "n_functions", "temp_count", "temps", "target", "linked", "header")

    def __init__(self, lo, item: Tree):
        e = lo.effect
        self.scope, self.types = dict(lo.scopes[0]), dict(lo.types)
        self.majority, self.array_typedefs = dict(lo.typedef_majority), set(lo.array_typedefs)
        self.sampler_dims = dict(lo.sampler_dims)
        self.globals, self.structs, self.typedefs = list(e.globals), list(e.structs), list(e.typedefs)
        self.n_techniques, self.n_functions = len(e.techniques), len(e.functions)
        self.temp_count = lo.temp_count
        self.temps = 0
        self.target = None
        self.linked = False  # the definition of a function declared before (its prototype's Function)
        self.header = _header(item)

    def kept_to_itself(self, lo, shared: tuple, target, linked: bool) -> bool:
        """Whether lowering the definition into `lo` (its state as this entry's) gave `target` a body (a new
        function, or with `linked` the prototype's) and added nothing else that a later declaration reads;
        `shared`: the lengths of the lowerer's lists of uniform initializer reads, bindings and written uniforms
        before it."""
        e = lo.effect
        return (self.header is not None and target is not None and target.body is not None
                and len(e.functions) == self.n_functions + (not linked) and len(e.globals) == len(self.globals)
                and len(e.structs) == len(self.structs) and len(e.typedefs) == len(self.typedefs)
                and len(e.techniques) == self.n_techniques and len(lo.scopes) == 1
                and len(lo.scopes[0]) == len(self.scope) and len(lo.types) == len(self.types)
                and len(lo.typedef_majority) == len(self.majority)
                and len(lo.array_typedefs) == len(self.array_typedefs)
                and len(lo.sampler_dims) == len(self.sampler_dims)
                and (len(lo.uniform_defaults_read), len(lo.bindings), len(lo.written_uniforms)) == shared)


class Record:
    """The last lowering of one document: its declarations with their lines, each one's diagnostics and warnings,
    an _Entry per function body that kept to itself, the state after the last declaration, and the model."""

    def __init__(self, lo, items: list):
        pre = lo.preprocessed
        self.filename, self.recover, self.lost_names = lo.filename, lo.recover, lo.lost_names
        self.pre, self.pragmas = pre, list(pre.pragmas)
        self.items, self.lines = list(items), [_line(t) for t in items]
        self.diags: list = []  # per declaration
        self.warnings: list = []  # per declaration (the preprocessor's are the new run's own)
        self.entries: dict = {}  # declaration index -> _Entry
        # (declaration index, Function, its params, span and return semantic before): each prototype a later
        # definition took over, as it stood before (what a body lowered before the definition saw)
        self.links: list = []
        self.effect = self.after = None
        self.lowered = len(items)  # declarations the run that made or last updated this record lowered


KEEP_RECORDS = 2  # the last run's, and the one before: typing passes through syntax errors that lose a declaration


def lower_items(lo, items: list, memo) -> None:
    """Lower the top-level declarations `items` into the lowerer `lo`, taking over what a record in `memo` allows
    (the last run's, else the one before: after a run that lost a declaration to a syntax error, the record from
    before it), and leave the record of this run first in `memo.lowerings`."""
    records = memo.lowerings
    for rec in records:
        if _patch(lo, items, rec):
            records.remove(rec)
            records.insert(0, rec)
            return
    records.insert(0, _record(lo, items))
    del records[KEEP_RECORDS:]


def _record(lo, items: list) -> Record:
    rec = Record(lo, items)
    start = len(lo.warnings)  # the preprocessor's warnings come first
    for i, item in enumerate(items):
        d0, w0 = len(lo.diags), len(lo.warnings)
        entry = protos = None
        if item.data == "function":
            entry = _Entry(lo, item)
            protos = [(f, f.params, f.span, f.return_semantic) for f in lo.functions.get(_name(lo, item), ())]
        shared = (len(lo.uniform_defaults_read), len(lo.bindings), len(lo.written_uniforms))
        lo.top(item)
        rec.diags.append(lo.diags[d0:])
        rec.warnings.append(lo.warnings[max(w0, start):])
        if entry is None:
            continue
        target, linked = None, len(lo.effect.functions) == entry.n_functions
        if not linked:
            target = lo.effect.functions[-1]
        for f, params, span, sem in protos:
            if f.params is not params:  # a definition takes its prototype's Function over, with its parameters
                rec.links.append((i, f, params, span, sem))
                target = f
        if entry.kept_to_itself(lo, shared, target, linked):
            entry.target, entry.linked, entry.temps = target, linked, lo.temp_count - entry.temp_count
            rec.entries[i] = entry
    rec.effect = lo.effect
    rec.after = _state(lo)
    return rec


def _name(lo, item: Tree) -> str:
    """The name a function definition declares."""
    return str(lo._split_decl(item.children)[2][0])


def _state(lo) -> tuple:
    """What the whole-program checks read of the lowerer after the last declaration."""
    return (lo.scopes[0], lo.functions, lo.temp_count, lo.uniform_defaults_read, lo.bindings, lo.written_uniforms)


def _patch(lo, items: list, rec: Record) -> bool:
    """Lower again only the changed function bodies (see the module's text); False, with `lo` untouched, where the
    last run's model cannot be taken over."""
    pre = lo.preprocessed
    if (rec.filename != lo.filename or rec.recover != lo.recover or rec.lost_names != lo.lost_names
            or len(items) != len(rec.items) or rec.pragmas != pre.pragmas or rec.after[5]):
        return False
    changed = []
    for i, item in enumerate(items):
        if item is rec.items[i] and _line(item) == rec.lines[i]:
            continue
        entry = rec.entries.get(i)
        if entry is None or item.data != "function" or len(changed) == MAX_CHANGED or _header(item) != entry.header:
            return False
        changed.append(i)
    spans = [(items[i].meta.line, items[i].meta.end_line) for i in changed]
    spans += [(rec.items[i].meta.line, rec.items[i].meta.end_line) for i in changed]
    if not _same_mapping(rec.pre, pre, spans):
        return False
    lowered = []
    for i in changed:
        entry = rec.entries[i]
        sub, real = _lowerer_at(lo, rec, i, entry)
        sub.top(items[i])
        if entry.linked:
            target = next((f for f in sub.functions.get(entry.target.name, ()) if real.get(id(f)) is entry.target),
                          None)
        else:
            target = sub.effect.functions[-1] if len(sub.effect.functions) > entry.n_functions else None
        if not entry.kept_to_itself(sub, (0, 0, 0), target, entry.linked) \
                or sub.temp_count - entry.temp_count != entry.temps:
            return False
        real[id(target)] = entry.target
        lowered.append((i, sub, target, real))
    # every changed body qualifies: put each into the last run's Function, then the last run's model is this one's
    for i, sub, target, real in lowered:
        _adopt(rec.entries[i].target, target, real)
        rec.items[i] = items[i]
        rec.diags[i], rec.warnings[i] = sub.diags, sub.warnings
    lo.effect = dataclasses.replace(rec.effect)  # the same lists: no declaration was added or taken away
    lo.diags = [d for ds in rec.diags for d in ds]
    lo.warnings += [w for ws in rec.warnings for w in ws]
    scope, lo.functions, lo.temp_count, lo.uniform_defaults_read, lo.bindings, lo.written_uniforms = rec.after
    lo.scopes = [scope]
    rec.pre, rec.effect, rec.lowered = pre, lo.effect, len(lowered)
    return True


def _lowerer_at(lo, rec: Record, i: int, entry: _Entry) -> tuple:
    """A lowerer of `lo`'s kind and input in the state the last run lowered declaration `i` (`entry`'s) in, and
    {id(stand-in): Function}: a prototype that declaration `i` or a later one defined stands in as it was before
    (its parameters, no body), as a copy, so that the last run's model is not touched."""
    sub = type(lo)(lo.preprocessed, lo.filename, lo.recover, lo.lost_names)
    sub.warnings = []
    sub.pack_pragmas = lo.pack_pragmas
    e = sub.effect
    e.pack_matrix = lo.effect.pack_matrix
    e.globals, e.structs, e.typedefs = list(entry.globals), list(entry.structs), list(entry.typedefs)
    e.techniques = rec.effect.techniques[:entry.n_techniques]  # both lists only grow: a prefix is the state
    stand_ins, real = {}, {}
    for j, f, params, span, sem in rec.links:
        if j >= i:
            s = N.Function(f.name, f.return_type, params, span, sem, None, f.storage)
            stand_ins[id(f)] = s
            real[id(s)] = f
    e.functions = [stand_ins.get(id(f), f) for f in rec.effect.functions[:entry.n_functions]]
    for f in e.functions:
        sub.functions.setdefault(f.name, []).append(f)
    sub.scopes = [dict(entry.scope)]
    sub.types, sub.typedef_majority = dict(entry.types), dict(entry.majority)
    sub.array_typedefs, sub.sampler_dims = set(entry.array_typedefs), dict(entry.sampler_dims)
    sub.temp_count = entry.temp_count
    return sub, real


def _adopt(fn: N.Function, new: N.Function, real: dict) -> None:
    """Put the body `new` was lowered with into `fn`, the last run's Function of the same header: its parameters
    stay (callers' default arguments are their initializers); in the new body, references to `new` and its
    parameters become references to `fn` and fn's, and calls of a stand-in (`real`: id -> Function) calls of the
    Function it stands for."""
    params = {id(p): q for p, q in zip(new.params, fn.params)}
    inits = {id(p.init): q.init for p, q in zip(new.params, fn.params) if p.init is not None}
    roots = [new.body] + [v.init for v in new.locals if v.init is not None]
    for root in roots:
        for n in N.walk(root):
            t = type(n)
            if t is N.VarRef:
                q = params.get(id(n.var))
                if q is not None:
                    n.var = q
            elif t is N.Call:
                f = real.get(id(n.function))
                if f is not None:
                    n.function = f
                    if f is fn:
                        n.args = [inits.get(id(a), a) for a in n.args]
    fn.body, fn.locals, fn.legacy_refusals = new.body, new.locals, new.legacy_refusals


def _line(item: Tree) -> int:
    return item.meta.line


def _header(item: Tree) -> tuple | None:
    """Every token of a function definition before its body, with its position (None without a body)."""
    kids = item.children
    if not kids or not isinstance(kids[-1], Tree) or kids[-1].data != "block":
        return None
    out: list = []
    todo = list(reversed(kids[:-1]))
    while todo:
        n = todo.pop()
        if isinstance(n, Tree):
            out.append(n.data)
            todo.extend(reversed(n.children))
        elif n is None:
            out.append(None)
        else:
            out.append((n.type, str(n), n.line, n.column, n.end_line, n.end_column))
    return tuple(out)


def _same_mapping(old, new, lines: list) -> bool:
    """Whether the preprocessed texts `old` and `new` (front.preprocess.Preprocessed) map every position outside the
    line ranges `lines` to the same place in the sources."""
    if old._name != new._name or old._homes != new._homes:
        return False
    om, nm = old._map, new._map
    if (om is None) != (nm is None) or om is not None and (om.names != nm.names or om.remaps != nm.remaps):
        return False
    oa, na = old._anchors, new._anchors
    if oa == na:
        return True
    return all(oa.get(k) == na.get(k) for k in set(oa) | set(na) if not any(a <= k <= b for a, b in lines))
