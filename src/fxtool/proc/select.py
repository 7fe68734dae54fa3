"""Selecting what to compile: an entry point, a technique or a pass by name, with the caller's diagnostic code;
the element of an indexed shader array (`VertexShader = (vsArray[n]);`) for given values; `--set` values."""
from __future__ import annotations

from ..diagnostics import Span, error
from ..ir import nodes as N
from ..ir.types import NumericType
from ..codes import E_SET
from .reach import index_name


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
    known at build time. The index may read an element of a uniform array (`VSArray[VSIndices[ShaderIndex]]`)."""
    v = _index_value(choice.index, values)
    if isinstance(v, (list, tuple)) and len(v) == 1:
        v = v[0]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or v != int(v):
        return None
    return int(v)


def _index_value(e: N.Expr, values: dict):
    """The value of a shader-array index: a variable's set or initial value, an element of an array's initial
    value, or a constant."""
    from .constfold import const_value, static_value
    while isinstance(e, N.Convert):
        e = e.expr
    if isinstance(e, N.VarRef) and e.var.name in values:
        return values[e.var.name]
    if isinstance(e, N.VarRef) and e.var.kind == "global" and e.var.init is not None:
        return static_value(e.var.init)
    if isinstance(e, N.Index) and isinstance(e.type, NumericType) and e.type.is_scalar:
        elems, i = _index_value(e.base, values), _index_value(e.index, values)
        if isinstance(i, (list, tuple)) and len(i) == 1:
            i = i[0]
        if isinstance(elems, tuple) and isinstance(i, (int, float)) and not isinstance(i, bool) \
                and i == int(i) and 0 <= i < len(elems):
            return elems[int(i)]
        return None
    return const_value(e)


def select_choice(choice: N.ShaderChoice, values: dict):
    """Record on `choice` the element `values` select, the index value and why (set, initial value, constant);
    returns the element (None: unknown or out of range)."""
    name = index_name(choice)
    i = choice.value = choice_index(choice, values)
    choice.chosen = choice.choices[i] if i is not None and 0 <= i < len(choice.choices) else None
    choice.chosen_by = "set" if name in values else "initial value" if name is not None else "constant"
    return choice.chosen


def select_shaders(effect: N.Effect, values: dict) -> None:
    """Rebind every pass's indexed shader arrays for `values` (unknown or out-of-range index: unset)."""
    for t in effect.techniques:
        for p in t.passes:
            for stage, ch in p.choices.items():
                b = select_choice(ch, values)
                setattr(p, stage + "_shader", b if isinstance(b, N.ShaderBinding) else None)


def set_values(effect: N.Effect, values: dict, span: Span, fold: bool = True, also=()) -> N.Effect:
    """The effect as `--set NAME=VALUE` makes it, the same on every command: each indexed shader array whose
    index reads NAME builds the element VALUE selects, and the uniform NAME has the value VALUE. With `fold`
    (glsl, reflect, numpy) the uniforms set become constants (proc.specialize) and the result is a new Effect;
    without it (render, which uploads the value at draw time) only the shaders are selected. Selection
    rebinds `effect`'s passes in place. Names in `also` are accepted and left to the caller (render: an
    entry's uniform parameters). Errors (E0012 at `span`): no such uniform, a value that does not fit it, an
    index outside its array."""
    if not values:
        return effect  # nothing set: nothing to select or fold (and no proc.specialize to import)
    from .specialize import flat_value, specialize
    for name, value in values.items():
        if name in also:
            continue
        g = effect.global_(name)
        if g is None or not g.is_uniform:
            known = _names(sorted(v.name for v in effect.globals if v.is_uniform and _numeric(v.type)))
            what = f"'{name}' is static (the application cannot set it)" if g is not None else \
                f"the effect has no uniform '{name}'"
            raise error(E_SET, f"--set {name}: {what} (uniforms: {known})", span)
        flat_value(g.type, value, name, span, code=E_SET, given="--set")
        for t in effect.techniques:
            for p in t.passes:
                for ch in p.choices.values():
                    if index_name(ch) != name:
                        continue
                    i = choice_index(ch, values)
                    if i is None or not 0 <= i < len(ch.choices):
                        raise error(E_SET, f"--set {name}={_text(value)}: '{ch.array.name}[{name}]' in pass "
                                    f"'{t.name}.{p.name}' needs an index in 0..{len(ch.choices) - 1}", span)
    if any(index_name(ch) in values for t in effect.techniques for p in t.passes for ch in p.choices.values()):
        select_shaders(effect, values)
    if not fold:
        return effect
    return specialize(effect, {k: v for k, v in values.items() if k not in also}, {k: span for k in values})


def _numeric(t) -> bool:
    from ..ir.types import ArrayType, NumericType
    while isinstance(t, ArrayType):
        t = t.elem
    return isinstance(t, NumericType)


def _text(v) -> str:
    return ",".join(str(x) for x in v) if isinstance(v, (list, tuple)) else str(v)
