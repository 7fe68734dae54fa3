"""Lowering of declarations and types: globals, structs, typedefs, buffers, functions, parameters and locals."""
from __future__ import annotations

import math
import re

from ...ir import nodes as N
from ...ir.semantics import parse_semantic
from ...ir.types import (ERROR, INT, STRING, ArrayType, NumericType, SamplerType, StructField, StructType,
                         TextureType, Type, parse_builtin, vector)
from ...proc.constfold import dword_value, static_value
from ...proc.flow import always_exits
from ..lalr import Token, Tree
from ..parser import D3D10_STATE_OBJECT_TYPES, SAMPLER_OBJECT_TYPES
from ...codes import (E_ARGS, E_CONST, E_NO_RETURN, E_REDEFINED, E_REGISTER, E_STATE, E_SYNTAX, E_TYPE,
                      E_UNDECLARED, W_D3D10_TECHNIQUE)
from .effect import PS_PROFILES, VS_PROFILES
from .util import constant_value, is_void

REGISTER_CLASSES = "cbis"  # SM 2/3: float, bool and int constants, samplers
REGISTER_STAGES = {"vs", "ps"} | VS_PROFILES | PS_PROFILES


class DeclLowering:
    """Declarations and types: the `top_<rule>` handlers (techniques: effect.py), annotations, types, array types,
    semantics, parameters, locals and their initializers."""

    def top_empty_decl(self, t):
        pass

    def top_struct_def(self, t: Tree, bare: bool = True) -> StructType:
        """`bare`: a definition that declares nothing else (`struct S { ... };`), which needs a name."""
        name_tok = t.children[0]
        if name_tok is None and bare:
            self.error(E_TYPE, "an unnamed struct that declares no variable", self.span(t))
        if name_tok is None:  # `struct { ... } v;`: a name of its own, for the backends to declare it by
            st = StructType(f"unnamed_struct{len(self.effect.structs)}", [], self.span(t))
        else:
            st = StructType(str(name_tok), [], self.span(name_tok))
        if st.name in self.types:
            self.error(E_REDEFINED, f"redefinition of type '{st.name}'", st.span)
        seen = {}
        if t.children[1] is not None:
            self.inherit(st, t.children[1], t.children[2:])
        for fd in t.children[2:]:
            mods, type_node, decls = self._split_decl(fd.children)
            base = self.type_of(type_node)
            self.check_modifiers(mods, base, self.span(type_node), "field", type_node)
            if base == STRING:
                self.error(E_TYPE, "a struct field cannot be a string", self.span(type_node))
            interp = tuple(m for m in mods if m in ("linear", "centroid", "nointerpolation", "noperspective"))
            for d in decls:
                ftype = self.array_type(base, d.children[1])
                sem = self.semantic_of(d.children[2:])
                f = StructField(str(d.children[0]), ftype, sem, self.span(d.children[0]), interp)
                f.packing = next((m for m in mods if m in ("row_major", "column_major")), None) or \
                    self.packing_at(f.span)
                if f.name in seen:
                    self.error(E_REDEFINED, f"duplicate field '{f.name}' in struct '{st.name}'", f.span)
                seen[f.name] = f
                st.fields.append(f)
        self.types[st.name] = st  # only now: inside its own definition the struct is incomplete, as in C
        self.effect.structs.append(st)
        return st

    def inherit(self, st: StructType, base_node: Tree, field_decls) -> None:
        """`struct B : A`: A's fields first, in A's layout; one that a field of B hides is renamed, so that member
        access finds B's and the backends see distinct names."""
        base = self.named_type(base_node.children[0])
        if not isinstance(base, StructType):
            if base is not ERROR:
                self.error(E_TYPE, f"a struct can inherit from a struct only, not '{base}'", self.span(base_node))
            return
        own = {str(d.children[0]) for fd in field_decls for d in self._split_decl(fd.children)[2]}
        taken = own | {f.name for f in base.fields}
        for f in base.fields:
            name = f.name
            while name in own or (name != f.name and name in taken):
                name = f"{base.name}_{name}"
            taken.add(name)
            st.fields.append(StructField(name, f.type, f.semantic, f.span, f.interpolation, f.packing))

    def top_struct_var_decl(self, t: Tree):
        """`[static|uniform ...] struct [S] { ... } s;`: the struct (type_of defines it), then variables of it."""
        self.top_var_decl(Tree("var_decl", t.children, t.meta))

    def top_buffer_decl(self, t: Tree):
        """`cbuffer`/`tbuffer` blocks: fxc accepts them for SM 2/3 and their members are plain uniforms."""
        if t.children[0] is not None and str(t.children[0]) != "single":  # `single cbuffer`: fx_5_0's word
            self.error(E_SYNTAX, f"syntax error: unexpected '{t.children[0]}'", self.span(t.children[0]))
        for c in t.children:
            if isinstance(c, Tree) and c.data in ("var_decl", "struct_var_decl"):
                self.top_var_decl(Tree("var_decl", c.children, c.meta))

    def _split_decl(self, children):
        mods = []
        i = 0
        while i < len(children) and isinstance(children[i], Token) and children[i].type in ("MODIFIER", "PARAM_MOD"):
            mods.append(str(children[i]))
            i += 1
        if isinstance(children[i], Tree) and children[i].data == "patch_type" and "const" not in mods:
            mods.append("const")  # a patch outside a tessellation stage is a const array
        if isinstance(children[i], Tree) and children[i].data == "type":  # a typedef's majority comes with it
            majority = self.typedef_majority.get(str(children[i].children[0]))
            if majority is not None and not {"row_major", "column_major"} & set(mods):
                mods.append(majority)  # one written at the use is checked against it (check_modifiers)
        return mods, children[i], children[i + 1:]

    def check_modifiers(self, mods: list, ty, sp, where: str, type_node=None) -> None:
        """fxc's rules for declaration modifiers: none twice, not both majorities, a majority only on a matrix
        (or an array of them, not a typedef of an array), none contradicting a typedef's, no `static uniform`,
        no `uniform` local, no storage modifier on a return type. `where`: "global", "local", "param", "field",
        "typedef" or "return"; `type_node` the type as written (a typedef's name)."""
        seen = set()
        for m in mods:
            if m in seen:
                self.error(E_TYPE, f"modifier '{m}' is given twice", sp)
            seen.add(m)
        majority = sorted({"row_major", "column_major"} & seen)
        elem = ty
        while isinstance(elem, ArrayType):
            elem = elem.elem
        named = str(type_node.children[0]) if isinstance(type_node, Tree) and type_node.data == "type" else None
        if len(majority) == 2:
            self.error(E_TYPE, "'row_major' and 'column_major' cannot both be given", sp)
        elif majority and named in self.array_typedefs and self.typedef_majority.get(named) != majority[0]:
            self.error(E_TYPE, f"'{majority[0]}' applies to matrices only, not the array type '{named}'", sp)
        elif majority and self.typedef_majority.get(named, majority[0]) != majority[0]:
            self.error(E_TYPE, f"'{majority[0]}' contradicts typedef '{named}', which is "
                       f"{self.typedef_majority[named]}", sp)
        elif majority and not (isinstance(elem, NumericType) and elem.is_matrix) and elem is not ERROR:
            self.error(E_TYPE, f"'{majority[0]}' applies to matrices only, not '{ty}'", sp)
        if where == "global" and {"static", "uniform"} <= seen:
            self.error(E_TYPE, "'static' and 'uniform' cannot both be given", sp)
        if where in ("global", "local") and "static" in seen and _holds_sampler(ty):
            self.error(E_TYPE, "a sampler (or a struct or array holding one) cannot be static: fxc binds samplers "
                       "to registers", sp)
        if where != "return" and "export" in seen:
            self.error(E_TYPE, "'export' applies to functions only", sp)
        if where == "local" and "uniform" in seen:
            self.error(E_TYPE, "a local variable cannot be 'uniform'", sp)
        if where == "return" and seen & {"uniform", "in", "out", "inout", "row_major", "column_major"}:
            self.error(E_TYPE, f"a return type cannot be '{sorted(seen)[0]}'", sp)

    def top_typedef_decl(self, t: Tree):
        mods, type_node, rest = self._split_decl(t.children)
        base = self.type_of(type_node)
        self.check_modifiers(mods, base, self.span(type_node), "typedef", type_node)
        for i in range(0, len(rest), 2):
            name = str(rest[i])
            ty = self.array_type(base, rest[i + 1])
            self.typedef_majority.pop(name, None)
            self.array_typedefs.discard(name)
            if isinstance(ty, ArrayType):
                self.array_typedefs.add(name)
            self.reserved_name(name, self.span(rest[i]))
            if name in ("matrix", "vector") or len(self.scopes) == 1 and parse_builtin(name) is not None \
                    and name.lower() not in ("matrix", "vector"):  # a function may shadow one (`float`), not the file
                where = "global " if len(self.scopes) == 1 else ""
                self.error(E_REDEFINED, f"a {where}typedef cannot redefine the builtin type '{name}'",
                           self.span(rest[i]))
            if name in self.types:
                self.error(E_REDEFINED, f"redefinition of type '{name}'", self.span(rest[i]))
            self.types[name] = ty
            majority = next((m for m in mods if m in ("row_major", "column_major")), None)
            leaf = _leaf(ty)
            if majority is None and isinstance(leaf, NumericType) and leaf.is_matrix:
                # fxc: a matrix typedef takes the #pragma pack_matrix in force where it is declared; before any
                # pragma it has none (the use decides), except that an array's elements are column-major then
                sp = self.span(rest[i])
                if any(p.file == sp.file and (p.line, p.col) < (sp.line, sp.col) for p, _ in self.pack_pragmas):
                    majority = self.packing_at(sp)
                elif isinstance(ty, ArrayType):
                    majority = "column_major"
            if majority is not None:
                self.typedef_majority[name] = majority
            self.effect.typedefs.append(N.Typedef(name, ty, self.span(rest[i])))

    def top_var_decl(self, t: Tree):
        mods, type_node, decls = self._split_decl(t.children)
        word = str(type_node.children[0]) if isinstance(type_node, Tree) and type_node.data == "type" else None
        if word in D3D10_STATE_OBJECT_TYPES:
            names = ", ".join(f"'{d.children[0]}'" for d in decls)
            self.warn(W_D3D10_TECHNIQUE, f"{word} {names} skipped: Direct3D 10/11 state objects are not built for "
                      "DX9", self.span(type_node))
            for d in decls:
                for r in d.children[2:]:
                    if isinstance(r, Tree) and r.data == "state_block":
                        self.check_skipped_states(r)
            return
        base = self.type_of(type_node)
        self.check_modifiers(mods, base, self.span(type_node), "global", type_node)
        for d in decls:
            name_tok, dims, *rest = d.children
            ty = self.array_type(base, dims, sized_by_initializer=True)
            var = N.Variable(str(name_tok), ty, "global", self.span(name_tok), frozenset(mods))
            packing = self.packing_at(var.span)
            if packing != self.effect.pack_matrix and not {"row_major", "column_major"} & var.storage:
                var.storage |= {packing}  # a #pragma pack_matrix between declarations: this one's packing
            init_node = None
            for r in rest:
                if r is None:
                    continue
                if r.data == "semantic":
                    var.semantic = parse_semantic(str(r.children[0]))
                elif r.data == "register":
                    self.register(var, r)
                elif r.data == "packoffset":
                    self.error(E_REGISTER, f"packoffset on '{var.name}': constant-buffer packing is Direct3D 10 "
                               "(shader model 4), not available for shader model 2/3", self.span(r))
                elif r.data == "annotations":
                    var.annotations = self.annotations(r)
                elif r.data == "initializer":
                    init_node = r.children[0]
                elif r.data == "state_block":
                    init_node = r
                    if not isinstance(ty, SamplerType) and r.children:  # an empty one fxc ignores
                        self.error(E_TYPE, f"a state block ('{{ ... }}') is only valid for a sampler, not "
                                   f"'{var.name}' of type '{ty}'", self.span(name_tok))
            if init_node is not None and ty.hlsl.startswith("shader"):
                self.shader_global(var, init_node)
            elif init_node is not None:
                if isinstance(init_node, Tree) and init_node.data in ("sampler_state", "state_block"):
                    if init_node.data == "sampler_state" and not _holds_sampler(ty):
                        self.error(E_TYPE, f"cannot initialize '{var.name}' of type '{ty}' with a sampler_state",
                                   self.span(name_tok))
                    for s in init_node.children:
                        if isinstance(s, Tree) and s.data == "call_state":  # `SetBlendState(...)`: D3D10/11 only
                            self.error(E_STATE, f"'{s.children[0]}(...)' is Direct3D 10/11 state syntax, not a "
                                       "sampler state", self.span(s.children[0]))
                    var.states = [self.state(s, sampler=True) for s in init_node.children
                                  if isinstance(s, Tree) and s.data != "call_state"]
                    for s in var.states:
                        if s.key == "texture" and isinstance(s.value, N.Variable):
                            if isinstance(_leaf(s.value.type), TextureType):
                                var.texture = s.value
                            elif s.value.type != ERROR:  # what binds it would sample a number
                                self.error(E_TYPE, f"sampler state 'Texture' needs a texture, not "
                                           f"'{s.value.name}' of type '{s.value.type}'", s.expr.span
                                           if s.expr is not None else s.span)
                else:
                    var.init = self.initializer(init_node, ty)
                    var.type = self.sized(var, ty)
                    read = next((n for n in N.walk(var.init) if isinstance(n, N.VarRef)
                                 and not {"static", "const"} <= n.var.storage), None)
                    if read is not None and "static" not in mods:  # a uniform's default value is stored data
                        self.uniform_defaults_read.append((var, read))
            elif _unsized(ty):
                self.error(E_CONST, f"array size must be given for '{var.name}' (or an initializer that sets it)",
                           var.span)
            # a static const without an initializer is 0, as a static is (fxc, SM < 6)
            self.declare(var)
            self.effect.globals.append(var)

    def register(self, var: N.Variable, r: Tree) -> None:
        """`register(c4)`, `register(c[4])`, `register(c[BASE + 2])`, `register(vs_3_0, c4)`; one clause per stage
        may be given. `var.register` keeps the text fxc's reflection shows ("vs_3_0,c4", brackets folded: "c6")."""
        *words, index = r.children
        first, reg = words[0], words[-1]
        stage = str(first) if len(words) == 2 else None
        name = str(reg)
        # fxc (SM < 6): the class letter, a number (none: 0) and letters after it, ignored (`c1abc` is c1); an
        # index in brackets adds to the number, a float truncated, a bool as 0 or 1 (`c2[-1]` is c1)
        word = re.fullmatch(r"([A-Za-z])(\d*)(\w*)", name)
        cls = word.group(1).lower()
        if cls not in REGISTER_CLASSES + "t" or (word.group(3) and (not word.group(2) or cls == "b")):
            self.error(E_REGISTER, f"'{name}' is not a shader model 2/3 register (c, b, i or s and a number)",
                       self.span(reg))
            return
        number = int(word.group(2) or 0)
        if index is not None:
            e = self.expr(index)
            v = constant_value(e)
            if not isinstance(v, (int, float)) or not math.isfinite(v) or number + math.trunc(v) < 0:
                if e.type is not ERROR:
                    self.error(E_CONST, "a register index must be a constant, the register number with it not "
                               "negative", e.span)
                return
            number += math.trunc(v)
        name = f"{word.group(1)}{number}"  # as written, without the letters after the number
        if stage is not None and stage not in REGISTER_STAGES:
            self.error(E_REGISTER, f"'{stage}' is not a shader stage or profile (vs, ps, vs_3_0, ...)",
                       self.span(first))
            return
        if cls == "t":  # a texture register: SM 2/3 binds textures through samplers, fxc ignores it there
            if not isinstance(_leaf(var.type), TextureType):
                self.error(E_REGISTER, f"'{name}': a t register is for a texture, not '{var.type}'", self.span(reg))
            return
        reg_new = N.Register(stage, cls, number)
        other = next((g for g in self.effect.globals if cls == "c" and reg_new in g.registers), None)
        if other is not None:  # fxc: overlapping constant reservations (SM 6 alone aliases them)
            self.error(E_REGISTER, f"'{var.name}' and '{other.name}' both reserve register {name}", self.span(reg),
                       [(other.span, f"'{other.name}' is declared here")])
        var.registers.append(reg_new)
        text = name if stage is None else f"{stage},{name}"
        var.register = text if var.register is None else f"{var.register} {text}"

    def annotations(self, t: Tree) -> list:
        out = []
        for a in t.children:
            mods, type_node, rest = self._split_decl(a.children)
            name_tok, dims, value = rest
            ty = self.array_type(self.type_of(type_node), dims)
            if "static" in mods:
                self.error(E_TYPE, f"annotation '{name_tok}' cannot be static", self.span(type_node))
            if any(o.name == str(name_tok) for o in out):
                self.error(E_REDEFINED, f"redefinition of annotation '{name_tok}'", self.span(name_tok))
            out.append(N.Annotation(ty, str(name_tok), self.annotation_value(value, ty), self.span(name_tok)))
        return out

    def annotation_value(self, v, ty: Type):
        """An annotation's value, evaluated: a string, number, bool or tuple. A string's bare undeclared name is kept as
        its text (`string Object = PointLight0;`), as the D3DX effect compiler does."""
        node = v
        while isinstance(node, Tree) and node.data == "expr_value":
            node = node.children[0]
        if isinstance(node, Tree) and node.data == "name" and self.lookup(str(node.children[0])) is None \
                and _is_string(ty):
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
            ty = self.named_type(t.children[0])
            if ty is not ERROR and not (isinstance(ty, StructType) and ty.name == str(t.children[0])):
                self.error(E_TYPE, f"'{t.children[0]}' is not a struct's own name (`struct` names a struct, not "
                           "a typedef or builtin type)", self.span(t))
                return ERROR
            return ty
        if d == "patch_type":
            n = int(t.children[2])
            if not 0 < n <= 65536:
                self.error(E_CONST, f"a patch has 1 to 65536 elements, not {n}", self.span(t))
            return ArrayType(self.named_type(t.children[1]), min(max(n, 1), 65536))
        if d == "struct_def":  # `uniform struct { ... } v;`, `typedef struct { ... } T;`
            return self.top_struct_def(t, bare=False)
        raise AssertionError(d)

    def named_type(self, tok: Token) -> Type:
        name = str(tok)
        ty = self.types.get(name)
        if ty is None:
            ty = parse_builtin(name)
        if ty is None and name in SAMPLER_OBJECT_TYPES:  # fxc reads `SamplerState` as a sampler for SM 2/3
            ty = SamplerType("sampler")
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
                v = constant_value(e)  # fxc (SM < 6) truncates a float size and reads a bool as 0 or 1
                v = math.trunc(v) if isinstance(v, (int, float)) and math.isfinite(v) else None
                if v is None or v <= 0:
                    if e.type is not ERROR:
                        self.error(E_CONST, "array size must be a positive integer constant", e.span)
                elif v > 65536:  # fxc's limit (vkd3d's suite: 65537 elements are refused)
                    self.error(E_CONST, f"array size {int(v)} is over 65536", e.span)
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

    def top_function(self, t: Tree):
        mods, type_node, rest = self._split_decl(t.children)
        name_tok, params_node, *tail = rest
        ret = self.type_of(type_node)
        self.check_modifiers(mods, ret, self.span(type_node), "return")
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
            defaults = [p.init is not None for p in fn.params]
            if True in defaults and not all(defaults[defaults.index(True):]):
                late = fn.params[defaults.index(False, defaults.index(True))]
                self.error(E_ARGS, f"parameter '{late.name}' follows a parameter with a default value and needs one",
                           late.span)
        elif params_node.data == "void_params" and str(params_node.children[0]) != "void":
            self.error(E_TYPE, f"parameter of type '{params_node.children[0]}' needs a name", self.span(params_node))
        # Link to an earlier declaration with the same parameter types.
        overloads = self.functions.setdefault(name, [])
        key = [_spelled(p.type) for p in fn.params]
        prev = next((f for f in overloads if [_spelled(p.type) for p in f.params] == key), None)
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
            types = dict(self.types)  # the typedefs and structs of the body are its own
            target.body = self.block(body_node, new_scope=False)
            self.types = types
            if not is_void(ret) and ret is not ERROR and not always_exits(target.body):
                self.error(E_NO_RETURN, f"function '{name}' must return a value on every path", fn.span)
            self.func = None
        self.scopes.pop()

    def param(self, p: Tree) -> N.Variable:
        mods, type_node, rest = self._split_decl(p.children)
        name_tok, dims, *tail = rest
        ty = self.array_type(self.type_of(type_node), dims)
        if isinstance(type_node, Tree) and type_node.data == "patch_type":
            self.error(E_TYPE, f"'{type_node.children[0]}' parameters are for hull and geometry shaders (SM 5)",
                       self.span(type_node))
        self.check_modifiers([m for m in mods if m not in ("in", "out")], ty, self.span(type_node), "param")
        direction = "inout" if "inout" in mods or {"in", "out"} <= set(mods) else "out" if "out" in mods else "in"
        if "uniform" in mods and direction != "in":
            self.error(E_TYPE, f"a uniform parameter cannot be '{direction}'", self.span(type_node))
        if "const" in mods and direction != "in":
            self.error(E_TYPE, f"a const parameter cannot be '{direction}'", self.span(type_node))
        storage = frozenset(m for m in mods if m in ("uniform", "const"))
        var = N.Variable(str(name_tok), ty, "param", self.span(name_tok), storage, direction=direction)
        var.semantic = self.semantic_of([x for x in tail if isinstance(x, Tree) and x.data != "expr"])
        default = [x for x in tail if x is not None
                   and not (isinstance(x, Tree) and x.data in ("semantic", "register", "packoffset"))]
        if default:
            var.init = self.initializer(default[-1], ty)
            if direction != "in":
                self.error(E_TYPE, f"an {direction} parameter cannot have a default value", var.init.span)
        var.interpolation = tuple(m for m in mods if m in ("linear", "centroid", "nointerpolation", "noperspective"))
        self.declare(var)
        return var

    def local_decl(self, t: Tree) -> N.DeclStmt:
        mods, type_node, decls = self._split_decl(t.children)
        base = self.type_of(type_node)
        self.check_modifiers(mods, base, self.span(type_node), "local", type_node)
        out = []
        for d in decls:
            name_tok, dims, *rest = d.children
            ty = self.array_type(base, dims, sized_by_initializer=True)
            var = N.Variable(str(name_tok), ty, "local", self.span(name_tok), frozenset(mods))
            if d.data == "local_state_declarator":  # its state block is dropped, as fxc does
                rest = [r for r in rest if isinstance(r, Tree) and r.data in ("semantic", "register", "packoffset")]
            init = [r for r in rest if r is not None
                    and not (isinstance(r, Tree) and r.data in ("semantic", "register", "packoffset"))]
            if init:
                var.init = self.initializer(init[-1], ty)
                var.type = self.sized(var, ty)
            elif _unsized(ty):
                self.error(E_CONST, f"array size must be given for '{var.name}' (or an initializer that sets it)",
                           var.span)
            elif "const" in mods:
                self.error(E_CONST, f"const '{var.name}' needs an initializer", var.span)
            self.declare(var)  # after the initializer, so `float x = x;` reads an outer x (C would read the new one)
            if "static" in mods and "const" not in mods and self.func is not None and self.hoist_static(var):
                continue
            if self.func is not None:
                self.func.locals.append(var)
            out.append(var)
        return N.DeclStmt(self.span(t), out)

    def hoist_static(self, var) -> bool:
        """A `static` local keeps its value from call to call (side-effects.shader_test: a counter): with a
        constant initializer, or none (zero, as statics start), it becomes a static global the function's code
        names; True where it did."""
        if var.init is None and isinstance(var.type, NumericType):
            var.init = self.convert(N.Literal(INT, var.span, 0), var.type)
        if var.init is None or static_value(var.init) is None:
            return False
        var.kind = "global"
        var.synthetic = True
        self.effect.globals.append(var)
        return True

    def sized(self, var: N.Variable, declared: Type) -> Type:
        """The declared type with an unsized outer dimension taken from `var`'s initializer; one the initializer
        cannot size (elements of no components, `struct emp arr[] = (struct emp)42;`) is refused."""
        t = _sized(declared, var.init)
        if _unsized(t) and var.init.type is not ERROR:
            self.error(E_CONST, f"the size of '{var.name}' cannot be taken from its initializer (its elements "
                       "have no components)", var.span)
        return t

    def initializer(self, node, ty: Type) -> N.Expr:
        if isinstance(node, Tree) and node.data == "init_list":
            return self.init_list(node, ty)
        if isinstance(node, Tree) and node.data == "sampler_state":
            self.error(E_TYPE, "sampler_state is only valid for a global sampler", self.span(node))
            return self.bad(self.span(node))
        e = self.expr(node)
        if _unsized(ty) and isinstance(e.type, ArrayType) and e.type.size:  # `float4 b[] = a;`: a's size
            ty = ArrayType(ty.elem, e.type.size)
        return self.convert(e, ty)


def _is_string(t: Type) -> bool:
    return t == STRING or (isinstance(t, ArrayType) and t.elem == STRING)


def _sized(declared: Type, init: N.Expr) -> Type:
    """The declared type, with an unsized outer array dimension taken from its initializer."""
    if isinstance(declared, ArrayType) and declared.size == 0 and isinstance(init.type, ArrayType):
        return init.type
    return declared


def _spelled(t: Type) -> str:
    """A parameter type as fxc tells overloads apart: `f(float1)` is another function than `f(float)`."""
    if isinstance(t, NumericType) and t.spelled:
        return f"{t.base}1" if t.spelled == "vector" else f"{t.base}1x1"
    return str(t)


def _unsized(t: Type) -> bool:
    return isinstance(t, ArrayType) and t.size == 0


def _leaf(t: Type) -> Type:
    while isinstance(t, ArrayType):
        t = t.elem
    return t


def _holds_sampler(t) -> bool:
    while isinstance(t, ArrayType):
        t = t.elem
    if isinstance(t, StructType):
        return any(_holds_sampler(f.type) for f in t.fields)
    return isinstance(t, SamplerType) and t.kind.startswith("sampler")
