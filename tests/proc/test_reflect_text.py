"""proc.reflect.json_text, the JSON of values in `fxtool reflect`'s text output without importing json, writes
exactly what json.dumps writes."""
import json

from hypothesis import given, settings, strategies as st

from fxtool.proc.reflect import json_text

_scalars = (st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True, allow_infinity=True)
            | st.text() | st.text(alphabet="abc XYZ_-.:/0123456789", max_size=12))
_values = st.recursive(_scalars, lambda inner: st.lists(inner, max_size=4) | st.tuples(inner, inner)
                       | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=12)


@settings(max_examples=400, deadline=None)
@given(_values)
def test_json_text_is_json_dumps(v):
    assert json_text(v) == json.dumps(v)


def test_json_text_on_what_annotations_hold():
    for v in ({"UIName": "Light position", "Space": "World"}, {"UIMin": 0.0, "UIMax": 1.0}, [0.0, 10.0, -10.0],
              {"k": 'quote " and back\\\\slash', "é": "ünïcode", "tab": "\\t"}, {1: 2}, float("nan"), 2 ** 70):
        assert json_text(v) == json.dumps(v)
