"""What a shader profile accepts beyond the shared language: SM 1-3 profiles have no integer (bitwise) operations,
no early exit from a switch inside a loop, no infinity constant, and a stricter entry interface."""
from __future__ import annotations

from ..diagnostics import FxError, Span, error
from ..ir import nodes as N
from ..ir.types import ArrayType, NumericType, SamplerType, TextureType, struct_of
from .interface import d3d9_registers, interface
from .reach import first_reachable
from .zero_divisors import reachable_nodes, zero_division
from ..codes import (E_ENTRY_INTERFACE, E_FOLDED_DIV_ZERO, E_LEGACY_BITWISE, E_PROFILE, E_REGISTER, E_SWITCH_EXIT,
                     W_D3D10_TECHNIQUE)


BITWISE_OPS = frozenset({"&", "|", "^", "~", "<<", ">>", "&=", "|=", "^=", "<<=", ">>="})
SCALAR_OUTPUTS = ("FOG", "PSIZE")  # vertex outputs that are one register component (oFog, oPts)


def legacy_profile(profile: str) -> bool:
    """SM 1-3 profiles, the 4_0_level_9_x ones included (they compile to SM 2 bytecode): integers are floats."""
    return profile.startswith(("vs_1_", "vs_2_", "vs_3_", "ps_1_", "ps_2_", "ps_3_")) or "_level_9_" in profile


def _bitwise(n) -> bool:
    return isinstance(n, (N.Binary, N.Unary, N.Assign)) and n.op in BITWISE_OPS


def _switch_exit(n) -> bool:
    return isinstance(n, (N.Return, N.Continue)) and n.in_looped_switch


def profile_error(fn: N.Function, profile: str, args=()) -> FxError | None:
    """The error of entry `fn` (with its compile arguments) compiled for `profile`, or None: fxc rejects the
    bitwise operators for legacy targets (they need SM 4 integers), a `return` or `continue` inside a switch
    that a loop holds (vkd3d's suite: switch.shader_test), a division by a zero that constant propagation finds
    (zero_divisors.py), and the interfaces of `interface_error`."""
    if not legacy_profile(profile):
        return None
    site = next((n for a in args for n in N.walk(a) if _bitwise(n)), None) or first_reachable(fn, _bitwise)
    if site is not None:
        return error(E_LEGACY_BITWISE, f"bitwise operator '{site.op}' in '{fn.name}' compiled for {profile}: SM 1-3 "
                     "profiles have no integers (the bitwise operators need SM 4)", site.span)
    site = first_reachable(fn, _switch_exit)
    if site is not None:
        word = "return" if isinstance(site, N.Return) else "continue"
        return error(E_SWITCH_EXIT, f"'{word}' inside a switch that a loop holds, in '{fn.name}' compiled for "
                     f"{profile}: SM 1-3 profiles cannot leave such a switch early (only 'break')", site.span)
    div = zero_division(fn)
    if div is not None:
        return error(E_FOLDED_DIV_ZERO, f"'{div.op}' by zero in '{fn.name}' compiled for {profile}: the divisor "
                     "is a constant zero once its variable's value is propagated, and SM 1-3 profiles have no "
                     "infinity or NaN constant for the result", div.right.span)
    functions = [fn] + [n.function for n in reachable_nodes(fn) if isinstance(n, N.Call)]
    refusal = next((r for f in functions for r in f.legacy_refusals), None)
    if refusal is not None:  # what lowering found and only SM 1-3 refuses
        code, message, span = refusal
        return error(code, f"{message} ('{fn.name}' compiled for {profile})", span)
    read = c_register_read(fn)
    if read is not None:
        v = read.var
        return error(E_REGISTER, f"'{v.name}' is read as a value in '{fn.name}' compiled for {profile}, so it needs a "
                     "constant register: its register(i/bN) needs a register(cN) beside it", read.span)
    return interface_error(fn, "vertex" if profile.startswith("vs_") else "pixel", profile)


