"""Lowering of calls and conversions: which function a call names, user overloads (copy-in/copy-out), conversions."""
from __future__ import annotations

from ...diagnostics import Span
from ...ir import intrinsics
from ...ir import nodes as N
from ...ir.types import (ERROR, INT, UINT, ArrayType, NumericType, SamplerType, StructType, TextureType, Type,
                         leaf_types)
from ...proc.constfold import const_value, convert_value
from ...codes import E_ARGS, E_NEGATIVE_UINT, E_NO_FUNCTION, E_NO_OVERLOAD, E_TYPE, W_TRUNCATION
from .util import is_aggregate, is_void, leaves_match, same_type


TEXTURE_METHODS = {"Sample": 2, "SampleGrad": 4, "SampleLevel": 3, "SampleBias": 3}  # method: arguments


class CallLowering:
    """Calls, overload resolution and conversions (implicit, explicit, and what each costs an overload)."""

    def expr_call(self, t):
        """`name(args)`: a user function (overloads), an intrinsic (intrinsics.py), or an error."""
        name_tok = t.children[0]
        name = str(name_tok)
        sp = self.span(t)
        args = [self.expr(a) for a in t.children[1].children if a is not None]
        if any(a.type is ERROR for a in args):
            return self.bad(sp, *args)
        if name in self.functions and not (intrinsics.is_intrinsic(name)
                                           and all(self.match_cost(f, args) is None for f in self.functions[name])):
            return self.user_call(name, args, sp, name_tok)  # a user `max` hides the intrinsic where it applies
        if intrinsics.is_intrinsic(name):
            return self.call_intrinsic(name, args, sp)
        var = self.lookup(name)
        if var is not None:
            self.error(E_TYPE, f"'{name}' is a variable, not a function", self.span(name_tok))
        else:
            self.error(E_NO_FUNCTION, f"undeclared function '{name}'", self.span(name_tok))
        return self.bad(sp, *args)

    def expr_method_call(self, t):
        """`texture.Sample(sampler, uv)`, `.SampleGrad(s, uv, dx, dy)`, `.SampleLevel(s, uv, lod)`,
        `.SampleBias(s, uv, bias)`: SM 4 syntax fxc compiles for SM 2/3 as a lookup through a combined sampler,
        one per (texture, sampler) pair (combined_sampler)."""
        base = self.expr(t.children[0])
        method = str(t.children[1])
        sp = self.span(t)
        args = [self.expr(a) for a in t.children[2].children if a is not None]
        if base.type is ERROR or any(a.type is ERROR for a in args):
            return self.bad(sp, base, *args)
        texture_at = _element(base, TextureType)  # `texB[1].Sample(...)`: an element of a texture array
        if method not in TEXTURE_METHODS or texture_at is None and not (isinstance(base, N.VarRef)
                                                                        and isinstance(base.type, TextureType)):
            self.error(E_NO_FUNCTION, f"no method '{method}' on a value of type '{base.type}'", sp)
            return self.bad(sp, base, *args)
        if texture_at is not None:
            base = texture_at[0]
        texture = base.var
        if "static" in texture.storage and isinstance(texture.init, N.VarRef) \
                and isinstance(texture.init.type, TextureType):  # `static Texture2D t = real;`: real's
            texture = texture.init.var
        if not texture.is_uniform or texture.kind != "global":
            self.error(E_TYPE, f"'{base.var.name}.{method}': a texture sampled in SM 2/3 must be a uniform global "
                       "(fxc binds it to a sampler register)", sp)
            return self.bad(sp, base, *args)
        want = TEXTURE_METHODS[method]
        sampler_at = _element(args[0], SamplerType) if args else None  # `sam[0]`: an element of a sampler array
        if len(args) != want or not (sampler_at is not None or isinstance(args[0], N.VarRef)
                                     and isinstance(args[0].type, SamplerType)):
            self.error(E_ARGS, f"'{method}' takes a sampler and {want - 1} more argument{'s' * (want > 2)}", sp)
            return self.bad(sp, base, *args)
        kind = (texture_at[0].type.elem if texture_at else base.type).kind.lower()
        dim = next((d for d in ("1D", "3D", "CUBE") if kind.endswith(d.lower())), "2D")
        sampler_var, element = (sampler_at[0].var, sampler_at[1]) if sampler_at else (args[0].var, None)
        pair = self.combined_sampler(texture, sampler_var, dim, element)
        sampler = N.VarRef(pair.type, sp, pair)
        if texture_at is not None:  # a texture array's pairs are an array of samplers, one per texture
            sampler = N.Index(SamplerType("sampler" + dim), sp, sampler, N.Literal(INT, sp, texture_at[1]))
        coords = args[1:]
        if method in ("SampleLevel", "SampleBias"):  # tex2Dlod/tex2Dbias read the level from .w
            if dim in ("1D", "2D"):
                uv = self.convert(coords[0], NumericType("float", 0, int(dim[0])))
                parts = [uv] + [N.Literal(NumericType("float"), sp, 0.0)] * (3 - int(dim[0]))
            else:
                parts = [self.convert(coords[0], NumericType("float", 0, 3))]
            level = self.convert(coords[1], NumericType("float"))
            coords = [N.Construct(NumericType("float", 0, 4), sp, parts + [level])]
            name = "tex" + dim + ("lod" if method == "SampleLevel" else "bias")
        else:
            name = "tex" + dim + ("grad" if method == "SampleGrad" else "")
        return self.call_intrinsic(name, [sampler] + coords, sp)

    def combined_sampler(self, texture: N.Variable, sampler: N.Variable, dim: str,
                         element: int | None = None) -> N.Variable:
        """The sampler global that pairs `texture` with `sampler`'s states (and register), made at the first
        lookup through the pair, after `sampler` in the globals; fxc gives such pairs the first registers. Of
        an `element` of a sampler array, its own pair (no register: the array's is the elements'); of a
        texture array, an array of pairs."""
        at = "" if element is None else f"_{element}"
        name = f"fx_{sampler.name}{at}_{texture.name}"  # fx_: the front end's own names (fx_tmpN)
        for g in self.effect.globals:
            if g.name == name:
                return g
        t = SamplerType("sampler" + dim)
        if isinstance(texture.type, ArrayType):
            t = ArrayType(t, texture.type.size)
        registers, register = (list(sampler.registers), sampler.register) if element is None else ([], None)
        var = N.Variable(name, t, "global", sampler.span, sampler.storage, registers=registers, register=register,
                         states=list(sampler.states), texture=texture, synthetic=True)
        at = self.effect.globals.index(sampler) + 1 if sampler in self.effect.globals else len(self.effect.globals)
        self.effect.globals.insert(at, var)
        return var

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
                written, a = a.type, self.cast_target(a)
                parts = self.cast_parts(a) if self.func is not None else None
                if parts is None and not (same_type(a.type, p.type) and same_type(a.type, written)) \
                        and self.func is not None:
                    # fxc converts an out argument: the callee writes a temporary of the parameter's type,
                    # converted into the argument when it returns (and, for inout, from it before)
                    self.check_lvalue(a)
                    tmp = self.temp(p.type, None, a.span)
                    self.pending.append(tmp)
                    if p.direction == "inout":
                        before.append(N.Assign(p.type, a.span, "=", N.VarRef(p.type, a.span, tmp),
                                               self.convert(a, p.type)))
                    after.append(N.Assign(a.type, a.span, "=", a,
                                          self.write_through(N.VarRef(p.type, a.span, tmp), written, a)))
                    conv.append(N.VarRef(p.type, a.span, tmp))
                    continue
                if parts is None:
                    self.check_lvalue(a)
                    conv.append(a)
                    continue
                # `f((float4)s)`: the callee writes a temporary, copied into s's components when it returns
                if not all(self.check_lvalue(x) for x in parts):
                    return self.bad(sp, *args)
                tmp = self.temp(p.type, None, a.span)
                self.pending.append(tmp)
                if p.direction == "inout":
                    before.append(N.Assign(p.type, a.span, "=", N.VarRef(p.type, a.span, tmp), self.convert(a, p.type)))
                written = self.convert(N.VarRef(p.type, a.span, tmp), a.type)  # through the cast's type
                after += [N.Assign(x.type, a.span, "=", x, self.convert(c, x.type))
                          for x, c in zip(parts, self.components(written))]
                conv.append(N.VarRef(p.type, a.span, tmp))
            else:
                conv.append(self.convert(a, p.type))
        # default parameter values fill the rest
        for p in best.params[len(args):]:
            conv.append(p.init)
        call = N.Call(best.return_type, sp, best, conv)
        if not before and not after:
            return call
        steps = before + [call] + after
        if not is_void(best.return_type):
            result = self.temp(best.return_type, None, sp)
            self.pending.append(result)
            steps[len(before)] = N.Assign(result.type, sp, "=", N.VarRef(result.type, sp, result), call)
            steps.append(N.VarRef(result.type, sp, result))
        out = steps[0]
        for x in steps[1:]:
            out = N.Binary(x.type, sp, ",", out, x)
        return out

    def match_cost(self, f: N.Function, args) -> int | None:
        """What calling `f` with `args` costs in conversions (lowest wins), or None where it does not apply."""
        params = f.params
        required = sum(1 for p in params if p.init is None)
        if not (required <= len(args) <= len(params)):
            return None
        cost = 0
        for a, p in zip(args, params):
            c = conversion_cost(a.type, p.type) if p.direction != "out" else 0
            if c == 1 and isinstance(a, N.Literal) and a.type == INT and p.type == UINT:
                c = 0  # fxc: whether an unsuffixed integer literal is int or uint is open (`f(int)`/`f(uint)`)
            if p.direction != "in":  # written back: the parameter converts to the argument's base, same shape
                back = conversion_cost(p.type, a.type)
                c = None if c is None or back is None or back > 2 else max(c, back)
            if c is None:
                return None
            cost += c
        return cost

    def convert(self, e: N.Expr, to: Type, explicit: bool = False, span: Span | None = None,
                quiet_truncate: bool = False) -> N.Expr:
        """`e` as a `to`, through explicit Convert (or InitList) nodes; an error where HLSL cannot convert."""
        frm = e.type
        sp = span or e.span
        if frm is ERROR or to is ERROR or same_type(frm, to):
            return e
        if isinstance(frm, NumericType) and isinstance(to, NumericType):
            cur = e
            if frm.is_scalar and not to.is_scalar and frm.base != to.base:
                # change the base on the scalar first (folds literals), then splat
                cur = self.convert(e, NumericType(to.base), explicit, span)
                frm = cur.type
            if (frm.rows, frm.cols) != (to.rows, to.cols):
                shape_kind = _shape_conversion(frm, to, explicit)
                via = _vector_like_via(frm, to)
                if shape_kind is None and via is not None:  # through the vector of the other's component count
                    return self.convert(self.convert(e, via, explicit, span, quiet_truncate), to, explicit, span,
                                        quiet_truncate)
                if shape_kind is None:
                    self.error(E_TYPE, f"cannot convert '{frm}' to '{to}'", sp)
                    return self.bad(sp)
                if shape_kind == "truncate" and not explicit and not quiet_truncate:
                    self.warn(W_TRUNCATION, f"implicit truncation of '{frm}' to '{to}'", sp)
                cur = N.Convert(NumericType(frm.base, to.rows, to.cols), sp, cur, shape_kind, explicit)
            if cur.type.base != to.base:
                if to.base == "uint" and cur.type.base == "int" and not explicit and self.func is not None and any(
                        isinstance(n, N.Literal) and n.type.base == "int" and isinstance(n.value, int)
                        and n.value > 0x7FFFFFFF for n in N.walk(cur)):
                    self.func.legacy_refusals.append((E_NEGATIVE_UINT, "an unsuffixed integer literal above "
                                                      "2147483647 is a negative int, and SM 1-3 uint values must "
                                                      "be positive (write it with a 'u')", sp))
                if isinstance(cur, N.Literal) and not explicit:
                    value = convert_value(const_value(cur), cur.type.base, to.base)  # an int literal: 32 bits
                    folded = N.Literal(to, sp, value)
                    # None: an infinite float to int, left to run time; a uint beyond the int range stays a
                    # conversion (a literal of it would read as 32 bits again)
                    if value is not None and const_value(folded) == value:
                        return folded
                cur = N.Convert(to, sp, cur, "base", explicit)
            return cur
        if isinstance(frm, SamplerType) and isinstance(to, SamplerType) and "sampler" in (frm.kind, to.kind):
            return e
        if isinstance(to, StructType) and explicit and isinstance(frm, NumericType) and frm.is_scalar:
            return N.Convert(to, sp, e, "cast", True)
        if not explicit and componentwise_equal(frm, to):
            # fxc converts implicitly between aggregates whose flattened components have the same types
            return N.InitList(to, sp, [self.convert(c, lt) for c, lt in zip(self.components(e), leaf_types(to))])
        if explicit and (is_aggregate(frm) or is_aggregate(to)) and leaves_match(frm, to, same_base=False):
            # fxc flattens both sides and copies component by component; a smaller target truncates
            flat = self.components(e)
            leaves = list(leaf_types(to))
            if len(flat) >= len(leaves):
                return N.InitList(to, sp, [self.convert(c, lt) for c, lt in zip(flat, leaves)])
        self.error(E_TYPE, f"cannot convert '{frm}' to '{to}'", sp)
        return self.bad(sp)


