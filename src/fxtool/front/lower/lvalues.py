"""Lowering of assignment targets: l-value checks, casts written through to what they cast, spread assignments."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import nodes as N
from ...ir.types import NumericType, SamplerType, TextureType, Type, vector
from ...codes import E_LVALUE, E_TYPE, W_UNIFORM_WRITTEN
from .util import same_type, uniform_vector_index


class LvalueLowering:
    """What an assignment, an increment or an out argument writes: casts as targets (`(int4)v = x`), the
    components a flattening cast spreads over, and the l-value rules."""

    def cast_target(self, e: N.Expr) -> N.Expr:
        """A cast used as an l-value writes through to what it casts: `(float3)v4 = x` is `v4.xyz = x`,
        `(float)i = x` writes `i`, `((int4)v).xy = x` writes `v.xy`; casts inside casts are stripped too (a cast
        that spreads over components comes back with its operand stripped, for cast_parts). The value goes
        through the type written (fxc: `(int4)v = x` truncates x), which write_through does."""
        if isinstance(e, N.Swizzle) and isinstance(e.base, N.Convert) and e.base.explicit:
            base = self.cast_target(e.base)
            if isinstance(base.type, NumericType) and not base.type.is_matrix \
                    and base.type.components == e.base.type.components:
                return N.Swizzle(vector(base.type.base, len(e.indices)), e.span, base, e.indices, e.text)
            return e
        if not (isinstance(e, N.Convert) and e.explicit):
            return e
        inner, t = self.cast_target(e.expr), e.type
        if e.kind == "base" and isinstance(inner, N.Convert):  # a spreading cast: its components take t's base
            return N.Convert(t, e.span, inner.expr, inner.kind, True)
        if e.kind == "base" or (isinstance(t, NumericType) and same_type(t, inner.type)):
            return inner
        if e.kind == "truncate" and isinstance(inner.type, NumericType) and inner.type.is_vector:
            n = t.size
            return N.Swizzle(vector(inner.type.base, n), e.span, inner, tuple(range(n)), "xyzw"[:n])
        return N.Convert(t, e.span, inner, e.kind, True)

    def write_through(self, value: N.Expr, written: Type, target: N.Expr) -> N.Expr:
        """The value of `(T)x = value` as x takes it: through T's base type first where the cast changed it."""
        if isinstance(written, NumericType) and isinstance(target.type, NumericType) \
                and isinstance(value.type, NumericType) and written.base != target.type.base:
            value = self.convert(value, written, explicit=True)
        return self.convert(value, target.type)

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
            if e.kind == "splat":  # `(int3)x = v`: x takes each component in turn, the last one stays (fxc)
                return [e.expr] * to.components
            if e.kind == "truncate" and frm.is_matrix and to.is_matrix:
                base = e.expr  # the upper-left of an upper-left (`(float2x2)(float2x3)m`) is m's upper-left
                while isinstance(base, N.Convert) and base.explicit and base.kind == "truncate" \
                        and isinstance(base.expr.type, NumericType) and base.expr.type.is_matrix:
                    base = base.expr
                return [N.MatrixSwizzle(NumericType(base.type.base), e.span, base, ((r, c),), f"_m{r}{c}")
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
            if isinstance(root, (N.Swizzle, N.MatrixSwizzle)):
                picked = root.indices if isinstance(root, N.Swizzle) else root.elements
                if len(set(picked)) != len(picked):
                    self.error(E_LVALUE, f"swizzle '.{root.text}' repeats a component and cannot be assigned",
                               root.span)
                    return False
                root = root.base
            elif isinstance(root, N.Index) and uniform_vector_index(root):
                self.error(E_LVALUE, "a vector component chosen by a uniform index cannot be assigned (fxc before "
                           "SM 6: not natively addressable; index with a constant or a loop counter)", root.span)
                return False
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
                    self.warn(W_UNIFORM_WRITTEN,
                              f"'{v.name}' is a uniform (a non-static global) written by a function: each shader "
                              "invocation writes its own copy, as the D3DX9 effect compiler does (declare it static "
                              "to say so)", e.span)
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
