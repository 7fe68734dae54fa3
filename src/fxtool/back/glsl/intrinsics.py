"""HLSL intrinsics in GLSL: the spelling table, helper templates, and an `intrinsic_<name>` method for the rest."""
from __future__ import annotations

from ...ir import nodes as N
from ...ir.intrinsics import TEXTURE_FUNCS, pow_base_needs_abs
from ...ir.types import INT, NumericType, SamplerType
from . import matrices as M
from ...codes import G_STAGE
from ...diagnostics import error
from .exprs import P_ADD, P_ASSIGN, P_COMMA, P_EQ, P_MUL, P_POST, P_REL, P_UNARY

# Same meaning, GLSL spelling (possibly the same name). Arguments pass through unchanged.
RENAMED = {
    "sin": "sin", "cos": "cos", "tan": "tan", "asin": "asin", "acos": "acos", "atan": "atan",
    "exp": "exp", "exp2": "exp2", "log": "log", "log2": "log2", "sqrt": "sqrt", "floor": "floor", "ceil": "ceil",
    "degrees": "degrees", "radians": "radians", "step": "step", "smoothstep": "smoothstep",
    "lerp": "mix", "frac": "fract", "rsqrt": "inversesqrt",
    "length": "length", "distance": "distance", "normalize": "normalize", "cross": "cross",
    "reflect": "reflect", "refract": "refract", "faceforward": "faceforward",
}
# Derivatives: fragment shaders only; GLSL ES 1.00 needs GL_OES_standard_derivatives.
DERIVATIVES = {"ddx": "dFdx", "ddy": "dFdy", "ddx_coarse": "dFdx", "ddx_fine": "dFdx", "ddy_coarse": "dFdy",
               "ddy_fine": "dFdy", "fwidth": "fwidth"}
# Integer-capable built-ins that GLSL before 1.30 / ES 3.00 has only for floats.
INT_CAPABLE = {"abs": "abs", "min": "min", "max": "max", "clamp": "clamp"}
# Everything else has a method `intrinsic_<name>` below (IntrinsicsMixin).
# Intrinsics with a matrix result that are not component-wise (or write out arguments): the others, GLSL having no
# matrix overload of them (`smoothstep(mat2, ...)`), run on each row (per_row).
NOT_PER_ROW = {"mul", "transpose", "modf", "frexp", "sincos"}

FLT_MAX = "3.4028235e38"

# Helper templates: {T} is the GLSL type, {B} its bool vector type, {Z} zero of T. Emitted once per type used.
HELPERS = {
    "fx_trunc": "{T} fx_trunc({T} x) {{ return sign(x) * floor(abs(x)); }}",
    # HLSL round: halves away from zero (GLSL round leaves halves to the implementation).
    "fx_round": "{T} fx_round({T} x) {{ return sign(x) * floor(abs(x) + 0.5); }}",
    # HLSL fmod: the result has the sign of x (GLSL mod follows y).
    "fx_fmod": "{T} fx_fmod({T} x, {T} y) {{ return x - y * {TRUNC}(x / y); }}",
    # D3D9 takes a zero y as +0: atan2(-0, -1) is pi (GLSL's atan may give -pi; `y + 0.0` is folded away).
    "fx_atan2": ("{T} fx_atan2({T} y, {T} x) {{ {T} z = step(abs(y), {T}(0.0));"
                 " return atan(y * (1.0 - z) + abs(y) * z, x); }}"),
    "fx_sinh": "{T} fx_sinh({T} x) {{ return (exp(x) - exp(-x)) * 0.5; }}",
    "fx_cosh": "{T} fx_cosh({T} x) {{ return (exp(x) + exp(-x)) * 0.5; }}",
    "fx_tanh": "{T} fx_tanh({T} x) {{ {T} e = exp(2.0 * x); return (e - 1.0) / (e + 1.0); }}",
    "fx_modf": "{T} fx_modf({T} x, out {T} ip) {{ ip = {TRUNC}(x); return x - ip; }}",
    # HLSL frexp: mantissa in [0.5, 1) with the sign of x, exponent as a float; 0 gives (0, 0).
    "fx_frexp": ("{T} fx_frexp({T} x, out {T} e) {{ {T} nz = step({T}(1e-38), abs(x));"
                 " e = (floor(log2(abs(x) + (1.0 - nz))) + 1.0) * nz; return x * exp2(-e); }}"),
    "fx_lit": ("vec4 fx_lit(float n_dot_l, float n_dot_h, float m) {{ return vec4(1.0, max(n_dot_l, 0.0),"
               " (n_dot_l < 0.0 || n_dot_h < 0.0) ? 0.0 : pow(n_dot_h, m), 1.0); }}"),
}

