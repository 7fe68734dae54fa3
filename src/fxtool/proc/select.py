"""Selecting what to compile: an entry point, a technique or a pass by name, with the caller's diagnostic code;
the element of an indexed shader array (`VertexShader = (vsArray[n]);`) for given values."""
from __future__ import annotations

from ..diagnostics import Span, error
from ..ir import nodes as N


def _names(items) -> str:
    return ", ".join(items) or "none"


def find_entry(effect: N.Effect, entry, code: str) -> N.Function:
    """The defined function named `entry` (a Function passes through)."""
    fn = effect.function(entry) if isinstance(entry, str) else entry
    if fn is None or fn.body is None:
        names = _names(sorted({f.name for f in effect.functions if f.body is not None}))
        raise error(code, f"no function '{entry}' to compile in {effect.filename} (defined: {names})",
                    Span(effect.filename, 1, 1))
    return fn


def find_technique(effect: N.Effect, name, code: str) -> N.Technique:
    """The technique named `name`; None selects the first."""
    if not effect.techniques:
        raise error(code, "the effect has no technique", Span(effect.filename, 1, 1))
    tech = effect.techniques[0] if name is None else effect.technique(name)
    if tech is None:
        raise error(code, f"no technique '{name}' (techniques: {_names(t.name for t in effect.techniques)})",
                    Span(effect.filename, 1, 1))
    return tech


def find_pass(effect: N.Effect, technique, pass_, code: str) -> N.Pass:
    """The pass named (or numbered) `pass_` of a technique (a Technique or its name); None selects the first
    technique / first pass."""
    tech = technique if isinstance(technique, N.Technique) else find_technique(effect, technique, code)
    if not tech.passes:
        raise error(code, f"technique '{tech.name}' has no pass", tech.span)
    if pass_ is None:
        return tech.passes[0]
    for i, p in enumerate(tech.passes):
        if p.name == pass_ or str(i) == str(pass_):
            return p
    raise error(code, f"technique '{tech.name}' has no pass '{pass_}' (passes: {_names(p.name for p in tech.passes)})",
                tech.span)


def choice_index(choice: N.ShaderChoice, values: dict):
    """The index of a shader-array choice for `values` (name -> number, e.g. from --set), or None if it is not
    known at build time."""
    from .constfold import const_value, static_value
    e = choice.index
    while isinstance(e, N.Convert):
        e = e.expr
    if isinstance(e, N.VarRef) and e.var.name in values:
        v = values[e.var.name]
    elif isinstance(e, N.VarRef) and e.var.kind == "global" and e.var.init is not None:
        v = static_value(e.var.init)
    else:
        v = const_value(e)
    if isinstance(v, (list, tuple)) and len(v) == 1:
        v = v[0]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or v != int(v):
        return None
    return int(v)


def choose(choice: N.ShaderChoice, values: dict):
    """The array element `values` select (None when the index is unknown or out of range)."""
    i = choice_index(choice, values)
    return choice.choices[i] if i is not None and 0 <= i < len(choice.choices) else None


def select_shaders(effect: N.Effect, values: dict) -> None:
    """Rebind every pass's indexed shader arrays for `values` (unknown or out-of-range index: unset)."""
    for t in effect.techniques:
        for p in t.passes:
            for stage, ch in p.choices.items():
                b = choose(ch, values)
                setattr(p, stage + "_shader", b if isinstance(b, N.ShaderBinding) else None)
