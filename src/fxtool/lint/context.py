"""What a rule receives: the Effect, the configuration, and lazily computed analyses (usage, spaces, ranges)."""
from __future__ import annotations

from functools import cached_property

from ..diagnostics import Diagnostic, Fix, Span
from ..ir import nodes as N
from ..ir.types import ArrayType, NumericType, StructType

# Intrinsics whose arguments at these indices are written (out parameters).
INTRINSIC_OUT_ARGS = {"sincos": (1, 2), "modf": (1,), "frexp": (1,)}


def accesses(e, out: list) -> list:
    """Append ("read"|"write", Variable, node) for every variable access in `e`, in evaluation order."""
    kind = type(e)  # the node kinds are final classes: `type(e) is K` is `isinstance(e, K)`
    if kind is N.VarRef:
        out.append(("read", e.var, e))
    elif kind is N.Literal:
        pass
    elif kind is N.Binary:  # the commonest kinds first, their children as N.children orders them
        accesses(e.left, out)
        accesses(e.right, out)
    elif kind is N.Convert:
        accesses(e.expr, out)
    elif kind is N.Swizzle or kind is N.Member:
        accesses(e.base, out)
    elif kind is N.Assign:
        accesses(e.value, out)
        _lvalue(e.target, out, read=e.op != "=")
    elif kind is N.IncDec:
        _lvalue(e.target, out, read=True)
    elif kind is N.Call:
        params = e.function.params
        for i, a in enumerate(e.args):
            p = params[i] if i < len(params) else None
            if p is not None and p.direction in ("out", "inout"):
                _lvalue(a, out, read=p.direction == "inout")
            else:
                accesses(a, out)
    elif kind is N.IntrinsicCall:
        outs = INTRINSIC_OUT_ARGS.get(e.name, ())
        for i, a in enumerate(e.args):
            if i in outs:
                _lvalue(a, out, read=False)
            else:
                accesses(a, out)
    else:
        for c in N.children(e):
            accesses(c, out)
    return out


def _lvalue(t, out, read: bool):
    node = t
    while isinstance(node, (N.Swizzle, N.MatrixSwizzle, N.Index, N.Member)):
        if isinstance(node, N.Index):
            accesses(node.index, out)
        node = node.base
    if isinstance(node, N.VarRef):
        if read:
            out.append(("read", node.var, node))
        out.append(("write", node.var, node))
    else:
        accesses(node, out)


