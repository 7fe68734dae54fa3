"""Lowers the Lark parse tree to the typed effect model: resolves names, types every expression, makes
implicit conversions explicit, resolves overloads and intrinsics, and collects semantic errors."""
from __future__ import annotations

import re

from .lalr import Token, Tree

from ..diagnostics import W_LEGACY_FOR_SCOPE, W_TRUNCATION, Diagnostic, FxError, Span
from ..ir import intrinsics, states
from ..ir import nodes as N
from ..ir.semantics import parse_semantic
from .parser import E_LEXICAL
from ..proc.flow import always_exits
from ..proc.constfold import cast_scalar as _cast_literal, const_value, dword_value, static_value
from ..proc.profiles import profile_error
from ..proc.reach import first_reachable
from ..proc.select import select_choice
from ..ir.types import (BOOL, ERROR, INT, STRING, UINT, VOID, ArrayType, NumericType, SamplerType, StructField,
                        StructType, TextureType, Type, parse_builtin, promote, vector)


VS_PROFILES = {"vs_1_1", "vs_2_0", "vs_2_a", "vs_2_sw", "vs_3_0", "vs_3_sw", "vs_4_0", "vs_4_0_level_9_1",
               "vs_4_0_level_9_3", "vs_4_1", "vs_5_0"}
PS_PROFILES = {"ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4", "ps_2_0", "ps_2_a", "ps_2_b", "ps_2_sw", "ps_3_0",
               "ps_3_sw", "ps_4_0", "ps_4_0_level_9_1", "ps_4_0_level_9_3", "ps_4_1", "ps_5_0"}

# Direct3D 10 system-value names accepted for their DX9 equivalents, as fxc does for SM 2/3 profiles.
SWIZZLE_SETS = ("xyzw", "rgba")

# Error codes (documented in docs/diagnostics.md).
E_UNDECLARED = "E0200"
E_NO_FUNCTION = "E0201"
E_NO_OVERLOAD = "E0202"
E_SWIZZLE = "E0203"
E_TYPE = "E0204"
E_REDEFINED = "E0205"
E_NO_RETURN = "E0206"
E_LVALUE = "E0207"
E_ARGS = "E0208"
E_TECH_FUNCTION = "E0210"
E_PROFILE = "E0211"
E_CONST = "E0212"
E_BAD_STMT = "E0213"
E_RECURSION = "E0220"
E_VS_DISCARD = "E0221"
E_DIV_ZERO = "E0222"
_UNKNOWN_NAME = (E_UNDECLARED, E_NO_FUNCTION, E_TECH_FUNCTION)
_QUOTED = re.compile(r"'(\w+)'")
E_STATE = "E0214"


