"""Techniques and passes in GLSL: what a pass must have; its states, choices, fixed function and fixed uniforms."""
from __future__ import annotations

from ...ir import nodes as N
from ...proc.reflect import fixed_function, shader_choices
from ...codes import G_ASM, G_FIXED, G_SELECT
from ...diagnostics import error

# What the GLSL written for a fixed-function stage does (the reflection's fixed_function.<stage>.glsl_stand_in)
STAND_IN = {"vertex": "the vertex shader written passes the POSITION0 attribute through as the clip-space "
                      "position and every pixel-shader input from the attribute of the same semantic: feed "
                      "those attributes with what the fixed function would compute (the outputs listed)",
            "pixel": "the fragment shader written outputs the COLOR0 varying (white without one): the "
                     "texture-stage blending is not reproduced"}


def check_pass(technique: N.Technique, pass_: N.Pass) -> None:
    """Raise the FxError of a pass with nothing GLSL can write: shader assembly, a shader-array index that selects
    no element, or no programmable stage at all."""
    for stage, asm in pass_.asm.items():
        raise error(G_ASM, f"the {stage} shader of pass '{pass_.name}' is shader assembly (asm {{ }}): "
                   "fxtool translates HLSL only", asm.span)
    for stage, ch in pass_.choices.items():
        if getattr(pass_, stage + "_shader") is None:
            raise error(G_SELECT, f"'{ch.array.name}[...]' selects no {stage} shader for the index value "
                       f"{ch.value!r} (the array has {len(ch.choices)} elements)", ch.span)
    if pass_.vertex_shader is None and pass_.pixel_shader is None:
        raise error(G_FIXED, f"pass '{pass_.name}' of technique '{technique.name}' has no programmable stage "
                   "(D3D9 fixed function only): no GLSL to write; `fxtool reflect` lists the fixed-function "
                   "states the application draws it with", pass_.span)


def json_value(v):
    """A static value (an annotation, a uniform's default) as JSON holds it: tuples as lists, NaN and infinities
    as text."""
    if isinstance(v, tuple):
        return [json_value(x) for x in v]
    if isinstance(v, float) and (v != v or v in (float("inf"), float("-inf"))):
        return str(v)
    return v


def state_value(v):
    """A state's value as the reflection lists it: a variable by name, an expression by its type."""
    if isinstance(v, N.Variable):
        return v.name
    if isinstance(v, (str, bool, int, float)) or v is None:
        return v
    if isinstance(v, tuple):
        return [state_value(x) for x in v]
    return str(getattr(v, "type", "expression"))


def sampler_states(g: N.Variable) -> dict:
    """A sampler's sampler_state block as the reflection lists it (its texture is listed on its own)."""
    return {s.name: state_value(s.value) for s in g.states if s.key != "texture"}


def pass_states(pass_: N.Pass) -> dict:
    """The render states a pass sets (its shader bindings are the programs themselves)."""
    return {s.name: state_value(s.value) for s in pass_.states if s.key not in ("vertexshader", "pixelshader")}


def choices_and_fixed_function(pass_: N.Pass) -> dict:
    """The reflection's `shader_choices` (the pass indexes a shader array) and `fixed_function` (a stage left to
    D3D9's fixed function, with what the GLSL written for it does), where the pass has them."""
    fixed = fixed_function(pass_)
    return {**({"shader_choices": shader_choices(pass_)} if pass_.choices else {}),
            **({"fixed_function": {st: dict(ff, glsl_stand_in=STAND_IN[st]) for st, ff in fixed.items()}}
               if fixed else {})}


def fixed_uniforms(effect: N.Effect, technique: N.Technique, pass_: N.Pass, fixed, unspecialised=None) -> dict:
    """The values of `fixed` (name -> value, folded into `effect` by proc.select.set_values or
    proc.specialize.specialize) that a pass of `effect` reads or selects its shaders with: the application no
    longer uploads them. A folded value leaves no trace in the code, so they are read in `unspecialised`, the
    effect before folding (default: `effect`), whose techniques and passes the folded copy keeps one to one."""
    if not fixed:
        return {}
    from ...proc.specialize import fixed_read_by  # imported where values were fixed (as set_values does)
    source = effect if unspecialised is None else unspecialised
    at = effect.techniques.index(technique)
    return fixed_read_by(source, source.techniques[at].passes[technique.passes.index(pass_)], fixed)
