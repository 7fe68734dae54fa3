"""ir.nodes traversal: `walk`, `walk_list` and the walkers' last-first table agree with `children` on real models."""
import pytest

import fxtool
from fxtool.diagnostics import FxError
from fxtool.ir import nodes as N
from fxtool.source import read_source
from helpers import all_corpus_effects, all_samples


def _roots(effect):
    """Every expression and body an analysis walks from: globals' initializers, parameters' defaults, bodies,
    compile arguments and state expressions."""
    for g in effect.globals:
        if g.init is not None:
            yield g.init
    for f in effect.functions:
        for p in f.params:
            if p.init is not None:
                yield p.init
        if f.body is not None:
            yield f.body
    for t in effect.techniques:
        for p in t.passes:
            for b in (p.vertex_shader, p.pixel_shader):
                yield from getattr(b, "args", None) or ()
            for st in p.states:
                if st.expr is not None:
                    yield st.expr


def _preorder(node):
    """The reference order: the node, then each child's pre-order, by recursion over `children`."""
    out = [node]
    for c in N.children(node):
        out += _preorder(c)
    return out


def _effects():
    paths = [(p, {}) for p in all_samples()] + all_corpus_effects()
    return pytest.mark.parametrize("path,defines", paths, ids=[str(p.name) for p, _ in paths])


@_effects()
def test_walk_is_preorder_of_children(path, defines):
    try:  # lint's model: lowered past errors
        effect = fxtool.loads(read_source(str(path)), str(path), defines, recover=True)
    except FxError:
        pytest.skip("nothing lowers")
    count = 0
    for root in _roots(effect):
        expected = _preorder(root)
        assert list(N.walk(root)) == expected
        assert N.walk_list(root) == expected
        for n in expected:
            last_first = N._CHILDREN_LAST_FIRST.get(type(n))
            assert (list(reversed(last_first(n))) if last_first else []) == N.children(n)
        count += len(expected)
    assert count > 0


def test_tables_cover_the_same_kinds():
    kinds = {c for c in vars(N).values() if isinstance(c, type) and issubclass(c, (N.Expr, N.Stmt))}
    assert set(N._CHILDREN) <= kinds and set(N._CHILDREN) == set(N._CHILDREN_LAST_FIRST)
    # the walkers and the analyses dispatch on type(node): every kind is a final class
    assert all(not k.__subclasses__() for k in kinds - {N.Expr, N.Stmt})