def conversion_cost(frm: Type, to: Type) -> int | None:
    """An implicit conversion's cost in overload resolution: 0 none, 1 a base change that keeps float or non-float
    (or a sampler), 2 one between them or to or from bool, 3 a splat, 4 a truncation; None where there is none."""
    if same_type(frm, to):
        return 0
    if isinstance(frm, NumericType) and isinstance(to, NumericType):
        same_count = frm.is_matrix != to.is_matrix and not frm.is_scalar and not to.is_scalar \
            and frm.components == to.components  # fxc: float4 and float2x2 rank alike (calls are ambiguous)
        if (frm.rows, frm.cols) == (to.rows, to.cols) or same_count:
            if frm.base == to.base:
                return 0
            # bool is a kind of its own: to int or to float costs alike
            return 1 if frm.is_float == to.is_float and "bool" not in (frm.base, to.base) else 2
        kind = _shape_conversion(frm, to, False) or ("truncate" if _vector_like_via(frm, to) else None)
        # a splat or truncation that also changes the base costs more than one that keeps it (fxc: `f(int)` over
        # `f(uint)` for an int2; `f(float3, float3)` over `f(float, float)` for (float, half3))
        base = 0 if frm.base == to.base else 1 if frm.is_float == to.is_float and "bool" not in (frm.base, to.base) \
            else 2
        if kind == "splat":
            return 3 + base
        if kind == "truncate":
            return 4 + base
        return None
    if isinstance(frm, SamplerType) and isinstance(to, SamplerType) and "sampler" in (frm.kind, to.kind):
        return 1
    if componentwise_equal(frm, to):
        return 1
    return None


