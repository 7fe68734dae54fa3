"""Intrinsics in generated NumPy code: the NumPy or runtime spellings, and a method for each of the rest.

The tables map HLSL SM 2/3 names to a spelling whose arguments pass through unchanged; IntrinsicWriter has an
`intrinsic_<name>` method for every other intrinsic (mul, out parameters, clip, reinterpretation) and the
texture lookups.
"""
from __future__ import annotations

from ...diagnostics import error
from ...ir.intrinsics import TEXTURE_FUNCS, pow_base_needs_abs
from ...codes import E_UNSUPPORTED
from .decls import rank
from .exprs import paren

# Same meaning, NumPy/runtime spelling (`_rt` is fxtool.back.numpy.runtime). Arguments pass through unchanged.
# min/max are np.fmin/np.fmax: a NaN operand yields the other operand (D3D10+ IEEE 754-2008 rules).
RENAMED = {
    "sin": "np.sin", "cos": "np.cos", "tan": "np.tan", "asin": "np.arcsin", "acos": "np.arccos", "atan": "np.arctan",
    "sinh": "np.sinh", "cosh": "np.cosh", "tanh": "np.tanh", "exp": "np.exp", "exp2": "np.exp2", "log": "np.log",
    "log2": "np.log2", "log10": "np.log10", "sqrt": "np.sqrt", "floor": "np.floor", "ceil": "np.ceil",
    "trunc": "np.trunc", "abs": "np.abs", "isnan": "np.isnan", "isinf": "np.isinf", "isfinite": "np.isfinite",
    "rsqrt": "_rt.rsqrt", "rcp": "_rt.rcp", "frac": "_rt.frac", "round": "_rt.round_", "saturate": "_rt.saturate",
    "degrees": "_rt.degrees", "radians": "_rt.radians", "sign": "_rt.sign",
    "transpose": "_rt.transpose", "determinant": "_rt.determinant",
    "length": "_rt.length", "normalize": "_rt.normalize", "D3DCOLORtoUBYTE4": "_rt.d3dcolor_to_ubyte4",
    "atan2": "_rt.atan2", "fmod": "_rt.fmod", "step": "_rt.step", "ldexp": "_rt.ldexp",
    "min": "np.fmin", "max": "np.fmax", "dot": "_rt.dot", "distance": "_rt.distance", "cross": "_rt.cross",
    "reflect": "_rt.reflect", "dst": "_rt.dst",
    "lerp": "_rt.lerp", "smoothstep": "_rt.smoothstep", "clamp": "_rt.clamp", "refract": "_rt.refract",
    "faceforward": "_rt.faceforward", "lit": "_rt.lit",
}
# Intrinsics on vectors (the component axis), with how many leading arguments are vectors: HLSL takes scalars
# there too, which run as 1-component vectors (or, where the parameter is a float4, as the splat the model holds).
VECTOR_ARGS = {"dot": 2, "length": 1, "distance": 2, "normalize": 1, "reflect": 2, "refract": 2, "faceforward": 3,
               "cross": 2, "dst": 2, "D3DCOLORtoUBYTE4": 1}
# Screen-space derivatives: differences inside 2x2 pixel quads (runtime.ddx), 0 when the batch is not quads.
DERIVATIVES = {"ddx": "_rt.ddx", "ddx_coarse": "_rt.ddx", "ddx_fine": "_rt.ddx_fine", "ddy": "_rt.ddy",
               "ddy_coarse": "_rt.ddy", "ddy_fine": "_rt.ddy_fine", "fwidth": "_rt.fwidth"}
# Texture lookups (ir.intrinsics.TEXTURE_FUNCS) go to IntrinsicWriter.texture; everything else has a method
# `intrinsic_<name>` below.


