"""Diagnostic codes: one registry (fxtool/codes.py) binds each code to one constant with its severity and meaning;
no other module of src/ writes a code, every registered code is used, and docs/diagnostics.md lists exactly the
registered codes, once each."""
import ast
import re

from helpers import REPO, SRC

from fxtool import codes

CODE = re.compile(r"[EGW]\d{4}\Z")  # lint rules have their own codes (C001, N001, H001: docs/rules/)
REGISTRY_FILE = SRC / "fxtool" / "codes.py"


def _code_strings():
    """(code, file, line) of every string literal in src/ that is exactly a diagnostic code."""
    out = []
    for path in sorted((SRC / "fxtool").rglob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and CODE.match(node.value):
                out.append((node.value, path.relative_to(SRC), node.lineno))
    return out


def _names_used_outside_the_registry():
    names = set()
    for path in sorted((SRC / "fxtool").rglob("*.py")):
        if path != REGISTRY_FILE:
            names |= {n.id for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Name)}
            names |= {a.name for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.ImportFrom)
                      for a in n.names}
    return names


def _documented():
    """Codes in the first column of the tables of docs/diagnostics.md, with how often each is listed."""
    rows = re.findall(r"^\| ([EGW]\d{4}) \|", (REPO / "docs" / "diagnostics.md").read_text(), re.M)
    return {c: rows.count(c) for c in rows}


def test_the_registry_binds_each_code_to_one_constant_with_its_severity():
    assert len(codes.REGISTRY) > 70
    for code, entry in codes.REGISTRY.items():
        assert entry.code == code and getattr(codes, entry.name) == code
        assert entry.severity == ("warning" if code.startswith("W") else "error")
        assert entry.meaning and "\n" not in entry.meaning
    assert codes.describe("G0103").name == "G_SEMANTIC"
    assert codes.describe("C001") is None


def test_the_scan_sees_code_literals():
    found = {(c, str(p)) for c, p, _ in _code_strings()}
    assert ("E0200", "fxtool/codes.py") in found


def test_no_module_but_the_registry_writes_a_code():
    elsewhere = [f"{p}:{line}: {c}" for c, p, line in _code_strings() if SRC / p != REGISTRY_FILE]
    assert elsewhere == []


def test_every_registered_code_is_used():
    used = _names_used_outside_the_registry()
    assert sorted(e.name for e in codes.REGISTRY.values() if e.name not in used) == []


def test_docs_list_exactly_the_registered_codes_once():
    documented = _documented()
    assert sorted(set(codes.REGISTRY) - set(documented)) == []
    assert sorted(set(documented) - set(codes.REGISTRY)) == []
    assert {c: n for c, n in documented.items() if n > 1} == {}


def test_warnings_are_documented_in_the_warnings_table():
    text = (REPO / "docs" / "diagnostics.md").read_text()
    warnings = text[text.index("Warnings ("):]
    warnings = warnings[:warnings.index("\n\n", warnings.index("| W"))]
    listed = set(re.findall(r"^\| (W\d{4}) \|", warnings, re.M))
    assert listed == {c for c in codes.REGISTRY if c.startswith("W")}
