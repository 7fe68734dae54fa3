"""Diagnostic codes: each is written in one module of src/ (others import its constant) and bound to one constant
at most, and every code in src/ is listed once in docs/diagnostics.md."""
import ast
import re

from helpers import REPO, SRC

CODE = re.compile(r"[EGW]\d{4}\Z")  # lint rules have their own codes (C001, N001, H001: docs/rules/)


def _code_strings():
    """(code, file, line, constant name or None) of every string literal in src/ that is a diagnostic code."""
    out = []
    for path in sorted((SRC / "fxtool").rglob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        bound = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant) and len(node.targets) == 1 \
                    and isinstance(node.targets[0], ast.Name):
                bound[id(node.value)] = node.targets[0].id
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and CODE.match(node.value):
                out.append((node.value, path.relative_to(SRC), node.lineno, bound.get(id(node))))
    return out


def _documented():
    """Codes in the first column of the tables of docs/diagnostics.md, with how often each is listed."""
    rows = re.findall(r"^\| ([EGW]\d{4}) \|", (REPO / "docs" / "diagnostics.md").read_text(), re.M)
    return {c: rows.count(c) for c in rows}


def test_the_scan_sees_codes_and_their_constants():
    found = _code_strings()
    assert ("G0103", "G_SEMANTIC") in {(c, name) for c, _, _, name in found}
    assert len({c for c, *_ in found}) > 40


def test_no_code_is_bound_to_two_constants():
    homes = {}
    for code, path, line, name in _code_strings():
        if name is not None:
            homes.setdefault(code, []).append(f"{path}:{line} {name}")
    assert {c: h for c, h in homes.items() if len(h) > 1} == {}


def test_every_code_is_written_in_one_module():
    modules = {}
    for code, path, line, _ in _code_strings():
        modules.setdefault(code, set()).add(str(path))
    assert {c: sorted(m) for c, m in modules.items() if len(m) > 1} == {}


def test_every_code_in_src_is_documented_once_and_every_documented_code_is_used():
    used = {c for c, *_ in _code_strings()}
    documented = _documented()
    assert sorted(used - set(documented)) == []
    assert sorted(set(documented) - used) == []
    assert {c: n for c, n in documented.items() if n > 1} == {}