def componentwise_equal(frm: Type, to: Type) -> bool:
    """Aggregates (structs or arrays, both sides) of leaves with the same types in the same order: fxc converts
    between them implicitly (`float f[4]` to `struct { float3 a; float b; }`; not a float4; a texture field
    from a texture field)."""
    if not (is_aggregate(frm) and is_aggregate(to)):
        return False
    return len(list(leaf_types(frm))) == len(list(leaf_types(to))) and leaves_match(frm, to, same_base=True)


def _vector_like_via(frm: NumericType, to: NumericType) -> NumericType | None:
    """fxc converts between a vector and a one-row or one-column matrix of fewer components (float4x1 ->
    float3, float4 -> float1x3) as between vectors: the type to go through (a cast and a truncation), or None."""
    if frm.is_matrix == to.is_matrix or frm.is_scalar or to.is_scalar or frm.components <= to.components:
        return None
    m = frm if frm.is_matrix else to
    if m.rows != 1 and (m.cols != 1 or m is to):  # into a matrix: only a one-row one (float4 -> float3x1 fails)
        return None
    return NumericType(frm.base, 0, frm.components) if frm.is_matrix else NumericType(frm.base, 0, to.components)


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


def _element(e: N.Expr, elem_type) -> tuple | None:
    """(the array's VarRef, the index) where `e` is `a[k]`, an element at a constant index of a global array of
    `elem_type` (a texture or sampler array), else None."""
    if isinstance(e, N.Index) and isinstance(e.base, N.VarRef) and isinstance(e.base.type, ArrayType) \
            and isinstance(e.base.type.elem, elem_type):
        k = const_value(e.index)
        if isinstance(k, int) and not isinstance(k, bool):
            return e.base, k
    return None