def c_register_read(fn: N.Function) -> N.VarRef | None:
    """The first read of a uniform reserved only `register(iN)`/`register(bN)` that needs it in a constant (c)
    register too: any read but those in a loop's or branch's condition (the i and b registers' own uses;
    register-reservations-numeric.shader_test)."""
    nodes = list(reachable_nodes(fn))
    conditions = set()
    for n in nodes:
        cond = n.cond if isinstance(n, (N.For, N.While, N.DoWhile, N.If, N.Ternary)) else None
        if cond is not None:
            conditions.update(id(x) for x in N.walk(cond) if isinstance(x, N.VarRef))
    for n in nodes:
        if isinstance(n, N.VarRef) and id(n) not in conditions and n.var.kind == "global" and n.var.is_uniform:
            regs = {r.cls for r in n.var.registers}
            if regs & {"i", "b"} and "c" not in regs and isinstance(n.var.type, NumericType):
                return n
    return None


def interface_error(fn: N.Function, stage: str, profile: str) -> FxError | None:
    """What fxc refuses in an SM 1-3 entry's interface: an output semantic given twice (names are
    case-insensitive, `SEM` is `SEM0`; an array's elements take consecutive indices), a FOG or PSIZE output of
    more than one component, a texture or sampler as an output (only uniforms can be objects)."""
    outputs = interface(fn, stage).outputs
    for s in outputs:
        if isinstance(s.type, (SamplerType, TextureType)):
            return error(E_ENTRY_INTERFACE, f"{s.what} of '{fn.name}' is an output of type '{s.type}': a "
                         f"{stage} shader entry cannot output an object", s.span)
        if stage == "vertex" and s.name in SCALAR_OUTPUTS and not (
                isinstance(s.type, NumericType) and s.type.components == 1):
            return error(E_ENTRY_INTERFACE, f"{s.what} of '{fn.name}' is the {s.name} output, one component in "
                         f"{profile}, not '{s.type}'", s.span)
    seen = {}
    for s in d3d9_registers([s for s in outputs if s.sem is not None], matrices=True):
        key = (s.name, s.index)
        if key in seen:
            return error(E_ENTRY_INTERFACE, f"{s.what} of '{fn.name}' has output semantic {s.semantic}, which "
                         f"{seen[key].what} has too", s.span)
        seen[key] = s
    return None


def effect_profile_error(effect: N.Effect, profile: str = "fx_2_0") -> FxError | None:
    """What the fx_2_0 effect profile (D3D9 effects compiled as a whole, `fxc /T fx_2_0`) refuses beyond the
    language: an effect without a technique, a `technique11` block (fx_5_0's keyword; `technique10` is skipped),
    a global of a struct holding a texture or sampler (vkd3d's effect-technique-fx_2, effect-variables-fx_2)."""
    eleven = next((w for w in effect.warnings if w.code == W_D3D10_TECHNIQUE and "technique11" in w.message), None)
    if eleven is not None:
        return error(E_PROFILE, f"a technique11 block in an effect compiled for {profile} (technique11 is fx_5_0's)",
                     eleven.span)
    for g in effect.globals:
        st = struct_of(g.type)
        if st is not None and _holds_object(st):
            return error(E_PROFILE, f"'{g.name}' is a struct holding a texture or sampler, which {profile} cannot "
                         "store", g.span)
    if not effect.techniques and not any(w.code == W_D3D10_TECHNIQUE for w in effect.warnings):
        return error(E_PROFILE, f"an effect compiled for {profile} needs a technique",
                     Span(effect.filename, 1, 1, 1, 1))
    return None


def _holds_object(t) -> bool:
    st = struct_of(t)
    if st is not None:
        return any(_holds_object(f.type) for f in st.fields)
    while isinstance(t, ArrayType):
        t = t.elem
    return isinstance(t, (SamplerType, TextureType))
