"""Lowering of the effect layer: techniques, passes, states, shader bindings and shader variables."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import states
from ...ir import nodes as N
from ...ir.types import ERROR, INT, ArrayType, NumericType, parse_builtin
from ...proc.constfold import dword_value
from ...proc.select import select_choice
from ..lalr import Token, Tree
from ...codes import (E_ARGS, E_CONST, E_PROFILE, E_REDEFINED, E_STATE, E_SWIZZLE, E_TECH_FUNCTION, E_TYPE,
                      E_UNDECLARED, W_D3D10_TECHNIQUE)

VS_PROFILES = {"vs_1_1", "vs_2_0", "vs_2_a", "vs_2_sw", "vs_3_0", "vs_3_sw", "vs_4_0", "vs_4_0_level_9_1",
               "vs_4_0_level_9_3", "vs_4_1", "vs_5_0"}
PS_PROFILES = {"ps_1_1", "ps_1_2", "ps_1_3", "ps_1_4", "ps_2_0", "ps_2_a", "ps_2_b", "ps_2_sw", "ps_3_0",
               "ps_3_sw", "ps_4_0", "ps_4_0_level_9_1", "ps_4_0_level_9_3", "ps_4_1", "ps_5_0"}


class EffectLowering:
    """Techniques, passes, render and sampler states, `compile <profile> entry(args)` bindings with their compile
    arguments, and shader variables (arrays of them included)."""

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

    def top_technique(self, t: Tree):
        ch = [c for c in t.children[1:]]
        name = next((str(c) for c in ch if isinstance(c, Token) and c.type == "IDENT"),
                    f"technique{len(self.effect.techniques)}")
        if str(t.children[0]) in ("technique10", "technique11"):
            self.warn(W_D3D10_TECHNIQUE,
                      f"{t.children[0]} '{name}' skipped: Direct3D 10/11 techniques are not built for DX9",
                      self.span(t.children[0]))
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
            word = str(value.children[0])
            if states.enum_value(name, word) is None and isinstance(parse_builtin(word), NumericType):
                self.error(E_STATE, f"'{word}' is a type, not a value of state '{name}'", self.span(value))
            st.value = self.enum_word(name, value.children[0])
            return st
        node = value.children[0]
        if stage is not None:
            st.value = self.shader_value(node, stage)
            return st
        if isinstance(node, Tree) and node.data == "name" and parse_builtin(str(node.children[0])) is not None \
                and states.enum_value(name, str(node.children[0])) is not None:
            # `ColorArg1 = Texture` where a variable is named Texture: the keyword, as fxc reads it
            st.value = self.enum_word(name, node.children[0])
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

    def check_skipped_states(self, block: Tree) -> None:
        """What fxc checks in the block of a Direct3D 10 state object fxtool skips (vkd3d's state-block-syntax):
        an undeclared name is a scalar, so it cannot be indexed and swizzles only as `.x`/`.r`; a declared
        variable's swizzles are checked against its type (its array indices are not)."""
        stack = [s.children[2] for s in block.children if isinstance(s, Tree) and s.data == "state"]
        while stack:
            n = stack.pop()
            if not isinstance(n, Tree):
                continue
            stack.extend(n.children)
            base = n.children[0] if n.data in ("index", "member") else None
            if not (isinstance(base, Tree) and base.data == "name"):
                continue
            name = str(base.children[0])
            if self.lookup(name) is not None:
                if n.data == "member":
                    self.expr(n)  # reports a swizzle the variable's type does not have
            elif n.data == "index":
                self.error(E_UNDECLARED, f"undeclared identifier '{name}' cannot be indexed (fxc takes it for a "
                           "scalar)", self.span(base))
            elif set(str(n.children[1])) - set("xr"):
                self.error(E_SWIZZLE, f"invalid swizzle '.{n.children[1]}' of undeclared identifier '{name}' "
                           "(fxc takes it for a scalar)", self.span(n))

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