class Lowerer:
    def __init__(self, pre, filename: str, recover: bool = False, lost_names=frozenset()):
        self.pre = pre
        self.recover = recover  # lint mode: errors go to effect.errors instead of raising
        self.lost_names = lost_names  # declared by declarations lost to syntax errors (lint mode)
        self.filename = filename
        self.diags: list = []
        self.warnings: list = list(getattr(pre, "warnings", []))
        self.scopes: list = [{}]
        self.types: dict = {}  # struct and typedef names -> Type
        self.functions: dict = {}  # name -> list[Function]
        self.effect = N.Effect(filename, [], [], [], [])
        self.func: N.Function | None = None
        self.loop_depth = 0
        self.switch_depth = 0  # > 0 while lowering a switch body outside any loop nested in it
        self.temps = 0
        self.bindings: list = []  # every compile <profile> entry(...), checked against its profile at the end
        self.pending: list = []  # temporaries the statement being lowered needs declared before it (components)
        self.hoisted: set = set()  # ids of for-init variables used after their loop
        self.written_uniforms: dict = {}  # id -> uniform globals that functions write (W0004)
        # plain shader files (.vsh/.psh/.hlsl) are not effects: a write to a uniform is an error there
        self.plain_file = filename.lower().endswith((".vsh", ".psh", ".hlsl", ".vs", ".ps"))

    # ------------------------------------------------------------------ utilities
    def span(self, node) -> Span:
        if isinstance(node, Token):
            return self.pre.span(node.line, node.column, node.end_line or node.line,
                                 node.end_column or node.column + len(node.value))
        m = node.meta
        if getattr(m, "empty", True):
            for c in node.children:
                if isinstance(c, (Tree, Token)):
                    return self.span(c)
            return Span(self.filename, 1, 1)
        return self.pre.span(m.line, m.column, m.end_line, m.end_column)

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

    def declare(self, var: N.Variable) -> None:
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

    # ------------------------------------------------------------------ top level
    def lower(self, tree: Tree) -> N.Effect:
        for pragma_span, text in self.pre.pragmas:
            t = text.replace(" ", "").lower()
            if t.startswith("pack_matrix("):
                mode = t[len("pack_matrix("):].rstrip(")")
                if mode in ("row_major", "column_major"):
                    self.effect.pack_matrix = mode
        for item in tree.children:
            if not isinstance(item, Tree):
                continue
            handler = getattr(self, "top_" + item.data, None)
            if handler is not None:
                handler(item)
        self.check_recursion()
        self.check_vertex_discards()
        self.check_profiles()
        self.copy_written_uniforms()
        self.effect.warnings = self.warnings
        self.effect.files = self.pre.files
        self.effect.source = self.pre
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

    def top_empty_decl(self, t):
        pass

    def top_struct_def(self, t: Tree):
        name_tok = t.children[0]
        st = StructType(str(name_tok), [], self.span(name_tok))
        if st.name in self.types:
            self.error(E_REDEFINED, f"redefinition of type '{st.name}'", st.span)
        seen = {}
        for fd in t.children[1:]:
            mods, type_node, decls = self._split_decl(fd.children)
            base = self.type_of(type_node)
            interp = tuple(m for m in mods if m in ("linear", "centroid", "nointerpolation", "noperspective"))
            for d in decls:
                ftype = self.array_type(base, d.children[1])
                sem = self.semantic_of(d.children[2:])
                f = StructField(str(d.children[0]), ftype, sem, self.span(d.children[0]), interp)
                if f.name in seen:
                    self.error(E_REDEFINED, f"duplicate field '{f.name}' in struct '{st.name}'", f.span)
                seen[f.name] = f
                st.fields.append(f)
        self.types[st.name] = st  # only now: inside its own definition the struct is incomplete, as in C
        self.effect.structs.append(st)

    def top_struct_var_decl(self, t: Tree):
        """`struct S { ... } s;`: the struct, then variables of it."""
        sdef, decls = t.children[0], t.children[1:]
        self.top_struct_def(sdef)
        self.top_var_decl(Tree("var_decl", [_type_token(sdef), *decls], t.meta))

    def top_buffer_decl(self, t: Tree):
        """`cbuffer`/`tbuffer` blocks: fxc accepts them for SM 2/3 and their members are plain uniforms."""
        for c in t.children:
            if isinstance(c, Tree) and c.data == "var_decl":
                self.top_var_decl(c)

    def _split_decl(self, children):
        mods = []
        i = 0
        while i < len(children) and isinstance(children[i], Token) and children[i].type in ("MODIFIER", "PARAM_MOD"):
            mods.append(str(children[i]))
            i += 1
        return mods, children[i], children[i + 1:]

    def top_typedef_decl(self, t: Tree):
        mods, type_node, rest = self._split_decl(t.children)
        base = self.type_of(type_node)
        for i in range(0, len(rest), 2):
            name = str(rest[i])
            ty = self.array_type(base, rest[i + 1])
            if name in self.types:
                self.error(E_REDEFINED, f"redefinition of type '{name}'", self.span(rest[i]))
            self.types[name] = ty
            self.effect.typedefs.append(N.Typedef(name, ty, self.span(rest[i])))

    def top_var_decl(self, t: Tree):
        mods, type_node, decls = self._split_decl(t.children)
        base = self.type_of(type_node)
        for d in decls:
            name_tok, dims, *rest = d.children
            ty = self.array_type(base, dims, sized_by_initializer=True)
            var = N.Variable(str(name_tok), ty, "global", self.span(name_tok), frozenset(mods))
            init_node = None
            for r in rest:
                if r is None:
                    continue
                if r.data == "semantic":
                    var.semantic = parse_semantic(str(r.children[0]))
                elif r.data == "register":
                    var.register = ",".join(str(c) for c in r.children if c is not None)
                elif r.data == "annotations":
                    var.annotations = self.annotations(r)
                elif r.data == "initializer":
                    init_node = r.children[0]
            if init_node is not None and ty.hlsl.startswith("shader"):
                self.shader_global(var, init_node)
            elif init_node is not None:
                if isinstance(init_node, Tree) and init_node.data == "sampler_state":
                    var.states = [self.state(s, sampler=True) for s in init_node.children if isinstance(s, Tree)]
                    for s in var.states:
                        if s.key == "texture" and isinstance(s.value, N.Variable):
                            var.texture = s.value
                else:
                    var.init = self.initializer(init_node, ty)
                    var.type = _sized(ty, var.init)
            elif _unsized(ty):
                self.error(E_CONST, f"array size must be given for '{var.name}' (or an initializer that sets it)",
                           var.span)
            elif "const" in mods and "static" in mods:
                self.error(E_CONST, f"static const '{var.name}' needs an initializer", var.span)
            self.declare(var)
            self.effect.globals.append(var)

    def shader_global(self, var: N.Variable, node) -> None:
        """`VertexShader vs = compile vs_2_0 f();` or an array of them: the bindings, for passes to select."""
        items = [c for c in node.children if c is not None] if node.data == "init_list" else [node]
        size = var.type.size if isinstance(var.type, ArrayType) else None
        for it in items:
            if isinstance(it, Tree) and it.data == "compile_value":
                profile = str(it.children[1])
                stage = "vertex" if profile in VS_PROFILES else "pixel" if profile in PS_PROFILES else None
                var.shaders.append(self.shader_binding(it, stage, self.span(it)))
            elif isinstance(it, Tree) and it.data == "asm_value":
                var.shaders.append(N.AsmShader(None, self.span(it)))
            elif isinstance(it, Tree) and it.data == "name" and str(it.children[0]).upper() == "NULL":
                var.shaders.append(None)
            else:
                self.error(E_TYPE, f"'{var.name}' must be initialized with 'compile <profile> <function>(...)'",
                           self.span(it))
        if size and len(items) != size:
            self.error(E_ARGS, f"'{var.name}' has {size} elements, {len(items)} shaders given", var.span)

    def annotations(self, t: Tree) -> list:
        out = []
        for a in t.children:
            mods, type_node, rest = self._split_decl(a.children)
            name_tok, dims, value = rest
            ty = self.array_type(self.type_of(type_node), dims)
            out.append(N.Annotation(ty, str(name_tok), self.annotation_value(value, ty), self.span(name_tok)))
        return out

    def annotation_value(self, v, ty: Type):
        """An annotation's value, evaluated: a string, number, bool or tuple. A bare undeclared name is kept as
        its text (`string Object = PointLight0;`), as the D3DX effect compiler does."""
        node = v
        while isinstance(node, Tree) and node.data == "expr_value":
            node = node.children[0]
        if isinstance(node, Tree) and node.data == "name" and self.lookup(str(node.children[0])) is None:
            return str(node.children[0])
        if isinstance(node, Tree) and node.data == "init_list":
            e = self.init_list(node, ty) if not _is_string(ty) else None
            if e is None:
                return tuple(self.annotation_value(c, STRING) for c in node.children if c is not None)
        else:
            e = self.expr(node)
        if e.type is ERROR:
            return None
        if e.type == STRING:
            return e.value if isinstance(e, N.Literal) else None
        if isinstance(ty, NumericType) and isinstance(e.type, NumericType):
            e = self.convert(e, ty, explicit=True)
        val = dword_value(e) if isinstance(e.type, NumericType) and e.type.is_scalar else static_value(e)
        if val is None:
            self.error(E_CONST, "annotation value must be a constant expression", e.span)
        return val

    def literal_value(self, tok: Token):
        s = str(tok)
        if tok.type == "FLOAT":
            return float(s.rstrip("fFhHlL"))
        if tok.type == "INT":
            s2 = s.rstrip("uUlL")
            if s2[:2] in ("0x", "0X"):
                return int(s2, 16)
            if len(s2) > 1 and s2[0] == "0":  # octal, as in C
                if "8" in s2 or "9" in s2:
                    self.error(E_LEXICAL, f"invalid digit in the octal literal '{s}'", self.span(tok))
                    return 0
                return int(s2, 8)
            return int(s2)
        if tok.type == "BOOL_LIT":
            return s.lower() == "true"
        return s

    # ------------------------------------------------------------------ types
    def type_of(self, t) -> Type:
        if isinstance(t, Token):
            return self.named_type(t)
        d = t.data
        if d == "type":
            return self.named_type(t.children[0])
        if d == "vector_type":
            b = self.named_type(t.children[0])
            n = int(t.children[1])
            if isinstance(b, NumericType) and b.is_scalar and 1 <= n <= 4:
                return vector(b.base, n)
            self.error(E_TYPE, "invalid vector type", self.span(t))
            return ERROR
        if d == "matrix_type":
            b = self.named_type(t.children[0])
            r, c = int(t.children[1]), int(t.children[2])
            if isinstance(b, NumericType) and b.is_scalar and 1 <= r <= 4 and 1 <= c <= 4:
                return NumericType(b.base, r, c)
            self.error(E_TYPE, "invalid matrix type", self.span(t))
            return ERROR
        if d == "vector_default":
            return vector("float", 4)
        if d == "matrix_default":
            return NumericType("float", 4, 4)
        if d == "struct_ref":
            return self.named_type(t.children[0])
        raise AssertionError(d)

    def named_type(self, tok: Token) -> Type:
        name = str(tok)
        ty = self.types.get(name)
        if ty is None:
            ty = parse_builtin(name)
        if ty is None:
            self.error(E_UNDECLARED, f"unknown type '{name}'", self.span(tok))
            return ERROR
        return ty

    def array_type(self, base: Type, dims: Tree | None, sized_by_initializer: bool = False) -> Type:
        """`sized_by_initializer`: a variable's outer `[]` may be empty, its initializer gives the size."""
        if dims is None or not dims.children:
            return base
        ty = base
        for k, d in reversed(list(enumerate(dims.children))):
            size = 0
            if d is None and k == 0 and sized_by_initializer:
                pass  # size 0 until the initializer sets it (an unsized variable without one is E0212)
            elif d is None:  # `float a[]`: the model has no arrays of unknown size
                self.error(E_CONST, "array size must be given (a positive integer constant)", self.span(dims))
            else:
                e = self.expr(d)
                v = const_value(e)
                if not isinstance(v, (int, float)) or isinstance(v, bool) or v != int(v) or v <= 0:
                    if e.type is not ERROR:
                        self.error(E_CONST, "array size must be a positive integer constant", e.span)
                else:
                    size = int(v)
            ty = ArrayType(ty, size)
        return ty

    def semantic_of(self, parts) -> N.Semantic | None:
        sem = None
        for p in parts:
            if isinstance(p, Tree) and p.data == "semantic":
                sem = parse_semantic(str(p.children[0]))
        return sem

    # ------------------------------------------------------------------ functions
    def top_function(self, t: Tree):
        mods, type_node, rest = self._split_decl(t.children)
        name_tok, params_node, *tail = rest
        ret = self.type_of(type_node)
        body_node = tail[-1] if tail and isinstance(tail[-1], Tree) and tail[-1].data == "block" else None
        sem = self.semantic_of(tail)
        name = str(name_tok)
        fn = N.Function(name, ret, [], self.span(name_tok), sem, None, frozenset(mods))
        if name in self.scopes[0]:
            self.error(E_REDEFINED, f"'{name}' is already declared as a variable", fn.span)
        self.scopes.append({})
        if params_node.data == "params":
            for p in params_node.children:
                if p is None:
                    continue
                fn.params.append(self.param(p))
        elif params_node.data == "void_params" and str(params_node.children[0]) != "void":
            self.error(E_TYPE, f"parameter of type '{params_node.children[0]}' needs a name", self.span(params_node))
        # Link to an earlier declaration with the same parameter types.
        overloads = self.functions.setdefault(name, [])
        prev = next((f for f in overloads if [str(p.type) for p in f.params] == [str(p.type) for p in fn.params]), None)
        if prev is not None:
            if prev.body is not None and body_node is not None:
                self.error(E_REDEFINED, f"redefinition of function '{fn.signature}'", fn.span,
                           [(prev.span, "first defined here")])
            target = prev
            if body_node is not None:
                prev.params, prev.span = fn.params, fn.span
                prev.return_semantic = fn.return_semantic or prev.return_semantic
        else:
            overloads.append(fn)
            self.effect.functions.append(fn)
            target = fn
        if body_node is not None:
            self.func = target
            target.body = self.block(body_node, new_scope=False)
            if not _is_void(ret) and ret is not ERROR and not always_exits(target.body):
                self.error(E_NO_RETURN, f"function '{name}' must return a value on every path", fn.span)
            self.func = None
        self.scopes.pop()

    def param(self, p: Tree) -> N.Variable:
        mods, type_node, rest = self._split_decl(p.children)
        name_tok, dims, *tail = rest
        ty = self.array_type(self.type_of(type_node), dims)
        direction = "inout" if "inout" in mods or {"in", "out"} <= set(mods) else "out" if "out" in mods else "in"
        storage = frozenset(m for m in mods if m in ("uniform", "const"))
        var = N.Variable(str(name_tok), ty, "param", self.span(name_tok), storage, direction=direction)
        var.semantic = self.semantic_of([x for x in tail if isinstance(x, Tree) and x.data != "expr"])
        default = [x for x in tail if x is not None
                   and not (isinstance(x, Tree) and x.data in ("semantic", "register", "packoffset"))]
        if default:
            var.init = self.convert(self.expr(default[-1]), ty)
        var.interpolation = tuple(m for m in mods if m in ("linear", "centroid", "nointerpolation", "noperspective"))
        self.declare(var)
        return var

    # ------------------------------------------------------------------ statements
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
            s = self._stmt(t)
            temps = self.pending
        finally:
            self.pending = outer
        out = [N.DeclStmt(self.span(t), temps)] if temps else []
        return out + ([s] if s is not None else [])

    def stmt(self, t) -> N.Stmt | None:
        """A statement in a place that holds one (its temporaries' declaration in a block with it)."""
        out = self.stmts(t)
        return out[0] if len(out) == 1 else N.Block(self.span(t), out) if out else None

    def _stmt(self, t) -> N.Stmt | None:
        d = t.data
        sp = self.span(t)
        if d == "block":
            return self.block(t)
        if d == "local_decl":
            return self.local_decl(t)
        if d == "local_struct":
            self.top_struct_def(t.children[0])
            return None
        if d == "local_struct_decl":
            self.top_struct_def(t.children[0])
            return self.local_decl(Tree("local_decl", [_type_token(t.children[0]), *t.children[1:]], t.meta))
        if d == "switch_stmt":
            return self.switch(t)
        if d == "expr_stmt":
            node = t.children[0]
            if isinstance(node, Tree) and node.data == "assign" and isinstance(node.children[0], Tree) \
                    and node.children[0].data == "construct":
                return self.construct_assign(node, sp)
            return N.ExprStmt(sp, self.expr(node))
        if d == "empty_stmt":
            return None
        if d == "if_stmt":
            attrs = self.attributes(t.children[0])
            cond = self.condition(t.children[1])
            then = self.sub_stmt(t.children[2])
            other = self.sub_stmt(t.children[3]) if len(t.children) > 3 and t.children[3] is not None else None
            return N.If(sp, cond, then, other, attrs)
        if d == "for_stmt":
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
            self.loop_depth += 1
            outer_switch, self.switch_depth = self.switch_depth, 0
            body = self.sub_stmt(t.children[4])
            self.loop_depth -= 1
            self.switch_depth = outer_switch
            self.scopes.pop()
            if isinstance(init, N.DeclStmt):
                for v in init.vars:
                    self.scopes[-1][("loop", v.name)] = v
            return N.For(sp, init, cond, step, body, attrs)
        if d == "while_stmt":
            attrs = self.attributes(t.children[0])
            cond = self.condition(t.children[1])
            self.loop_depth += 1
            outer_switch, self.switch_depth = self.switch_depth, 0
            body = self.sub_stmt(t.children[2])
            self.loop_depth -= 1
            self.switch_depth = outer_switch
            return N.While(sp, cond, body, attrs)
        if d == "do_stmt":
            attrs = self.attributes(t.children[0])
            self.loop_depth += 1
            outer_switch, self.switch_depth = self.switch_depth, 0
            body = self.sub_stmt(t.children[1])
            self.loop_depth -= 1
            self.switch_depth = outer_switch
            return N.DoWhile(sp, body, self.condition(t.children[2]), attrs)
        if d in ("break_stmt", "continue_stmt"):
            if d == "break_stmt" and self.switch_depth:
                return N.Break(sp)  # ends the innermost switch (see switch)
            if self.loop_depth == 0:
                self.error(E_BAD_STMT, f"'{d[:-5]}' outside a loop", sp)
            return N.Break(sp) if d == "break_stmt" else N.Continue(sp)
        if d == "return_stmt":
            value = t.children[0] if t.children else None
            ret = self.func.return_type if self.func else VOID
            if value is None:
                if not _is_void(ret) and ret is not ERROR:
                    self.error(E_TYPE, f"function must return a value of type '{ret}'", sp)
                return N.Return(sp, None)
            e = self.expr(value)
            if _is_void(ret):
                self.error(E_TYPE, "void function cannot return a value", e.span)
                return N.Return(sp, e)
            return N.Return(sp, self.convert(e, ret))
        if d == "discard_stmt":
            return N.Discard(sp)
        raise AssertionError(d)

    def temp(self, ty: Type, init: N.Expr | None, sp: Span) -> N.Variable:
        """A compiler temporary local, `fx_tmpN` (a plain name, as GLSL and Python need one)."""
        self.temps += 1
        var = N.Variable(f"fx_tmp{self.temps}", ty, "local", sp, frozenset(), init=init, synthetic=True)
        if self.func is not None:
            self.func.locals.append(var)
        return var

    def switch(self, t: Tree) -> N.Stmt:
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
        sel = self.convert(sel, INT)
        groups = []  # [labels (int values or "default"), statements]
        self.switch_depth += 1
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
        labels = [x for g in groups for x in g[0] if x != "default"]
        if len(set(labels)) != len(labels):
            self.error(E_REDEFINED, "duplicate case label in switch", sp)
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
        return N.Block(sp, out)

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
            out.append(str(a.children[0]).lower())
        return tuple(out)

    def condition(self, t) -> N.Expr:
        e = self.expr(t)
        if e.type is ERROR:
            return e
        if isinstance(e.type, NumericType) and e.type.is_scalar:
            return self.convert(e, BOOL)
        if isinstance(e.type, NumericType) and e.type.is_vector:
            # fxc takes the first component of a vector condition (with a warning)
            return self.convert(self.convert(e, NumericType(e.type.base)), BOOL)
        self.error(E_TYPE, f"condition must be a scalar, not '{e.type}'", e.span)
        return self.bad(e.span)

    def local_decl(self, t: Tree) -> N.DeclStmt:
        mods, type_node, decls = self._split_decl(t.children)
        base = self.type_of(type_node)
        out = []
        for d in decls:
            name_tok, dims, *rest = d.children
            ty = self.array_type(base, dims, sized_by_initializer=True)
            var = N.Variable(str(name_tok), ty, "local", self.span(name_tok), frozenset(mods))
            init = [r for r in rest if r is not None
                    and not (isinstance(r, Tree) and r.data in ("semantic", "register", "packoffset"))]
            if init:
                var.init = self.initializer(init[-1], ty)
                var.type = _sized(ty, var.init)
            elif _unsized(ty):
                self.error(E_CONST, f"array size must be given for '{var.name}' (or an initializer that sets it)",
                           var.span)
            elif "const" in mods:
                self.error(E_CONST, f"const '{var.name}' needs an initializer", var.span)
            self.declare(var)  # after the initializer, so `float x = x;` reads an outer x (C would read the new one)
            if self.func is not None:
                self.func.locals.append(var)
            out.append(var)
        return N.DeclStmt(self.span(t), out)

    def initializer(self, node, ty: Type) -> N.Expr:
        if isinstance(node, Tree) and node.data == "init_list":
            return self.init_list(node, ty)
        if isinstance(node, Tree) and node.data == "sampler_state":
            self.error(E_TYPE, "sampler_state is only valid for a global sampler", self.span(node))
            return self.bad(self.span(node))
        return self.convert(self.expr(node), ty)

    def init_list(self, node: Tree, ty: Type) -> N.Expr:
        sp = self.span(node)
        elems = []
        for c in node.children:
            if c is None:
                continue
            if isinstance(c, Tree) and c.data == "init_list":
                inner = ty.elem if isinstance(ty, ArrayType) else ty
                elems.append(self.init_list(c, inner))
            else:
                elems.append(self.expr(c))
        # Flatten to scalar components, then regroup per the target type (C brace elision).
        flat = []
        for e in elems:
            flat.extend(self.components(e))
        if any(e.type is ERROR for e in flat):
            return self.bad(sp, *flat)
        if isinstance(ty, ArrayType) and ty.size == 0:
            # `float a[] = {...}`: the size comes from the initializer (whole elements only)
            per = len(list(_leaf_types(ty.elem)))
            if per and flat and len(flat) % per == 0:
                ty = ArrayType(ty.elem, len(flat) // per)
        leaves = list(_leaf_types(ty))
        if len(flat) != len(leaves):
            self.error(E_ARGS, f"initializer has {len(flat)} components, '{ty}' needs {len(leaves)}", sp)
            return self.bad(sp)
        return N.InitList(ty, sp, [self.convert(e, lt) for e, lt in zip(flat, leaves)])

    def components(self, e: N.Expr) -> list:
        """Scalar components of an expression (initializer lists, aggregate casts and constructors): vectors,
        matrices row by row, struct fields and array elements in order, as typed sub-expressions."""
        t = e.type
        if isinstance(e, N.InitList):
            return list(e.elems)
        if self.func is not None and _splits(t) and N.has_effects(e):
            # `(float4)f(x)`, `(S)a[i++]`: evaluated once, into a temporary the first component assigns
            tmp = self.temp(t, None, e.span)
            self.pending.append(tmp)
            comps = self.components(N.VarRef(t, e.span, tmp))
            first = comps[0]
            comps[0] = N.Binary(first.type, e.span, ",", N.Assign(t, e.span, "=", N.VarRef(t, e.span, tmp), e), first)
            return comps
        if isinstance(t, StructType):
            return [c for f in t.fields for c in self.components(N.Member(f.type, e.span, e, f))]
        if isinstance(t, ArrayType):
            return [c for i in range(t.size) for c in self.components(
                N.Index(t.elem, e.span, e, N.Literal(INT, e.span, i)))]
        if not isinstance(t, NumericType) or t.is_scalar:
            return [e]
        if t.is_vector:
            return [N.Swizzle(NumericType(t.base), e.span, e, (i,), "xyzw"[i]) for i in range(t.cols)]
        return [N.MatrixSwizzle(NumericType(t.base), e.span, e, ((r, c),), f"_m{r}{c}")
                for r in range(t.rows) for c in range(t.cols)]

    # ------------------------------------------------------------------ techniques and states
    def top_technique(self, t: Tree):
        ch = [c for c in t.children[1:]]
        name = next((str(c) for c in ch if isinstance(c, Token) and c.type == "IDENT"),
                    f"technique{len(self.effect.techniques)}")
        if str(t.children[0]) in ("technique10", "technique11"):
            self.warn("W0005", f"{t.children[0]} '{name}' skipped: Direct3D 10/11 techniques are not built for "
                               "DX9", self.span(t.children[0]))
            return
        ann = next((self.annotations(c) for c in ch if isinstance(c, Tree) and c.data == "annotations"), [])
        tech = N.Technique(name, ann, [], self.span(t.children[0]))
        names = set()
        for p in ch:
            if isinstance(p, Tree) and p.data == "pass":
                ps = self.pass_(p, len(tech.passes))
                if ps.name in names:
                    self.error(E_REDEFINED, f"duplicate pass '{ps.name}' in technique '{name}'", ps.span)
                names.add(ps.name)
                tech.passes.append(ps)
        if any(x.name == name for x in self.effect.techniques):
            self.error(E_REDEFINED, f"redefinition of technique '{name}'", tech.span)
        self.effect.techniques.append(tech)

    def pass_(self, p: Tree, index: int) -> N.Pass:
        ch = p.children[1:]
        name = next((str(c) for c in ch if isinstance(c, Token) and c.type == "IDENT"), f"p{index}")
        ann = next((self.annotations(c) for c in ch if isinstance(c, Tree) and c.data == "annotations"), [])
        ps = N.Pass(name, ann, [], self.span(p.children[0]))
        for s in ch:
            if isinstance(s, Tree) and s.data == "call_state":
                self.error(E_STATE, f"'{s.children[0]}(...)' is Direct3D 10/11 pass syntax (use technique10 or "
                           "technique11 for it)", self.span(s.children[0]))
            if isinstance(s, Tree) and s.data == "state":
                st = self.state(s)
                ps.states.append(st)
                if st.key in ("vertexshader", "pixelshader"):
                    stage = "vertex" if st.key == "vertexshader" else "pixel"
                    v = st.value
                    if isinstance(v, N.ShaderChoice):
                        ps.choices[stage] = v
                        v = v.chosen
                    if isinstance(v, N.AsmShader):
                        ps.asm[stage] = v
                        v = None
                    if isinstance(v, N.ShaderBinding) or v is None:
                        setattr(ps, stage + "_shader", v)
                    else:
                        self.error(E_TYPE, f"'{st.name}' must be 'compile <profile> <function>(...)' or NULL", st.span)
        return ps

    def state(self, s: Tree, sampler: bool = False) -> N.StateAssignment:
        name_tok, index, value = s.children
        name = str(name_tok)
        sp = self.span(name_tok)
        idx = int(index) if index is not None else None
        st = N.StateAssignment(name, idx, None, sp)
        stage = {"vertexshader": "vertex", "pixelshader": "pixel"}.get(name.lower())
        if value.data == "compile_value":
            st.value = self.shader_binding(value, stage, sp)
            return st
        if value.data == "asm_value":
            st.value = N.AsmShader(stage or "vertex", self.span(value))
            return st
        if value.data == "ref_value":
            st.value = self.state_ref(value.children[0])
            if value.children[1] is not None and st.value is not None:  # `<g_vLightPos[0]>`: one element
                var = st.value
                st.expr = N.Index(var.type.elem if isinstance(var.type, ArrayType) else var.type, sp,
                                  N.VarRef(var.type, sp, var), N.Literal(INT, sp, int(value.children[1])))
            return st
        if value.data == "type_value":  # an enum name that is also a type keyword (ColorArg1 = Texture)
            st.value = self.enum_word(name, value.children[0])
            return st
        node = value.children[0]
        if stage is not None:
            st.value = self.shader_value(node, stage)
            return st
        words = self.state_words(name, node)
        if words is not None:
            st.value = words
            return st
        if isinstance(node, Tree) and node.data == "name":
            tok = node.children[0]
            if str(tok).upper() == "NULL":
                st.value = None
                return st
            var = self.lookup(str(tok))
            if var is not None:
                st.value = var
                st.expr = N.VarRef(var.type, self.span(tok), var)
                return st
        e = self.expr(node)
        st.expr = e
        v = dword_value(e)
        if isinstance(e, N.VarRef):  # `(g_ref)`: a uniform reference
            v = e.var
        st.value = v if v is not None else e
        return st

    def enum_word(self, state: str, tok: Token):
        """An enum-like word of a state (`SrcAlpha`, `D3DBLEND_SRCALPHA`): its canonical name; unknown words are
        kept as written."""
        hit = states.enum_value(state, str(tok))
        if hit is None:
            return None if str(tok).upper() == "NULL" else str(tok)
        if isinstance(hit[0], bool):
            return hit[0]
        return hit[1] if states.is_mask_state(state) else hit[0]

    def state_words(self, state: str, node):
        """The value of a state written with enum/flag names (`Red | Green`, `(SRCALPHA)`, `Texture|Complement`),
        or None when the value is not made of names the state knows (then it is an ordinary expression)."""
        terms = []

        def collect(n):
            if isinstance(n, Tree) and n.data == "binop" and str(n.children[1]) in ("|", "+"):
                return collect(n.children[0]) and collect(n.children[2])
            if isinstance(n, Tree) and n.data == "name" and self.lookup(str(n.children[0])) is None:
                terms.append(n.children[0])
                return True
            if isinstance(n, Tree) and n.data == "int_lit" and len(terms) + 1 > 1:
                terms.append(n.children[0])
                return True
            return False

        if not collect(node) or not terms:
            return None
        if len(terms) == 1:
            return self.enum_word(state, terms[0])
        t = states.state_type(state)
        total = 0
        for tok in terms:
            hit = None if tok.type == "INT" else states.enum_value(state, str(tok))
            if tok.type == "INT":
                total |= self.literal_value(tok)
            elif hit is None or isinstance(hit[0], bool):
                self.error(E_STATE, f"'{tok}' is not a value of state '{state}'"
                           + (f" ({t})" if t else ""), self.span(tok))
                return str(tok)
            else:
                total |= hit[1]
        if states.is_mask_state(state) or t is None:
            return total
        return states.flag_text(state, total) or total

    def shader_value(self, node, stage: str):
        """`VertexShader = (vs)` / `(vsArray[i])` / NULL: the binding, or a ShaderChoice for an indexed array."""
        inner = node
        if isinstance(inner, Tree) and inner.data == "name" and str(inner.children[0]).upper() == "NULL":
            return None
        e = self.expr(node)
        if e.type is ERROR:
            return None
        base = e.base if isinstance(e, N.Index) else e
        var = base.var if isinstance(base, N.VarRef) else None
        if var is None or not var.shaders:
            self.error(E_TYPE, f"a {stage} shader state must be 'compile <profile> <function>(...)', a shader "
                       "variable, or NULL", e.span)
            return None
        for b in var.shaders:
            if b is not None and b.stage not in (None, stage):
                self.error(E_PROFILE, f"'{var.name}' holds a {b.stage} shader, not a {stage} shader", e.span)
                return None
        if isinstance(e, N.VarRef):
            if isinstance(var.type, ArrayType):
                self.error(E_TYPE, f"'{var.name}' is an array of shaders: select one with an index", e.span)
                return None
            return var.shaders[0]
        choice = N.ShaderChoice(stage, var, e.index, list(var.shaders), e.span)
        if select_choice(choice, {}) is None:
            self.error(E_CONST, f"index of '{var.name}' is not a constant or a variable with an initial value "
                       f"in 0..{len(var.shaders) - 1}", e.index.span)
        return choice

    def state_ref(self, tok: Token):
        var = self.lookup(str(tok))
        if var is None:
            self.error(E_UNDECLARED, f"undeclared identifier '{tok}'", self.span(tok))
        return var

    def shader_binding(self, value: Tree, stage: str | None, sp: Span):
        _, profile_tok, fn_tok, args_node = value.children
        profile = str(profile_tok)
        if profile not in VS_PROFILES and profile not in PS_PROFILES:
            self.error(E_PROFILE, f"unknown shader profile '{profile}'", self.span(profile_tok))
        elif stage == "vertex" and profile not in VS_PROFILES:
            self.error(E_PROFILE, f"'{profile}' is not a vertex shader profile", self.span(profile_tok))
        elif stage == "pixel" and profile not in PS_PROFILES:
            self.error(E_PROFILE, f"'{profile}' is not a pixel shader profile", self.span(profile_tok))
        args = [self.expr(a) for a in args_node.children if a is not None]
        name = str(fn_tok)
        cands = [f for f in self.functions.get(name, []) if f.body is not None]
        if not cands:
            self.error(E_TECH_FUNCTION, f"shader entry point '{name}' is not a defined function", self.span(fn_tok))
            return None
        chosen = None
        for f in cands:
            uniforms = [p for p in f.params if "uniform" in p.storage]
            needed = [p for p in uniforms if p.init is None]
            if len(needed) <= len(args) <= len(uniforms):
                chosen = f
                break
        if chosen is None:
            f = cands[0]
            n_uni = sum("uniform" in p.storage for p in f.params)
            self.error(E_ARGS, f"'{name}' has {n_uni} uniform parameter{'s' if n_uni != 1 else ''}, "
                       f"{len(args)} compile argument{'s' if len(args) != 1 else ''} given", self.span(fn_tok))
            return None
        uniforms = [p for p in chosen.params if "uniform" in p.storage]
        conv = [self.convert(a, p.type) for a, p in zip(args, uniforms)]
        for a in conv:
            # constants, uniforms, expressions of them and calls (`f(star_scale())`) are evaluated where the
            # shader runs; an argument must not write anything
            bad = next((n for n in N.walk(a) if isinstance(n, (N.Assign, N.IncDec))), None)
            if a.type is not ERROR and bad is not None:
                self.error(E_CONST, "a compile argument cannot assign (it is evaluated when the shader runs)",
                           bad.span)
        binding = N.ShaderBinding(stage or "vertex", profile, chosen, conv, sp)
        self.bindings.append(binding)
        return binding

    # ------------------------------------------------------------------ expressions
    def bad(self, sp: Span, *parts) -> N.Expr:
        """The expression of an error: type ERROR (no follow-on errors), keeping the operands that lowered."""
        return N.Invalid(ERROR, sp,
                         [p for p in parts if p is not None and not (isinstance(p, N.Invalid) and not p.parts)])

    def expr(self, t) -> N.Expr:
        if isinstance(t, Token):
            return self.token_expr(t)
        fn = getattr(self, "x_" + t.data, None)
        if fn is None:
            raise AssertionError(t.data)
        return fn(t)

    def token_expr(self, tok: Token) -> N.Expr:
        sp = self.span(tok)
        if tok.type == "FLOAT":
            s = str(tok)
            base = "half" if s[-1] in "hH" else "double" if s[-1] in "lL" else "float"
            return N.Literal(NumericType(base), sp, float(s.rstrip("fFhHlL")))
        if tok.type == "INT":
            s = str(tok)
            return N.Literal(UINT if "u" in s.lower() else INT, sp, self.literal_value(tok))
        if tok.type == "BOOL_LIT":
            return N.Literal(BOOL, sp, str(tok).lower() == "true")
        if tok.type == "IDENT":
            return self.x_name(Tree("name", [tok]))
        raise AssertionError(tok.type)

    def x_float_lit(self, t):
        return self.token_expr(t.children[0])

    x_int_lit = x_float_lit
    x_bool_lit = x_float_lit

    def x_string_lit(self, t):
        return N.Literal(STRING, self.span(t), "".join(_unquote(str(s)) for s in t.children))

    def x_name(self, t):
        tok = t.children[0]
        var = self.lookup(str(tok))
        sp = self.span(tok)
        if var is None:
            if str(tok) in self.functions or intrinsics.is_intrinsic(str(tok)):
                self.error(E_TYPE, f"function '{tok}' used as a value", sp)
            else:
                self.error(E_UNDECLARED, f"undeclared identifier '{tok}'", sp)
            return self.bad(sp)
        return N.VarRef(var.type, sp, var)

    def x_member(self, t):
        base = self.expr(t.children[0])
        name_tok = t.children[1]
        name = str(name_tok)
        sp = _join(base.span, self.span(name_tok))
        bt = base.type
        if bt is ERROR:
            return self.bad(sp, base)
        if isinstance(bt, StructType):
            f = bt.field(name)
            if f is None:
                self.error(E_SWIZZLE, f"struct '{bt.name}' has no field '{name}'", self.span(name_tok))
                return self.bad(sp)
            return N.Member(f.type, sp, base, f)
        if isinstance(bt, NumericType) and not bt.is_matrix:
            idx = _swizzle_indices(name, bt.size)
            if idx is None:
                self.error(E_SWIZZLE, f"invalid swizzle '.{name}' on '{bt}'", self.span(name_tok))
                return self.bad(sp)
            return N.Swizzle(vector(bt.base, len(idx)), sp, base, idx, name)
        if isinstance(bt, NumericType) and bt.is_matrix:
            els = _matrix_swizzle(name, bt.rows, bt.cols)
            if els is None:
                self.error(E_SWIZZLE, f"invalid matrix swizzle '.{name}' on '{bt}'", self.span(name_tok))
                return self.bad(sp)
            return N.MatrixSwizzle(vector(bt.base, len(els)), sp, base, els, name)
        self.error(E_SWIZZLE, f"'{bt}' has no member '{name}'", self.span(name_tok))
        return self.bad(sp)

    def x_index(self, t):
        base = self.expr(t.children[0])
        idx = self.expr(t.children[1])
        sp = self.span(t)
        if base.type is ERROR or idx.type is ERROR:
            return self.bad(sp, base, idx)
        bt = base.type
        if not (isinstance(idx.type, NumericType) and idx.type.is_scalar):
            self.error(E_TYPE, f"index must be a scalar, not '{idx.type}'", idx.span)
            return self.bad(sp)
        idx = self.convert(idx, INT) if idx.type.base not in ("int", "uint") else idx
        if isinstance(bt, ArrayType):
            return N.Index(bt.elem, sp, base, idx)
        if isinstance(bt, NumericType) and bt.is_matrix:
            return N.Index(bt.row_type(), sp, base, idx)
        if isinstance(bt, NumericType) and bt.is_vector:
            return N.Index(NumericType(bt.base), sp, base, idx)
        self.error(E_TYPE, f"cannot index a value of type '{bt}'", sp)
        return self.bad(sp)

    def x_unop(self, t):
        op = str(t.children[0])
        e = self.expr(t.children[1])
        sp = self.span(t)
        if e.type is ERROR:
            return self.bad(sp, e)
        if not isinstance(e.type, NumericType):
            self.error(E_TYPE, f"operator '{op}' needs a numeric operand, not '{e.type}'", sp)
            return self.bad(sp)
        if op == "!":
            return N.Unary(e.type.with_base("bool"), sp, op, self.convert(e, e.type.with_base("bool")))
        if op == "~":
            if e.type.base not in ("int", "uint"):
                self.error(E_TYPE, f"operator '~' needs an integer operand, not '{e.type}'", sp)
                return self.bad(sp)
            return N.Unary(e.type, sp, op, e)
        if e.type.base == "bool":
            e = self.convert(e, e.type.with_base("int"))
        if op == "-" and isinstance(e, N.Literal) and not isinstance(e.value, bool):
            return N.Literal(e.type, sp, -e.value)
        return N.Unary(e.type, sp, op, e)

    def x_pre_incdec(self, t):
        return self._incdec(t, str(t.children[0]), t.children[1], True)

    def x_post_incdec(self, t):
        return self._incdec(t, str(t.children[1]), t.children[0], False)

    def _incdec(self, t, op, target_node, prefix):
        target = self.expr(target_node)
        sp = self.span(t)
        if target.type is ERROR:
            return self.bad(sp)
        target = self.cast_target(target)
        self.check_lvalue(target)
        if not isinstance(target.type, NumericType):
            self.error(E_TYPE, f"operator '{op}' needs a numeric operand", sp)
            return self.bad(sp)
        return N.IncDec(target.type, sp, op, target, prefix)

    def x_binop(self, t):
        left = self.expr(t.children[0])
        op = str(t.children[1])
        right = self.expr(t.children[2])
        return self.binary(op, left, right, self.span(t))

    def binary(self, op: str, left: N.Expr, right: N.Expr, sp: Span) -> N.Expr:
        if left.type is ERROR or right.type is ERROR:
            return self.bad(sp, left, right)
        lt, rt = left.type, right.type
        if not (isinstance(lt, NumericType) and isinstance(rt, NumericType)):
            self.error(E_TYPE, f"operator '{op}' cannot combine '{lt}' and '{rt}'", sp)
            return self.bad(sp)
        shape = self.common_shape(lt, rt, sp, op)
        if shape is None:
            return self.bad(sp)
        if op in ("&&", "||"):
            base = "bool"
        elif op in ("&", "|", "^", "<<", ">>"):
            base = promote(lt.base, rt.base)
            if base not in ("int", "uint", "bool"):
                self.error(E_TYPE, f"operator '{op}' needs integer operands, not '{lt}' and '{rt}'", sp)
                return self.bad(sp)
            base = "int" if base == "bool" else base
        else:
            base = promote(lt.base, rt.base)
            if base == "bool" and op in ("+", "-", "*", "/", "%", "<", ">", "<=", ">="):
                base = "int"
        ot = NumericType(base, *shape)
        left, right = self.convert(left, ot), self.convert(right, ot)
        if op in ("/", "%") and base in ("int", "uint") and _has_zero(const_value(right)):
            self.error(E_DIV_ZERO, f"integer {'division' if op == '/' else 'modulo'} by constant zero", right.span)
            return self.bad(sp)
        rtype = ot.with_base("bool") if op in ("<", ">", "<=", ">=", "==", "!=", "&&", "||") else ot
        return N.Binary(rtype, sp, op, left, right)

    def common_shape(self, a: NumericType, b: NumericType, sp: Span, what: str):
        """Shape both operands convert to: a scalar splats; otherwise the smaller shape (fxc truncates)."""
        if a.is_scalar:
            return (b.rows, b.cols)
        if b.is_scalar:
            return (a.rows, a.cols)
        if a.is_matrix != b.is_matrix:
            self.error(E_TYPE, f"operator '{what}' cannot combine '{a}' and '{b}'", sp)
            return None
        return (min(a.rows, b.rows), min(a.cols, b.cols))

    def x_ternary(self, t):
        cond = self.expr(t.children[0])
        a = self.expr(t.children[1])
        b = self.expr(t.children[2])
        sp = self.span(t)
        if ERROR in (cond.type, a.type, b.type):
            return self.bad(sp, cond, a, b)
        if isinstance(a.type, NumericType) and isinstance(b.type, NumericType) and isinstance(cond.type, NumericType):
            shape = self.common_shape(a.type, b.type, sp, "?:")
            if shape is None:
                return self.bad(sp)
            if not cond.type.is_scalar:
                shape = self.common_shape(cond.type, NumericType("float", *shape), sp, "?:")
                if shape is None:
                    return self.bad(sp)
            ot = NumericType(promote(a.type.base, b.type.base), *shape)
            ct = NumericType("bool", *shape) if not cond.type.is_scalar else BOOL
            return N.Ternary(ot, sp, self.convert(cond, ct), self.convert(a, ot), self.convert(b, ot))
        if isinstance(cond.type, NumericType) and cond.type.is_scalar and _same_type(a.type, b.type):
            return N.Ternary(a.type, sp, self.convert(cond, BOOL), a, b)
        self.error(E_TYPE, f"'?:' branches have incompatible types '{a.type}' and '{b.type}'", sp)
        return self.bad(sp)

    def x_assign(self, t):
        target = self.expr(t.children[0])
        op = str(t.children[1])
        value = self.expr(t.children[2])
        sp = self.span(t)
        if target.type is ERROR:
            return self.bad(sp, value)
        if value.type is ERROR:  # still a write of the target: no read-before-assign or unused-local cascades
            return N.Assign(target.type, sp, op, target, value)
        target = self.cast_target(target)
        parts = self.cast_parts(target)
        if parts is not None:
            return self.spread_assign(target.type, parts, op, value, sp)
        self.check_lvalue(target)
        if op != "=":
            # `a op= b` types as `a = a op b`, converted back to the target type
            comb = self.binary(op[:-1], target, value, sp)
            if comb.type is ERROR:
                return comb
            value = comb.right
            if isinstance(target.type, NumericType) and isinstance(value.type, NumericType) \
                    and value.type.components > target.type.components:
                value = self.convert(value, NumericType(value.type.base, target.type.rows, target.type.cols))
            value = self.convert(value, target.type if not isinstance(target.type, NumericType)
                                 else target.type.with_base(value.type.base) if isinstance(value.type, NumericType)
                                 else target.type)
            return N.Assign(target.type, sp, op, target, value)
        return N.Assign(target.type, sp, op, target, self.convert(value, target.type))

    def x_comma(self, t):
        left = self.expr(t.children[0])
        right = self.expr(t.children[1])
        return N.Binary(right.type, self.span(t), ",", left, right)

    def cast_target(self, e: N.Expr) -> N.Expr:
        """A cast used as an l-value writes through to what it casts: `(float3)v4 = x` is `v4.xyz = x`,
        `(float)i = x` writes `i` (the value converts to its type)."""
        while isinstance(e, N.Convert) and e.explicit:
            inner, t = e.expr, e.type
            if e.kind == "base" or (isinstance(t, NumericType) and _same_type(t, inner.type)):
                e = inner
            elif e.kind == "truncate" and isinstance(inner.type, NumericType) and inner.type.is_vector:
                n = t.size
                e = N.Swizzle(vector(inner.type.base, n), e.span, inner, tuple(range(n)), "xyzw"[:n])
            else:
                break
        return e

    def cast_parts(self, e: N.Expr) -> list | None:
        """The l-values behind a flattening cast used as a target, one per component of the cast type in
        flattened order (`(float4)s` -> s's fields, `(float2x2)v4` -> v4.x..w, `(float2x2)m3x3` -> the upper-left
        2x2), or None for an expression that is no such cast."""
        if isinstance(e, N.InitList):  # struct, array and mixed casts (convert/array_cast flatten into one)
            parts = []
            for x in e.elems:
                while isinstance(x, N.Convert) and x.kind == "base":
                    x = x.expr
                parts.append(x)
            return parts
        if isinstance(e, N.Convert) and e.explicit and isinstance(e.type, NumericType) \
                and isinstance(e.expr.type, NumericType):
            frm, to = e.expr.type, e.type
            if e.kind == "cast":  # same number of components, another shape: row-major order both ways
                return self.components(e.expr)
            if e.kind == "truncate" and frm.is_matrix and to.is_matrix:
                return [N.MatrixSwizzle(NumericType(frm.base), e.span, e.expr, ((r, c),), f"_m{r}{c}")
                        for r in range(to.rows) for c in range(to.cols)]
        return None

    def spread_assign(self, ty: Type, parts: list, op: str, value: N.Expr, sp: Span) -> N.Expr:
        """`(T)x op= value` through the flattened components of x: the value, converted to T, goes into a
        temporary, then each part takes (or combines with) its component; the expression's value is the
        temporary."""
        if not all(self.check_lvalue(p) for p in parts):
            return self.bad(sp, value)
        if self.func is None:
            self.error(E_LVALUE, "a cast target outside a function", sp)
            return self.bad(sp, value)
        if op != "=" and not isinstance(ty, NumericType):
            self.error(E_TYPE, f"'{op}' on a cast to '{ty}': only '=' can spread a struct or array", sp)
            return self.bad(sp, value)
        tmp = self.temp(ty, None, sp)
        self.pending.append(tmp)
        ref = N.VarRef(ty, sp, tmp)
        out: N.Expr = N.Assign(ty, sp, "=", ref, self.convert(value, ty))
        for p, c in zip(parts, self.components(N.VarRef(ty, sp, tmp))):
            out = N.Binary(p.type, sp, ",", out, N.Assign(p.type, sp, op, p, self.convert(c, p.type)))
        return N.Binary(ty, sp, ",", out, N.VarRef(ty, sp, tmp))

    def check_lvalue(self, e: N.Expr) -> bool:
        root = e
        while True:
            if isinstance(root, N.Swizzle):
                if len(set(root.indices)) != len(root.indices):
                    self.error(E_LVALUE, f"swizzle '.{root.text}' repeats a component and cannot be assigned",
                               root.span)
                    return False
                root = root.base
            elif isinstance(root, N.MatrixSwizzle):
                root = root.base
            elif isinstance(root, (N.Member, N.Index)):
                root = root.base
            else:
                break
        if isinstance(root, N.VarRef):
            v = root.var
            if not v.is_const and v.kind == "global" and v.is_uniform and self.func is not None \
                    and not isinstance(v.type, (SamplerType, TextureType)) and not self.plain_file:
                # D3DX9's backwards-compatibility mode: the function writes a per-invocation copy
                if id(v) not in self.written_uniforms:
                    self.written_uniforms[id(v)] = v
                    self.warn("W0004", f"'{v.name}' is a uniform (a non-static global) written by a function: "
                                       "each shader invocation writes its own copy, as the D3DX9 effect "
                                       "compiler does (declare it static to say so)", e.span)
                return True
            if v.is_const or (v.kind == "global" and v.is_uniform):
                what = "a constant" if v.is_const else "a uniform"
                self.error(E_LVALUE, f"cannot assign to '{v.name}': it is {what}", e.span)
                return False
            if v.kind == "param" and "uniform" in v.storage:
                self.error(E_LVALUE, f"cannot assign to uniform parameter '{v.name}'", e.span)
                return False
            return True
        self.error(E_LVALUE, "expression is not assignable (not an l-value)", e.span)
        return False

    def x_cast(self, t):
        ty = self.array_type(self.type_of(t.children[0]), t.children[1])
        e = self.expr(t.children[2])
        sp = self.span(t)
        if ty is ERROR or e.type is ERROR:
            return self.bad(sp, e)
        if isinstance(ty, ArrayType) and isinstance(e.type, NumericType) and not _same_type(ty, e.type):
            return self.array_cast(e, ty, sp)
        return self.convert(e, ty, explicit=True, span=sp)

    def array_cast(self, e: N.Expr, ty: ArrayType, sp: Span) -> N.Expr:
        """`(float[4])v`, `(int[4])v`: fxc reinterprets a vector's (or matrix's) components as array elements."""
        leaves = list(_leaf_types(ty))
        comps = self.components(e)
        if len(leaves) != len(comps) or not all(isinstance(t, NumericType) for t in leaves):
            self.error(E_TYPE, f"cannot cast '{e.type}' to '{ty}' ({len(comps)} components, {len(leaves)} "
                       "elements)", sp)
            return self.bad(sp)
        return N.InitList(ty, sp, [self.convert(c, lt, explicit=True) for c, lt in zip(comps, leaves)])

    def x_construct(self, t):
        ty = self.type_of(t.children[0])
        sp = self.span(t)
        args = [self.expr(a) for a in t.children[1].children if a is not None]
        if ty is ERROR or any(a.type is ERROR for a in args):
            return self.bad(sp, *args)
        # struct and array arguments take part with their components, in order (fxc flattens them)
        args = [c for a in args for c in (self.components(a) if _aggregate(a.type) and _flat_numeric(a.type) else [a])]
        if not isinstance(ty, NumericType):
            self.error(E_TYPE, f"'{ty}' cannot be constructed with '(...)'", sp)
            return self.bad(sp)
        for a in args:
            if not isinstance(a.type, NumericType):
                self.error(E_TYPE, f"constructor argument of type '{a.type}' is not numeric", a.span)
                return self.bad(sp)
        total = sum(a.type.components for a in args)
        if len(args) == 1 and args[0].type.is_scalar and ty.components > 1:
            return self.convert(args[0], ty, span=sp)  # float3(0): splat
        if total != ty.components:
            self.error(E_ARGS, f"'{ty}' needs {ty.components} components, {total} given", sp)
            return self.bad(sp)
        conv = [self.convert(a, a.type.with_base(ty.base)) for a in args]
        if len(conv) == 1 and _same_type(conv[0].type, ty):
            return conv[0]
        return N.Construct(ty, sp, conv)

    def x_call(self, t):
        name_tok = t.children[0]
        name = str(name_tok)
        sp = self.span(t)
        args = [self.expr(a) for a in t.children[1].children if a is not None]
        if any(a.type is ERROR for a in args):
            return self.bad(sp, *args)
        if name in self.functions:
            return self.user_call(name, args, sp, name_tok)
        if intrinsics.is_intrinsic(name):
            try:
                params, result, outs = intrinsics.resolve(name, [a.type for a in args])
            except intrinsics.ArgumentCount as err:
                self.error(E_ARGS, str(err), sp)
                return self.bad(sp)
            except LookupError as err:
                self.error(E_NO_OVERLOAD, f"no matching overload for '{name}': {err}", sp)
                return self.bad(sp, *args)
            conv = []
            for i, (a, p) in enumerate(zip(args, params)):
                if i in outs:
                    a = self.cast_target(a)
                    self.check_lvalue(a)
                    if not _same_type(a.type, p):
                        self.error(E_TYPE, f"out argument {i + 1} of '{name}' must be '{p}', not '{a.type}'", a.span)
                    conv.append(a)
                else:
                    conv.append(self.convert(a, p, quiet_truncate=name == "mul"))
            return N.IntrinsicCall(result, sp, name, conv)
        var = self.lookup(name)
        if var is not None:
            self.error(E_TYPE, f"'{name}' is a variable, not a function", self.span(name_tok))
        else:
            self.error(E_NO_FUNCTION, f"undeclared function '{name}'", self.span(name_tok))
        return self.bad(sp, *args)

    def user_call(self, name, args, sp, name_tok):
        best, best_cost, tie = None, None, False
        for f in self.functions[name]:
            cost = self.match_cost(f, args)
            if cost is None:
                continue
            if best_cost is None or cost < best_cost:
                best, best_cost, tie = f, cost, False
            elif cost == best_cost:
                tie = True
        if best is None:
            sigs = "; ".join(f.signature for f in self.functions[name])
            given = ", ".join(str(a.type) for a in args)
            if len(self.functions[name]) == 1 and len(args) != len(self.functions[name][0].params):
                f = self.functions[name][0]
                self.error(E_ARGS, f"'{name}' takes {len(f.params)} argument{'s' if len(f.params) != 1 else ''}, "
                           f"{len(args)} given", self.span(name_tok))
            else:
                self.error(E_NO_OVERLOAD, f"no matching overload for '{name}({given})'; candidates: {sigs}", sp)
            return self.bad(sp, *args)
        if tie:
            self.error(E_NO_OVERLOAD, f"ambiguous call to overloaded function '{name}'", sp)
        conv = []
        before, after = [], []  # copy-in and copy-out through the temporaries of flattening-cast arguments
        for a, p in zip(args, best.params):
            if p.direction in ("out", "inout"):
                a = self.cast_target(a)
                parts = self.cast_parts(a) if self.func is not None else None
                if parts is None:
                    self.check_lvalue(a)
                    conv.append(a)
                    continue
                # `f((float4)s)`: the callee writes a temporary, copied into s's components when it returns
                if not all(self.check_lvalue(x) for x in parts):
                    return self.bad(sp, *args)
                tmp = self.temp(a.type, None, a.span)
                self.pending.append(tmp)
                if p.direction == "inout":
                    before.append(N.Assign(a.type, a.span, "=", N.VarRef(a.type, a.span, tmp), a))
                after += [N.Assign(x.type, a.span, "=", x, self.convert(c, x.type))
                          for x, c in zip(parts, self.components(N.VarRef(a.type, a.span, tmp)))]
                conv.append(N.VarRef(a.type, a.span, tmp))
            else:
                conv.append(self.convert(a, p.type))
        # default parameter values fill the rest
        for p in best.params[len(args):]:
            conv.append(p.init)
        call = N.Call(best.return_type, sp, best, conv)
        if not before and not after:
            return call
        steps = before + [call] + after
        if not _is_void(best.return_type):
            result = self.temp(best.return_type, None, sp)
            self.pending.append(result)
            steps[len(before)] = N.Assign(result.type, sp, "=", N.VarRef(result.type, sp, result), call)
            steps.append(N.VarRef(result.type, sp, result))
        out = steps[0]
        for x in steps[1:]:
            out = N.Binary(x.type, sp, ",", out, x)
        return out

    def match_cost(self, f: N.Function, args) -> int | None:
        params = f.params
        required = sum(1 for p in params if p.init is None)
        if not (required <= len(args) <= len(params)):
            return None
        cost = 0
        for a, p in zip(args, params):
            c = conversion_cost(a.type, p.type)
            if c is None or (p.direction != "in" and c != 0):
                return None
            cost += c
        return cost

    # ------------------------------------------------------------------ conversions
    def convert(self, e: N.Expr, to: Type, explicit: bool = False, span: Span | None = None,
                quiet_truncate: bool = False) -> N.Expr:
        frm = e.type
        sp = span or e.span
        if frm is ERROR or to is ERROR or _same_type(frm, to):
            return e
        if isinstance(frm, NumericType) and isinstance(to, NumericType):
            cur = e
            if frm.is_scalar and not to.is_scalar and frm.base != to.base:
                # change the base on the scalar first (folds literals), then splat
                cur = self.convert(e, NumericType(to.base), explicit, span)
                frm = cur.type
            if (frm.rows, frm.cols) != (to.rows, to.cols):
                shape_kind = _shape_conversion(frm, to, explicit)
                if shape_kind is None:
                    self.error(E_TYPE, f"cannot convert '{frm}' to '{to}'", sp)
                    return self.bad(sp)
                if shape_kind == "truncate" and not explicit and not quiet_truncate:
                    self.warn(W_TRUNCATION, f"implicit truncation of '{frm}' to '{to}'", sp)
                cur = N.Convert(NumericType(frm.base, to.rows, to.cols), sp, cur, shape_kind, explicit)
            if cur.type.base != to.base:
                if isinstance(cur, N.Literal) and not explicit:
                    value = _cast_literal(cur.value, to.base)
                    if value is not None:  # None: an infinite float to int, left to run time
                        return N.Literal(to, sp, value)
                cur = N.Convert(to, sp, cur, "base", explicit)
            return cur
        if isinstance(frm, SamplerType) and isinstance(to, SamplerType) and "sampler" in (frm.kind, to.kind):
            return e
        if isinstance(to, StructType) and explicit and isinstance(frm, NumericType) and frm.is_scalar:
            return N.Convert(to, sp, e, "cast", True)
        if explicit and (_aggregate(frm) or _aggregate(to)) and _flat_numeric(frm) and _flat_numeric(to):
            # fxc flattens both sides and copies component by component; a smaller target truncates
            flat = self.components(e)
            leaves = list(_leaf_types(to))
            if len(flat) >= len(leaves):
                return N.InitList(to, sp, [self.convert(c, lt) for c, lt in zip(flat, leaves)])
        self.error(E_TYPE, f"cannot convert '{frm}' to '{to}'", sp)
        return self.bad(sp)


# ---------------------------------------------------------------------- helpers
def conversion_cost(frm: Type, to: Type) -> int | None:
    if _same_type(frm, to):
        return 0
    if isinstance(frm, NumericType) and isinstance(to, NumericType):
        if (frm.rows, frm.cols) == (to.rows, to.cols):
            return 1 if frm.is_float == to.is_float else 2
        kind = _shape_conversion(frm, to, False)
        if kind == "splat":
            return 3
        if kind == "truncate":
            return 4
        return None
    if isinstance(frm, SamplerType) and isinstance(to, SamplerType) and "sampler" in (frm.kind, to.kind):
        return 1
    return None


def _shape_conversion(frm: NumericType, to: NumericType, explicit: bool) -> str | None:
    if frm.is_scalar:
        return "splat"
    if to.is_scalar:
        return "truncate"
    if frm.is_vector and to.is_vector:
        return "truncate" if to.cols < frm.cols else None
    if frm.is_matrix and to.is_matrix:
        return "truncate" if to.rows <= frm.rows and to.cols <= frm.cols else None
    if frm.components == to.components:
        return "cast"  # float4 <-> float2x2 reinterpretation, row by row
    return None


def _type_token(struct_def: Tree) -> Token:
    """A TYPE_NAME token naming the struct a `struct S { ... }` definition declares."""
    name = struct_def.children[0]
    return Token("TYPE_NAME", str(name), name.start_pos, name.line, name.column, name.end_line, name.end_column,
                 name.end_pos)


def _splits(t: Type) -> bool:
    """Whether `components` splits a value of type `t` into more than one part."""
    if isinstance(t, (StructType, ArrayType)):
        return len(list(_leaf_types(t))) > 1
    return isinstance(t, NumericType) and t.components > 1


def _is_discard(n) -> bool:
    return isinstance(n, N.Discard) or (isinstance(n, N.IntrinsicCall) and n.name == "clip")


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


def _has_zero(v) -> bool:
    """A constant value (scalar or tuple of components) with a zero component."""
    if isinstance(v, tuple):
        return any(_has_zero(x) for x in v)
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == 0


def _sized(declared: Type, init: N.Expr) -> Type:
    """The declared type, with an unsized outer array dimension taken from its initializer."""
    if isinstance(declared, ArrayType) and declared.size == 0 and isinstance(init.type, ArrayType):
        return init.type
    return declared


def _unsized(t: Type) -> bool:
    return isinstance(t, ArrayType) and t.size == 0


def _aggregate(t: Type) -> bool:
    return isinstance(t, (StructType, ArrayType))


def _flat_numeric(t: Type) -> bool:
    """A type made only of numeric leaves (what fxc's flattening casts accept)."""
    return all(isinstance(lt, NumericType) for lt in _leaf_types(t))


def _same_type(a: Type, b: Type) -> bool:
    if a is b:
        return True
    if isinstance(a, StructType) or isinstance(b, StructType):
        return False
    return a == b


def _is_string(t: Type) -> bool:
    return t == STRING or (isinstance(t, ArrayType) and t.elem == STRING)


def _is_void(t: Type) -> bool:
    return t is VOID


def _swizzle_indices(name: str, size: int) -> tuple | None:
    if not 1 <= len(name) <= 4:
        return None
    for letters in SWIZZLE_SETS:
        if all(c in letters for c in name):
            idx = tuple(letters.index(c) for c in name)
            if all(i < size for i in idx):
                return idx
            return None
    return None


def _matrix_swizzle(name: str, rows: int, cols: int) -> tuple | None:
    """`_m00_m11` (zero-based) or `_11_22` (one-based) → ((0, 0), (1, 1))."""
    if not name.startswith("_"):
        return None
    parts = name[1:].split("_")
    out = []
    for p in parts:
        if len(p) == 3 and p[0] == "m" and p[1:].isdigit():
            r, c = int(p[1]), int(p[2])
        elif len(p) == 2 and p.isdigit():
            r, c = int(p[0]) - 1, int(p[1]) - 1
        else:
            return None
        if not (0 <= r < rows and 0 <= c < cols):
            return None
        out.append((r, c))
    return tuple(out) if 1 <= len(out) <= 4 else None


def _leaf_types(t: Type):
    if isinstance(t, ArrayType):
        for _ in range(max(t.size, 1)):
            yield from _leaf_types(t.elem)
    elif isinstance(t, StructType):
        for f in t.fields:
            yield from _leaf_types(f.type)
    elif isinstance(t, NumericType):
        for _ in range(t.components):
            yield NumericType(t.base)
    else:
        yield t


def _join(a: Span, b: Span) -> Span:
    if a.file != b.file:
        return a
    return Span(a.file, a.line, a.col, b.end_line, b.end_col)


def _unquote(s: str) -> str:
    body = s[1:-1]
    if "\\" not in body:
        return body
    return body.encode("latin-1", "backslashreplace").decode("unicode_escape")


def lower(tree, pre, filename: str, recover: bool = False, lost_names=frozenset()) -> N.Effect:
    return Lowerer(pre, filename, recover, lost_names).lower(tree)