# Matrix helpers for targets without transpose() / determinant().
DET2 = "float fx_determinant(mat2 m) { return m[0][0] * m[1][1] - m[1][0] * m[0][1]; }"
DET3 = ("float fx_determinant(mat3 m) { return dot(m[0], cross(m[1], m[2])); }")
DET4 = ("float fx_determinant(mat4 m) {\n"
        "    return m[0][0] * dot(m[1].yzw, cross(m[2].yzw, m[3].yzw))"
        " - m[1][0] * dot(m[0].yzw, cross(m[2].yzw, m[3].yzw))\n"
        "         + m[2][0] * dot(m[0].yzw, cross(m[1].yzw, m[3].yzw))"
        " - m[3][0] * dot(m[0].yzw, cross(m[1].yzw, m[2].yzw));\n"
        "}")


def transpose_helper(n: int) -> str:
    comps = ", ".join(f"m[{c}][{r}]" for r in range(n) for c in range(n))
    return f"mat{n} fx_transpose(mat{n} m) {{ return mat{n}({comps}); }}"


# *Lod / *Grad on GLSL 1.10/1.20 (desktop): ARB_shader_texture_lod
LOD_REQUIRE = "#extension GL_ARB_shader_texture_lod : require"
LOD_ENABLE = "#extension GL_ARB_shader_texture_lod : enable"