class IntrinsicWriter:
    """The function writer's intrinsic calls (a mixin of program.NumpyFunctionWriter; `intrinsic_<name>`)."""

    def expr_IntrinsicCall(self, e):
        name = e.name
        if name in RENAMED:
            k = VECTOR_ARGS.get(name, 0)
            # vector arguments whole: as an operand a splat stays a scalar, which dot() would read as a vector
            args = [self.expr(x) if i < k else self.operand(x) for i, x in enumerate(e.args)]
            if k and all(rank(x.type) == 0 for x in e.args[:k]):  # scalars as 1-component vectors
                args = [f"_rt.as_vector({x})" if i < k else x for i, x in enumerate(args)]
                if rank(e.type) == 0 and name not in ("dot", "length", "distance"):
                    return self.nan_checked(f"{RENAMED[name]}({', '.join(args)})[0]", e)
            return self.nan_checked(f"{RENAMED[name]}({', '.join(args)})", e)
        if name in DERIVATIVES:
            a = e.args[0]
            if not self.varying(a):
                return f"np.zeros_like({self.operand(a)})"  # a uniform value does not change across pixels
            return self.nan_checked(f"{DERIVATIVES[name]}({self.operand(a)}, _st)", e)
        if name in TEXTURE_FUNCS:
            return self.texture(e)
        m = getattr(self, "intrinsic_" + name, None)
        if m is None:
            raise error(E_UNSUPPORTED, f"intrinsic '{name}' is not supported by the NumPy backend", e.span)
        return m(e)

    def _reinterpret(self, e):
        """asfloat/asint/asuint: the runtime needs the argument's base (ints are held as whole-number floats)."""
        return f"_rt.{e.name}({self.operand(e.args[0])}, {e.args[0].type.base!r})"

    intrinsic_asfloat = intrinsic_asint = intrinsic_asuint = _reinterpret

    def intrinsic_pow(self, e):  # D3D9's pow instruction is abs(x) ** y (np.power of x < 0 is signed or NaN)
        base = self.operand(e.args[0])
        if pow_base_needs_abs(e.args[0]):
            base = f"np.abs({base})"
        return self.nan_checked(f"np.power({base}, {self.operand(e.args[1])})", e)

    def intrinsic_noise(self, e):
        raise error(E_UNSUPPORTED, "'noise' is not supported by the NumPy backend "
                                   "(it has no defined result outside texture-shader profiles)", e.span)

    def intrinsic_clip(self, e):
        a = e.args
        x = self.expr(a[0])
        m = f"_rt.clip_mask({x}, {rank(a[0].type)})"
        self.emit(f"_st.discard({m if self.mask is None else f'{self.mask} & {m}'})")
        return "None"

    def intrinsic_sincos(self, e):
        a = e.args
        x = self.expr(a[0])
        self.store(a[1], f"np.sin({x})", self.mask)
        self.store(a[2], f"np.cos({x})", self.mask)
        return "None"

    def _with_out(self, e, fn):
        """An intrinsic with an out parameter: the runtime returns (result, out value)."""
        a = e.args
        x = self.expr(a[0])
        r = self.new_tmp("_r")
        self.emit(f"{r} = {fn}({x})")
        self.store(a[1], f"{r}[1]", self.mask)
        return f"{r}[0]"

    def intrinsic_modf(self, e):
        return self._with_out(e, "_rt.modf")

    def intrinsic_frexp(self, e):
        return self._with_out(e, "_rt.frexp")

    def intrinsic_all(self, e):
        return f"_rt.all_({self.expr(e.args[0])}, {rank(e.args[0].type)})"

    def intrinsic_any(self, e):
        return f"_rt.any_({self.expr(e.args[0])}, {rank(e.args[0].type)})"

    def intrinsic_mad(self, e):
        x, y, z = (paren(self.operand(a)) for a in e.args)
        return self.nan_checked(f"{x} * {y} + {z}", e)

    intrinsic_fma = intrinsic_mad

    def intrinsic_mul(self, e):
        return self.nan_checked(self.mul(e), e)

    def mul(self, e):
        x, y = e.args
        a, b = self.expr(x), self.expr(y)
        tx, ty = x.type, y.type
        if tx.is_scalar or ty.is_scalar:
            return f"{paren(a)} * {paren(b)}"
        if tx.is_vector and ty.is_vector:
            return f"_rt.dot({a}, {b})"
        if tx.is_vector:
            return f"_rt.mul_vm({a}, {b})"
        if ty.is_vector:
            return f"_rt.mul_mv({a}, {b})"
        return f"_rt.mul_mm({a}, {b})"

    def texture(self, e):
        name = e.name
        s = self.expr(e.args[0])
        c = self.expr(e.args[1])
        ct = e.args[1].type
        dim = next(d for d in ("1D", "2D", "3D", "CUBE") if name[3:].startswith(d))
        k = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3}[dim]
        # the lookups that choose a mip level (runtime.sampling): the level in w, or from derivatives
        if name.endswith("lod"):
            return f"_rt.tex_lod({s}, {c}, _dt)"
        if len(e.args) == 4:  # tex2Dgrad(s, t, ddx, ddy), and tex2D's form of it
            return f"_rt.tex_grad({s}, {c}, {self.expr(e.args[2])}, {self.expr(e.args[3])}, _dt)"
        if name.endswith("bias"):
            t = self.new_tmp()
            self.emit(f"{t} = {c}")
            return f"_rt.tex_bias({s}, {t}, _rt.ddx({t}, _st), _rt.ddy({t}, _st), _dt)"
        if name.endswith("proj"):
            c = f"{paren(c)}[:{k}] / {paren(c)}[3:4]" if k > 1 else f"{paren(c)}[0] / {paren(c)}[3]"
        elif ct.size > k:
            c = f"{paren(c)}[:{k}]" if k > 1 else f"{paren(c)}[0]"
        return f"_rt.tex({s}, {c}, _dt)"

