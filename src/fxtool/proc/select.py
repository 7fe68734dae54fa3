"""Selecting what to compile: an entry point, a technique or a pass by name, with the caller's diagnostic code."""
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