class IntrinsicsMixin:
    """GlslStageWriter's intrinsic calls."""

    def use_helper(self, name: str, gt: str):
        trunc = "trunc" if self.target.modern else "fx_trunc"
        if trunc == "fx_trunc" and name in ("fx_fmod", "fx_modf"):
            self.use_helper("fx_trunc", gt)
        self.helper(f"{name}:{gt}", HELPERS[name].format(T=gt, TRUNC=trunc))

    def expr_IntrinsicCall(self, e: N.IntrinsicCall):
        name = e.name
        args = e.args
        if isinstance(e.type, NumericType) and e.type.is_matrix and name not in NOT_PER_ROW:
            return self.per_row(e), P_POST
        if name in RENAMED:
            return f"{RENAMED[name]}({', '.join(self.expr(a) for a in args)})", P_POST
        if name in DERIVATIVES:
            if self.stage != "pixel":
                raise error(G_STAGE, f"{name}() is only valid in a pixel shader", e.span)
            if self.target.es and self.target.version < 300:
                self.need_ext("#extension GL_OES_standard_derivatives : enable")
            call = f"{DERIVATIVES[name]}({', '.join(self.expr(a) for a in args)})"
            if name.startswith("ddy"):
                # D3D window y grows downward, GL's upward: the same screen-space difference has the other sign
                return f"-{call}", P_UNARY
            return call, P_POST
        if name in INT_CAPABLE:
            t = e.type
            if t.base in ("int", "uint") and not self.target.modern:
                ft = self.gtype(t.with_base("float"), e.span)
                inner = ", ".join(f"{ft}({self.expr(a)})" for a in args)
                return f"{self.gtype(t, e.span)}({INT_CAPABLE[name]}({inner}))", P_POST
            return f"{INT_CAPABLE[name]}({', '.join(self.expr(a) for a in args)})", P_POST
        if name in TEXTURE_FUNCS:
            return self.texture(e), P_POST
        m = getattr(self, "intrinsic_" + name, None)
        if m is None:
            raise self.unsupported(f"the intrinsic '{name}'", e.span)
        return m(e)

    def per_row(self, e: N.IntrinsicCall) -> str:
        """A component-wise intrinsic of matrices as the matrix of its calls on each row (GLSL column i = HLSL
        row i): GLSL's built-ins take floats and vectors only."""
        t = e.type
        if any(N.has_effects(a) for a in e.args):
            raise self.unsupported(f"{e.name}() of matrices with arguments that have side effects", e.span)
        row_t = NumericType(t.base, 0, t.cols) if t.cols > 1 else NumericType(t.base)
        rows = []
        for i in range(t.rows):
            k = N.Literal(INT, e.span, i)
            args = [N.Index(row_t, a.span, a, k) if isinstance(a.type, NumericType) and a.type.is_matrix else a
                    for a in e.args]
            rows.append(self.expr(N.IntrinsicCall(row_t, e.span, e.name, args)))
        return M.from_rows(rows, t.rows, t.cols) if self.emulated(t) else f"{self.gtype(t, e.span)}({', '.join(rows)})"

    def arg_text(self, e: N.IntrinsicCall, i: int, prec: int = 0) -> str:
        """Argument i of an intrinsic call as GLSL, parenthesized where it binds looser than `prec`."""
        return self.expr(e.args[i], prec)

    def intrinsic_saturate(self, e):
        return f"clamp({self.arg_text(e, 0)}, 0.0, 1.0)", P_POST

    def intrinsic_pow(self, e):  # D3D9's pow is abs(x) ** y; GLSL's pow of x < 0 is undefined (NaN in Mesa)
        base = self.arg_text(e, 0)
        return f"pow({f'abs({base})' if pow_base_needs_abs(e.args[0]) else base}, {self.arg_text(e, 1)})", P_POST

    def intrinsic_fmod(self, e):
        return self.modulo(e.args[0], e.args[1], e.type, e.span), P_POST

    def intrinsic_round(self, e):
        self.use_helper("fx_round", self.gtype(e.type, e.span))
        return f"fx_round({self.arg_text(e, 0)})", P_POST

    def intrinsic_trunc(self, e):
        return self.truncate(self.arg_text(e, 0), e.type), P_POST

    def intrinsic_rcp(self, e):
        return f"1.0 / {self.arg_text(e, 0, P_MUL + 1)}", P_MUL

    def intrinsic_mad(self, e):
        return (f"{self.arg_text(e, 0, P_MUL)} * {self.arg_text(e, 1, P_MUL + 1)} + "
                f"{self.arg_text(e, 2, P_ADD + 1)}", P_ADD)

    intrinsic_fma = intrinsic_mad

    def intrinsic_atan2(self, e):
        self.use_helper("fx_atan2", self.gtype(e.type, e.span))
        return f"fx_atan2({self.arg_text(e, 0)}, {self.arg_text(e, 1)})", P_POST

    def intrinsic_ldexp(self, e):
        return f"{self.arg_text(e, 0, P_MUL)} * exp2({self.arg_text(e, 1)})", P_MUL

    def intrinsic_log10(self, e):
        return f"log2({self.arg_text(e, 0)}) * 0.30102999566398120", P_MUL

    def _hyper(self, e, fn):
        if self.target.hyperbolic:
            return f"{fn}({self.arg_text(e, 0)})", P_POST
        self.use_helper("fx_" + fn, self.gtype(e.type, e.span))
        return f"fx_{fn}({self.arg_text(e, 0)})", P_POST

    def intrinsic_sinh(self, e):
        return self._hyper(e, "sinh")

    def intrinsic_cosh(self, e):
        return self._hyper(e, "cosh")

    def intrinsic_tanh(self, e):
        return self._hyper(e, "tanh")

    def intrinsic_isnan(self, e):
        t = e.args[0].type
        if self.target.modern:
            return f"isnan({self.arg_text(e, 0)})", P_POST
        x = self.arg_text(e, 0, P_POST)  # NaN is the only value unequal to itself
        return (f"!({x} == {x})", P_UNARY) if t.is_scalar else (f"notEqual({x}, {x})", P_POST)

    def intrinsic_isinf(self, e):
        t = e.args[0].type
        if self.target.modern:
            return f"isinf({self.arg_text(e, 0)})", P_POST
        x = self.arg_text(e, 0)
        if t.is_scalar:
            return f"abs({x}) > {FLT_MAX}", P_REL
        return f"greaterThan(abs({x}), {self.gtype(t, e.span)}({FLT_MAX}))", P_POST

    def intrinsic_isfinite(self, e):
        t = e.args[0].type
        x = self.arg_text(e, 0)  # NaN compares false, so |x| <= FLT_MAX is false for NaN and infinities
        if t.is_scalar:
            return f"abs({x}) <= {FLT_MAX}", P_REL
        return f"lessThanEqual(abs({x}), {self.gtype(t, e.span)}({FLT_MAX}))", P_POST

    def _as_bool(self, x: N.Expr) -> str:
        t = x.type
        if t.base == "bool":
            return self.expr(x)
        zero = "0.0" if t.is_float else "0"
        if t.is_scalar:
            return f"({self.expr(x, P_EQ)} != {zero})"
        if t.is_matrix:
            raise self.unsupported("all()/any() of a matrix", x.span)
        return f"notEqual({self.expr(x)}, {self.gtype(t, x.span)}({zero}))"

    def intrinsic_all(self, e):
        x = e.args[0]
        return (self._as_bool(x), P_POST) if x.type.is_scalar else (f"all({self._as_bool(x)})", P_POST)

    def intrinsic_any(self, e):
        x = e.args[0]
        return (self._as_bool(x), P_POST) if x.type.is_scalar else (f"any({self._as_bool(x)})", P_POST)

    def intrinsic_dot(self, e):
        t = e.args[0].type
        if t.base in ("int", "uint"):
            ft = self.gtype(t.with_base("float"), e.span)
            return (f"{self.gtype(e.type, e.span)}(dot({ft}({self.arg_text(e, 0)}), {ft}({self.arg_text(e, 1)})))",
                    P_POST)
        return f"dot({self.arg_text(e, 0)}, {self.arg_text(e, 1)})", P_POST

    def intrinsic_mul(self, e):
        a, b = e.args
        at, bt = a.type, b.type
        if at.is_scalar or bt.is_scalar:
            return f"{self.expr(a, P_MUL)} * {self.expr(b, P_MUL + 1)}", P_MUL
        if at.is_vector and bt.is_vector:
            return self.intrinsic_dot(e)
        if at.base not in ("float", "half", "double"):
            raise self.unsupported(f"mul() of '{at}' and '{bt}' (integer matrices)", e.span)
        if self.emulated(at) or self.emulated(bt) or (
                self.gen.columns and self.column_view(b if at.is_vector else a) is not None):
            return self.mul_non_square(a, b), P_POST
        # GLSL holds the transpose (module docstring), so the operands swap: v*M is M^T v, M*v is v M^T,
        # and (AB)^T = B^T A^T
        return f"{self.expr(b, P_MUL)} * {self.expr(a, P_MUL + 1)}", P_MUL

    def mul_non_square(self, a: N.Expr, b: N.Expr) -> str:
        """mul() with a non-square operand on 110/100es: a helper per shape; a uniform in the column form
        passes its columns (mul(v, M) is then one dot product per column, as a D3D9 vs_1_1 skinning shader)."""
        at, bt = a.type, b.type
        if at.is_vector or bt.is_vector:
            m, v = (b, a) if at.is_vector else (a, b)
            cols = self.column_view(m)
            helper = (M.mul_vector_matrix if at.is_vector else M.mul_matrix_vector)(m.type.rows, m.type.cols,
                                                                                  cols is not None)
            margs = cols if cols is not None else [self.expr(m)]
            args = [self.expr(v)] + margs if at.is_vector else margs + [self.expr(v)]
            return f"{self.use(helper)}({', '.join(args)})"
        return f"{self.use(M.mul_matrix_matrix(at.rows, at.cols, bt.cols))}({self.expr(a)}, {self.expr(b)})"

    def intrinsic_transpose(self, e):
        t = e.args[0].type
        if t.rows == t.cols == 1:  # a 1x1 matrix is a float (back/glsl/matrices.py): its own transpose
            return self.expr_passthrough(e.args[0])
        if self.target.transpose:
            return f"transpose({self.arg_text(e, 0)})", P_POST
        if self.emulated(t):
            cols = self.column_texts(e.args[0])
            if cols is not None:  # the columns are the rows of the transpose
                return M.from_rows(cols, t.cols, t.rows), P_POST
            return f"{self.use(M.transpose(t.rows, t.cols))}({self.arg_text(e, 0)})", P_POST
        if t.rows != t.cols:
            raise self.unsupported(f"transpose of '{t}'", e.span)
        self.helper(f"fx_transpose:{t.rows}", transpose_helper(t.rows))
        return f"fx_transpose({self.arg_text(e, 0)})", P_POST

    def intrinsic_determinant(self, e):
        t = e.args[0].type
        if t.rows == t.cols == 1:  # a 1x1 matrix is a float: its own determinant
            return self.expr_passthrough(e.args[0])
        if self.target.determinant:
            return f"determinant({self.arg_text(e, 0)})", P_POST
        self.helper(f"fx_determinant:{t.rows}", {2: DET2, 3: DET3, 4: DET4}[t.rows])
        return f"fx_determinant({self.arg_text(e, 0)})", P_POST

    def intrinsic_lit(self, e):
        self.helper("fx_lit", HELPERS["fx_lit"].format())
        return f"fx_lit({', '.join(self.expr(a) for a in e.args)})", P_POST

    def intrinsic_dst(self, e):
        a, b = self.arg_text(e, 0, P_POST), self.arg_text(e, 1, P_POST)
        return f"vec4(1.0, {a}.y * {b}.y, {a}.z, {b}.w)", P_POST

    def intrinsic_sincos(self, e):
        x = self.arg_text(e, 0)
        return (f"{self.arg_text(e, 1, P_ASSIGN + 1)} = sin({x}), {self.arg_text(e, 2, P_ASSIGN + 1)} = cos({x})",
                P_COMMA)

    def intrinsic_modf(self, e):
        if self.target.modern:
            return f"modf({self.arg_text(e, 0)}, {self.arg_text(e, 1)})", P_POST
        self.use_helper("fx_modf", self.gtype(e.type, e.span))
        return f"fx_modf({self.arg_text(e, 0)}, {self.arg_text(e, 1)})", P_POST

    def intrinsic_frexp(self, e):
        self.use_helper("fx_frexp", self.gtype(e.type, e.span))
        return f"fx_frexp({self.arg_text(e, 0)}, {self.arg_text(e, 1)})", P_POST

    def intrinsic_D3DCOLORtoUBYTE4(self, e):
        # D3D9 colours are BGRA in memory: swap to RGBA and scale as fxc does (255.001953 survives truncation).
        return self.truncate(f"{self.arg_text(e, 0, P_POST)}.zyxw * 255.001953", e.type), P_POST

    def intrinsic_clip(self, e):
        raise error(G_STAGE, "clip() must be used as a statement", e.span)

    def intrinsic_sign(self, e):
        t = e.args[0].type
        x = self.arg_text(e, 0)
        if t.base in ("int", "uint") and not self.target.modern:
            x = f"{self.gtype(t.with_base('float'), e.span)}({x})"
        elif t.base == "bool":
            x = f"{self.gtype(t.with_base('float'), e.span)}({x})"
        return f"{self.gtype(e.type, e.span)}(sign({x}))", P_POST

    def _bits(self, e, target_base):
        t = e.args[0].type
        if t.base == target_base or (t.base in ("half", "double") and target_base == "float"):
            return self.arg_text(e, 0), P_POST
        if not self.target.modern:
            raise self.unsupported(f"the intrinsic '{e.name}'", e.span)
        if target_base == "float":
            if t.base not in ("int", "uint"):
                return f"{self.gtype(e.type, e.span)}({self.arg_text(e, 0)})", P_POST
            fn = "uintBitsToFloat" if t.base == "uint" else "intBitsToFloat"
            return f"{fn}({self.itype(t)}({self.arg_text(e, 0)}))", P_POST
        if t.is_float:
            fn = "floatBitsToInt" if target_base == "int" else "floatBitsToUint"
            return f"{self.gtype(e.type, e.span)}({fn}({self.arg_text(e, 0)}))", P_POST
        # int <-> uint: the same bits, read as the other type
        return f"{self.gtype(e.type, e.span)}({self.itype(e.type)}({self.itype(t)}({self.arg_text(e, 0)})))", P_POST

    def intrinsic_asfloat(self, e):
        return self._bits(e, "float")

    def intrinsic_asint(self, e):
        return self._bits(e, "int")

    def intrinsic_asuint(self, e):
        return self._bits(e, "uint")

    def intrinsic_noise(self, e):
        raise self.unsupported("the intrinsic 'noise' (GLSL noise() returns 0 on every driver)", e.span)

    # ------------------------------------------------------------------ textures
    def texture(self, e: N.IntrinsicCall) -> str:
        name = e.name
        dim, _, _ = TEXTURE_FUNCS[name]
        kind = name[3 + len(dim):] if name.startswith("tex" + dim) else ""
        s = e.args[0]
        st = s.type
        if isinstance(st, SamplerType) and st.kind != "sampler":
            dim = st.dim
        if isinstance(s, N.Index) and isinstance(s.base, N.VarRef) and id(s.base.var) in self.gen.units \
                and id(s.base.var) not in self.gen.split_samplers \
                and self.sampler_type(s.base.var) != self.gtype(SamplerType("sampler" + dim), e.span):
            raise self.unsupported(f"{name} of an element of the sampler array '{s.base.var.name}', declared "
                                   f"{self.sampler_type(s.base.var)} in GLSL by its other lookups (a non-constant "
                                   "index)", e.span)
        sampler = self.expr(s)
        coord = e.args[1]
        c = self.expr(coord, P_POST)
        n = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3}[dim]
        if len(e.args) == 4 and kind == "":
            kind = "grad"
        if dim == "1D" and not self.target.texture_1d:
            self.note("GLSL ES has no 1D textures: bind each 1D texture as an N x 1 2D texture (v = 0.5)")
            if kind == "grad":
                raise self.unsupported(f"{name}: 1D texture gradients", e.span)
            dim, n = "2D", 2
            if kind in ("", "bias", "lod"):
                x = c if coord.type.size == 1 else f"{c}.x"
                rest = f"{c}.w" if kind else ""
                c = f"vec4({x}, 0.5, 0.0, {rest})" if kind else f"vec2({x}, 0.5)"
                coord = N.Literal(NumericType("float", 0, 4 if kind else 2), coord.span, 0)
            else:  # proj: (x / w, 0.5)
                c = f"vec4({c}.x, 0.5 * {c}.w, 0.0, {c}.w)"
        if dim == "3D" and not self.target.texture_3d:
            raise self.unsupported(f"{name}: 3D textures", e.span)
        swz = "xyzw"[:n]
        xy = c if coord.type.size == n else f"{c}.{swz}"
        frag = self.stage == "pixel"
        if kind == "bias" and not frag:
            raise error(G_STAGE, f"{name}() is only valid in a pixel shader", e.span)
        if kind == "" and not frag:
            self.note(f"{name}() in a vertex shader samples mip level 0 in GLSL")
        if self.target.modern:
            if kind == "":
                return f"texture({sampler}, {xy})"
            if kind == "lod":
                return f"textureLod({sampler}, {c}.{swz}, {c}.w)"
            if kind == "bias":
                return f"texture({sampler}, {c}.{swz}, {c}.w)"
            if kind == "proj":
                return f"texture({sampler}, {c}.xyz)" if dim == "CUBE" else f"textureProj({sampler}, {c})"
            return f"textureGrad({sampler}, {xy}, {self.arg_text(e, 2)}, {self.arg_text(e, 3)})"
        fn = {"1D": "texture1D", "2D": "texture2D", "3D": "texture3D", "CUBE": "textureCube"}[dim]
        if kind == "":
            return f"{fn}({sampler}, {xy})"
        if kind == "bias":
            return f"{fn}({sampler}, {c}.{swz}, {c}.w)"
        if kind == "proj":
            return f"{fn}({sampler}, {c}.xyz)" if dim == "CUBE" else f"{fn}Proj({sampler}, {c})"
        if frag:  # lod and grad in a fragment shader need ARB_shader_texture_lod (desktop only)
            if self.target.es:
                raise self.unsupported(f"{name}() in a fragment shader (needs GL_EXT_shader_texture_lod)", e.span)
            self.need_ext(LOD_REQUIRE)
            if kind == "lod":
                return f"{fn}Lod({sampler}, {c}.{swz}, {c}.w)"
            return f"{fn}GradARB({sampler}, {xy}, {self.arg_text(e, 2)}, {self.arg_text(e, 3)})"
        if kind == "lod":
            if not self.target.es and LOD_REQUIRE not in self.extensions:
                # GLSL 1.10/1.20 list *Lod for vertex shaders, but glslang wants the extension named; `enable`
                # keeps drivers that build it in from failing
                self.need_ext(LOD_ENABLE)
            return f"{fn}Lod({sampler}, {c}.{swz}, {c}.w)"
        if not self.target.es:  # *GradARB is the extension's own, in vertex shaders as in fragment shaders
            self.extensions = [x for x in self.extensions if x != LOD_ENABLE]
            self.need_ext(LOD_REQUIRE)
            return f"{fn}GradARB({sampler}, {xy}, {self.arg_text(e, 2)}, {self.arg_text(e, 3)})"
        raise self.unsupported(f"{name}() in a vertex shader (GL_EXT_shader_texture_lod is for fragment shaders)",
                               e.span)