class Context:
    def __init__(self, effect: N.Effect, filename: str, config):
        self.effect = effect
        self.filename = filename
        self.config = config
        self._accesses: dict = {}  # id(expression) -> (it, accesses(it)), shared by usage and the rules

    def accesses_of(self, expr) -> list:
        """`accesses(expr, [])`, computed once per expression for usage and every rule (do not change the list)."""
        hit = self._accesses.get(id(expr))
        if hit is not None and hit[0] is expr:
            return hit[1]
        found = accesses(expr, [])
        self._accesses[id(expr)] = (expr, found)
        return found

    def in_file(self, span: Span) -> bool:
        """Diagnostics are reported only for the linted file (not for what it includes)."""
        return span.file == self.filename

    def diag(self, code: str, message: str, span: Span, fix: Fix | None = None) -> Diagnostic:
        return Diagnostic(code, message, span, "warning", fix=fix)

    def maybe_used_where_lost(self, name: str) -> bool:
        """Whether a declaration lost to a syntax error mentions `name`: usage rules then stay quiet about it."""
        return name in self.effect.lost_words

    def hazard_diag(self, code: str, message: str, hazard, span: Span) -> Diagnostic:
        """A finding of a numerical hazard; one that only a call's argument ranges make reachable names
        that call (and has a note per call of the chain)."""
        if not hazard.via:
            return self.diag(code, message, span)
        from ..proc.spaces import expr_text
        call = hazard.via[-1]
        message += f", reachable through the call '{expr_text(call)}' at line {call.span.line}"
        if hazard.others:
            message += f" (and {hazard.others} other call{'s' if hazard.others > 1 else ''})"
        d = self.diag(code, message, span)
        d.notes = [(c.span, f"'{c.function.name}' called here with the argument ranges that reach it")
                   for c in hazard.via]
        return d

    @property
    def defined_functions(self) -> list:
        return [f for f in self.effect.functions if f.body is not None]

    # ---------------------------------------------------------------- entry points
    @cached_property
    def bindings(self) -> list:
        """(technique, pass, ShaderBinding) for every shader bound in a pass."""
        out = []
        for t in self.effect.techniques:
            for p in t.passes:
                for b in (p.vertex_shader, p.pixel_shader):
                    if b is not None:
                        out.append((t, p, b))
        return out

    @cached_property
    def entries(self) -> dict:
        """id(Function) -> set of stages it is bound as."""
        out: dict = {}
        for _, _, b in self.bindings:
            out.setdefault(id(b.function), set()).add(b.stage)
        if not self.effect.techniques:  # a plain shader file: its stage entries (proc.entries)
            from ..proc.entries import stage_entries
            for fn, stage in stage_entries(self.effect, self.scan_nodes):  # it reads only the calls
                out.setdefault(id(fn), set()).add(stage)
        return out

    # ---------------------------------------------------------------- usage
    @cached_property
    def usage(self) -> dict:
        """id(Variable) -> {"read": [nodes], "write": [nodes]} over every function, initializer and pass."""
        use: dict = {}

        def add(kind, var, node):
            entry = use.get(id(var))
            if entry is None:  # (setdefault would build a dict and two lists per access)
                entry = use[id(var)] = {"read": [], "write": []}
            entry[kind].append(node)

        cache = self._accesses

        def scan(expr):  # self.accesses_of(expr), inline: usage asks for every expression of the effect
            hit = cache.get(id(expr))
            if hit is not None and hit[0] is expr:
                found = hit[1]
            else:
                found = accesses(expr, [])
                cache[id(expr)] = (expr, found)
            for kind, var, node in found:
                entry = use.get(id(var))
                if entry is None:
                    entry = use[id(var)] = {"read": [], "write": []}
                entry[kind].append(node)

        for g in self.effect.globals:
            if g.init is not None:
                scan(g.init)
            if g.texture is not None:
                add("read", g.texture, g)
            for st in g.states:
                if isinstance(st.value, N.Variable):
                    add("read", st.value, g)  # the sampler reads its texture
                if st.expr is not None:
                    scan(st.expr)
        for fn in self.effect.functions:
            for p in fn.params:
                if p.init is not None:
                    scan(p.init)
            if fn.body is None:
                continue
            stack = [fn.body]
            while stack:  # statements only; expressions are walked once, by accesses()
                st = stack.pop()
                if type(st) is N.DeclStmt:
                    for v in st.vars:
                        if v.init is not None:
                            scan(v.init)
                            add("write", v, v)
                    continue
                for c in N.children(st):
                    if isinstance(c, N.Expr):
                        scan(c)
                    elif c is not None:
                        stack.append(c)
        for _, p, b in self.bindings:
            for a in b.args:
                scan(a)
        for t in self.effect.techniques:
            for p in t.passes:
                for st in p.states:
                    if isinstance(st.value, N.Variable):
                        add("read", st.value, st)
                    if st.expr is not None:
                        scan(st.expr)
        return use

    def reads(self, var) -> list:
        return self.usage.get(id(var), {}).get("read", [])

    def writes(self, var) -> list:
        return self.usage.get(id(var), {}).get("write", [])

    @cached_property
    def bodies(self) -> dict:
        """id(Function) -> its body's nodes (proc.reach.body_nodes), walked once for the rules and analyses."""
        from ..proc.reach import body_nodes
        return body_nodes(self.effect.functions)

    @cached_property
    def scan_nodes(self) -> dict:
        """id(Function) -> its body's calls, variable references, intrinsic calls and conversions in walk order
        (proc.reach.body_scan_nodes): all that the scans of entries, called, the space analysis and C011 read."""
        from ..proc.reach import body_scan_nodes
        return body_scan_nodes(self.effect.functions)

    @cached_property
    def called(self) -> set:
        """ids of functions called from any function body or bound in a pass."""
        out = set(self.entries)
        for fn in self.defined_functions:
            for n in self.scan_nodes[id(fn)]:
                if isinstance(n, N.Call):
                    out.add(id(n.function))
        return out

    @cached_property
    def reachable(self) -> set:
        """ids of functions reachable from the passes' shaders."""
        from ..proc.reach import reach
        fns = [b.function for _, _, b in self.bindings]
        return {id(f) for f in reach(self.effect, fns).functions} if fns else set()

    # ---------------------------------------------------------------- analyses
    @cached_property
    def spaces(self):
        from ..proc import spaces
        return spaces.analyze(self.effect, self.config.spaces, self.stage_links, set(self.entries), self.scan_nodes)

    @cached_property
    def stage_links(self) -> list:
        """(vertex shader output, pixel shader input) pairs under the same semantic in some pass: struct
        fields, parameters or (for an output semantic on the function) the vertex shader function."""
        from . import linkage
        out, seen = [], set()
        for _, p, _ in self.bindings:
            vs, ps = p.vertex_shader, p.pixel_shader
            if vs is None or ps is None or id(p) in seen:
                continue
            seen.add(id(p))
            written = {}
            for sem, _, _, owner in linkage.outputs(vs.function, "vertex"):
                written.setdefault(linkage.key(sem), owner)
            for sem, _, _, owner, _ in linkage.inputs(ps.function, "pixel"):
                src = written.get(linkage.key(sem))
                if src is not None and src is not owner:
                    out.append((src, owner))
        return out

    @cached_property
    def ranges(self):
        from ..proc import ranges
        return ranges.analyze(self.effect)

    # ---------------------------------------------------------------- declarations
    def declarations(self):
        """(name, type, semantic, span, owner) for globals, struct fields, parameters and locals in this file;
        owner is the Variable, or the StructField for fields."""
        for g in self.effect.globals:
            yield g.name, g.type, g.semantic, g.span, g
        for st in self.effect.structs:
            for f in st.fields:
                yield f.name, f.type, f.semantic, f.span, f
        for fn in self.defined_functions + [f for f in self.effect.functions if f.body is None]:
            for p in fn.params:
                yield p.name, p.type, p.semantic, p.span, p
            for v in fn.locals:
                if not v.synthetic:  # the front end's temporaries are not the user's declarations
                    yield v.name, v.type, v.semantic, v.span, v

    def rename_fix(self, var: N.Variable, new: str, message: str) -> Fix | None:
        """A fix renaming `var` at its declaration and every reference, or None when that is not safe: a
        reference outside this file, a name already in use, or text that does not read as the old name."""
        if self.name_in_use(new, var):
            return None
        spans = [var.span]
        for kind in ("read", "write"):
            for node in self.usage.get(id(var), {}).get(kind, []):
                if isinstance(node, N.VarRef):
                    spans.append(node.span)
        return self._rename_edits(spans, var.name, new, message, safe=not self.host_visible(var))

    def host_visible(self, var) -> bool:
        """Whether the host application can see `var` by name: a uniform global (also a texture or sampler),
        or, in a plain shader file (no techniques), a uniform parameter (its entry's constant table)."""
        if var.kind == "global":
            return var.is_uniform
        return var.kind == "param" and var.is_uniform and not self.effect.techniques

    def field_rename_fix(self, struct: StructType, fld, new: str, message: str) -> Fix | None:
        """A fix renaming a struct field at its declaration and at every `x.field`, or None when that is not
        safe (the struct has a field of the new name, or a use that does not read as the old name)."""
        if any(f.name == new for f in struct.fields):
            return None
        spans = [fld.span]
        for fn in self.defined_functions:
            for n in N.walk(fn.body):
                if isinstance(n, N.Member) and n.field is fld:
                    sp = n.span
                    spans.append(Span(sp.file, sp.end_line, sp.end_col - len(fld.name), sp.end_line, sp.end_col))
        # a field of a uniform's struct is set by the application by name (`gLight.color`)
        safe = not any(self.host_visible(g) and _contains_struct(g.type, struct) for g in self.effect.globals)
        return self._rename_edits(spans, fld.name, new, message, safe=safe)

    def _rename_edits(self, spans, old: str, new: str, message: str, safe: bool = True) -> Fix | None:
        lines = self._file_lines
        edits, seen = [], set()
        for sp in spans:
            key = (sp.file, sp.line, sp.col)
            if key in seen:
                continue
            seen.add(key)
            if sp.file != self.filename or sp.end_line != sp.line or sp.end_col - sp.col != len(old):
                return None
            # the edit must replace the name as written (not, say, a macro that expands to it)
            if (lines is None or not (1 <= sp.line <= len(lines))
                    or lines[sp.line - 1][sp.col - 1:sp.end_col - 1] != old):
                return None
            edits.append((sp, new))
        return Fix(message, edits, safe=safe)

    @cached_property
    def _file_lines(self) -> list | None:
        """The linted file's lines (the text fixes edit), split once: a rename checks each of its spans."""
        text = (self.effect.files or {}).get(self.filename)
        return text.splitlines() if isinstance(text, str) else None

    def name_in_use(self, name: str, var: N.Variable) -> bool:
        """Whether renaming `var` to `name` would clash: a global, function, struct or typedef of that name, or,
        for a global, a parameter or local anywhere; for a parameter or local, one of its function's."""
        top, everywhere, by_var = self._names
        if name in top:
            return True
        if var.kind == "global":
            return name in everywhere
        return name in by_var.get(id(var), ())

    @cached_property
    def _names(self) -> tuple:
        """name_in_use's sets, made once per run (a file of thousands of findings asks once per rename fix)."""
        e = self.effect
        top = {x.name for group in (e.globals, e.functions, e.structs, e.typedefs) for x in group}
        everywhere, by_var = set(), {}
        for f in e.functions:
            names = frozenset(v.name for v in (*f.params, *f.locals))
            everywhere |= names
            for v in (*f.params, *f.locals):
                by_var.setdefault(id(v), names)
        return top, everywhere, by_var


def _contains_struct(t, struct) -> bool:
    """Whether type `t` is `struct`, an array of it, or a struct with such a field (at any depth)."""
    while isinstance(t, ArrayType):
        t = t.elem
    if t is struct:
        return True
    return isinstance(t, StructType) and any(_contains_struct(f.type, struct) for f in t.fields)


def is_float_vector(t) -> bool:
    return isinstance(t, NumericType) and t.is_vector and t.cols >= 2 and t.is_float


def is_matrix(t) -> bool:
    return isinstance(t, NumericType) and t.is_matrix
