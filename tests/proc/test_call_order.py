"""proc.reach.call_order (what the space analysis orders functions by) gives reach()'s functions in reach()'s
order on every sample and every corpus effect, and on a small effect with calls through a parameter's default and
a global's initializer."""
import pytest
from helpers import all_corpus_effects, all_samples

import fxtool
from fxtool.diagnostics import FxError
from fxtool.proc.reach import body_nodes, call_order, reach

SRC = """
float leaf(float x) { return x * 2; }
float other(float x) { return x + 1; }
static float derived = other(3);
float middle(float x, float d = leaf(1)) { return x + derived; }
float top(float x) { return middle(x) + leaf(x); }
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return top(uv.x); }
"""


def _same_order(effect):
    defined = [f for f in effect.functions if f.body is not None]
    bodies = body_nodes(effect.functions)
    for entries in (defined[::-1], defined):  # callers first too, so that the calls decide the order
        expected = [f.name for f in reach(effect, entries).functions]
        assert [f.name for f in call_order(entries, bodies)] == expected
        assert [f.name for f in call_order(entries, {})] == expected  # bodies walked where none are given
    return expected


def test_calls_through_defaults_and_global_initializers_come_first():
    effect = fxtool.loads(SRC, "t.fx")
    _same_order(effect)
    main = [f for f in effect.functions if f.name == "ps_main"]
    assert [f.name for f in call_order(main, {})] == ["leaf", "other", "middle", "top", "ps_main"]


def _effects():
    out = [(str(p), {}) for p in all_samples()] + [(str(p), d) for p, d in all_corpus_effects()]
    return out


@pytest.mark.parametrize("path,defines", _effects(), ids=lambda x: x if isinstance(x, str) else "")
def test_every_sample_and_corpus_effect(path, defines):
    with open(path, encoding="utf-8", errors="replace") as fh:
        text = fh.read()
    try:
        effect = fxtool.loads(text, path, defines, recover=True)
    except FxError:
        pytest.skip("no model to order")
    order = _same_order(effect)
    assert sorted(order) == sorted(f.name for f in effect.functions if f.body is not None)  # every body, once
