"""The typed model: every field annotation of ir/nodes.py resolves, and the models built from every sample and
loadable corpus effect hold what the annotations say (kinds among their Literal values, list elements of the
element type)."""
import ast
import dataclasses
import inspect
import types
import typing

import pytest

import fxtool
from fxtool.diagnostics import FxError
from fxtool.ir import nodes as N

from helpers import CORPUS, all_samples

NODE_CLASSES = [c for c in vars(N).values() if isinstance(c, type) and dataclasses.is_dataclass(c)
                and c.__module__ == N.__name__]


def _type_checking_names(module) -> dict:
    """What `module` defines under `if TYPE_CHECKING:` (ir/nodes.py keeps its Literal aliases there, as importing
    typing costs start-up time), for typing.get_type_hints."""
    tree = ast.parse(inspect.getsource(module))
    block = next(n for n in tree.body if isinstance(n, ast.If) and getattr(n.test, "id", None) == "TYPE_CHECKING")
    ns: dict = {}
    exec(compile(ast.Module(block.body, []), module.__file__, "exec"), ns)
    return ns


def hints_of(cls) -> dict:
    return typing.get_type_hints(cls, localns=_type_checking_names(N))


def test_every_annotation_resolves():
    assert len(NODE_CLASSES) > 30
    for cls in NODE_CLASSES:
        hints_of(cls)


def _check(value, hint, where, problems):
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is typing.Any:
        return
    if origin is typing.Literal:
        if value not in args:
            problems.append(f"{where}: {value!r} not in {args}")
    elif origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return
        inner = [a for a in args if a is not type(None)]
        if len(inner) == 1:
            _check(value, inner[0], where, problems)
    elif origin in (list, frozenset):
        if not isinstance(value, origin):
            problems.append(f"{where}: {type(value).__name__} is not a {origin.__name__}")
            return
        for i, x in enumerate(value):
            _check(x, args[0], f"{where}[{i}]", problems)
    elif origin is tuple:
        if not isinstance(value, tuple):
            problems.append(f"{where}: {type(value).__name__} is not a tuple")
        elif len(args) == 2 and args[1] is Ellipsis:
            for i, x in enumerate(value):
                _check(x, args[0], f"{where}[{i}]", problems)
    elif origin is dict:
        if not isinstance(value, dict):
            problems.append(f"{where}: not a dict")
    elif origin is not None:  # another generic (Sequence[...], Mapping[...]): its class only
        if isinstance(origin, type) and not isinstance(value, origin):
            problems.append(f"{where}: {type(value).__name__} is not a {origin.__name__}")
    elif isinstance(hint, type) and not isinstance(value, hint):  # (on 3.10 list[int] passes isinstance(_, type))
        problems.append(f"{where}: {type(value).__name__} is not a {hint.__name__}")


def _objects(effect):
    """Every model object of an effect: declarations, passes, states, and every expression and statement."""
    yield effect
    for g in effect.globals:
        yield g
        yield from g.states
        if g.init is not None:
            yield from N.walk(g.init)
    for f in effect.functions:
        yield f
        yield from f.params
        yield from f.locals
        for p in f.params:
            if p.init is not None:
                yield from N.walk(p.init)
        if f.body is not None:
            yield from N.walk(f.body)
    for t in effect.techniques:
        yield t
        for p in t.passes:
            yield p
            yield from p.states
            for b in (p.vertex_shader, p.pixel_shader):
                if b is not None:
                    yield b
                    for a in b.args:
                        yield from N.walk(a)


def _effects():
    paths = [str(p) for p in all_samples()] + sorted(str(p) for p in CORPUS.rglob("*.fx"))
    for path in paths:
        defines = {}
        if "PRT" in path:
            defines = {"NUM_CLUSTERS": "1", "NUM_PCA": "24"}
        elif "skin" in path.lower():
            defines = {"MATRIX_PALETTE_SIZE_DEFAULT": "35"}
        try:
            yield path, fxtool.load(path, defines=defines)
        except FxError:
            continue  # corpus effects the front end does not accept yet are another test's business


@pytest.fixture(scope="module")
def models():
    return list(_effects())


def test_models_hold_what_the_annotations_say(models):
    assert len(models) > 40
    hints = {cls: hints_of(cls) for cls in NODE_CLASSES}
    problems, seen = [], set()
    for path, effect in models:
        for obj in _objects(effect):
            h = hints.get(type(obj))
            if h is None:
                continue
            seen.add(type(obj))
            for name, hint in h.items():
                _check(getattr(obj, name), hint, f"{path}: {type(obj).__name__}.{name}", problems)
    assert problems[:20] == []
    assert {N.Variable, N.Function, N.Convert, N.Binary, N.Assign, N.If, N.For, N.ShaderBinding} <= seen
