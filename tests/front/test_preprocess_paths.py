"""The preprocessor's two paths and its modules: a source with no directive and no -D skips pcpp with the
diagnostics and positions pcpp's path gives; the three preprocessor modules import one way, no private names."""
import ast
import re

import pytest

from fxtool.diagnostics import FxError
from fxtool.front import pipeline
from fxtool.front import preprocess as preprocess_module
from fxtool.proc.reflect import effect_to_dict
from helpers import CORPUS, SRC, all_samples

FRONT = SRC / "fxtool" / "front"
PREPROCESSOR_MODULES = ("preprocess", "preprocess_run", "pcpp_preprocessor")

# Sources without directives: errors at the start, the end, after trailing white space and tabs, with no final
# newline, in a comment or a string; and what pcpp does change without a directive (its predefined macros, where
# the fast path gives another result: KNOWN_DIFFERENCES; a backslash line continuation).
CASES = {
    "syntax error": "float4 x = float4(1, 2, 3, 4) }\n",
    "trailing white space": "float a;   \n\tfloat b = ;  \n",
    "no final newline": "float a;\nfloat b = @",
    "blank lines at the end": "float a = ;\n\n\n\n",
    "tabs": "\tfloat\ta =\t;\n",
    "unterminated comment": "float a;\n  /* open\n",
    "unterminated string": 'string s = "abc\nfloat x;\n',
    "trigraph in a string": 'string s = "??=";\nfloat b = c;\n',
    "semantic error": ("float4 main() : COLOR { return undefined_name; }\n"
                       "technique t { pass p { PixelShader = compile ps_2_0 main(); } }\n"),
    "__LINE__": "float a = __LINE__;\nfloat b = c;\n",
    "__FILE__ in a comment": "// __FILE__\nfloat b = c;\n",
    "line continuation": "float a = 1 + \\\n 2;\nfloat b = c;\n",
}
# The fast path leaves __LINE__ as it is (an undeclared identifier), where pcpp's path expands it, as it does in any
# file with a directive. A line continuation it leaves too, and the grammar takes a splice between tokens as white
# space (docs/syntax.md), so both paths agree on it.
KNOWN_DIFFERENCES = {"__LINE__"}


def _outcome(source: str, filename: str):
    """(which path the preprocessor took, what the front end makes of the source: diagnostics with their spans,
    and the reflection of the effect)."""
    try:
        pre = preprocess_module.preprocess(source, filename)
    except FxError as e:
        return None, ("preprocessor", [(d.code, d.message, d.span) for d in e.diagnostics])
    fast = not pre._homes  # the fast path's identity mapping: pcpp's path always fills the line table
    try:
        effect = pipeline.compile_effect(source, filename, recover=True)
    except FxError as e:
        return fast, ("error", [(d.code, d.message, d.span) for d in e.diagnostics])
    return fast, ("effect", [(d.code, d.message, d.span, d.severity) for d in effect.errors],
                  effect_to_dict(effect))


def _through_pcpp(monkeypatch, source: str, filename: str):
    """_outcome with every source taken as having a directive, so pcpp runs."""
    with monkeypatch.context() as m:
        m.setattr(preprocess_module, "_DIRECTIVE_LINE", re.compile(""))
        return _outcome(source, filename)


def _directive_free_effects():
    files = [*all_samples(), *sorted(CORPUS.rglob("*.fx"))]
    texts = [(str(f), f.read_text(encoding="utf-8", errors="replace")) for f in files]
    return [(f, t) for f, t in texts if not re.search(r"^[ \t\f\v]*#", t, re.M)]


def test_directive_free_effects_skip_pcpp_with_what_pcpp_gives(monkeypatch):
    effects = _directive_free_effects()
    assert len(effects) > 40
    for f, text in effects:
        fast, outcome = _outcome(text, f)
        slow, pcpp_outcome = _through_pcpp(monkeypatch, text, f)
        assert fast and slow is False, f
        assert outcome == pcpp_outcome, f


@pytest.mark.parametrize("name", [pytest.param(name, marks=pytest.mark.xfail(
    strict=True, reason="the fast path does not expand pcpp's predefined macros"))
    if name in KNOWN_DIFFERENCES else name for name in sorted(CASES)])
def test_error_positions_are_those_of_pcpps_path(monkeypatch, name):
    fast, outcome = _outcome(CASES[name], "a.fx")
    slow, pcpp_outcome = _through_pcpp(monkeypatch, CASES[name], "a.fx")
    assert outcome[1], "each case reports a diagnostic"
    assert fast in (True, None) and slow in (False, None)  # None: the preprocessor itself reported it
    assert outcome == pcpp_outcome


def _imports(module: str):
    """(module imported, names) for every import in front/MODULE.py, function-local ones included."""
    tree = ast.parse((FRONT / f"{module}.py").read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = ("." * node.level) + (node.module or "")
            yield target, [a.name for a in node.names]
            if node.level == 1 and not node.module:  # from . import x
                for a in node.names:
                    yield "." + a.name, []
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, []


def test_preprocessor_modules_import_one_way_without_private_names():
    edges = set()
    for module in PREPROCESSOR_MODULES:
        for target, names in _imports(module):
            if target.startswith(".") and target.lstrip(".") in PREPROCESSOR_MODULES:
                edges.add((module, target.lstrip(".")))
                private = [n for n in names if n.startswith("_")]
                assert not private, f"{module} imports private names {private} from {target}"
            if target == "pcpp" or target.startswith("pcpp."):
                assert module == "pcpp_preprocessor", f"{module} imports pcpp"
    assert edges == {("preprocess", "preprocess_run"), ("preprocess", "pcpp_preprocessor"),
                     ("pcpp_preprocessor", "preprocess_run")}
