"""The package layering, read from the import statements: model and analyses never reach into the front end or
the backends, backends never import each other, no library package imports the CLI."""
import ast

import pytest

from helpers import SRC

PKG = SRC / "fxtool"
# package -> packages of fxtool it must never import
FORBIDDEN = {
    "ir": {"front", "proc", "lint", "back", "bench", "run", "cli"},
    "proc": {"front", "lint", "back", "bench", "run", "cli"},
    "lint": {"front", "back", "bench", "run", "cli"},
    "back.glsl": {"front", "back.numpy", "lint", "bench", "run", "cli"},
    "back.numpy": {"front", "back.glsl", "lint", "bench", "run", "cli"},
    "bench": {"front", "cli"},
    "run": {"front", "cli"},
}
# ir.nodes offers Effect.compile_numpy, a convenience that imports the NumPy backend when called.
ALLOWED = {("ir/nodes.py", "back.numpy")}


def imported(path):
    """Every fxtool module a file imports (relative imports resolved), as dotted names below `fxtool`."""
    rel = path.relative_to(PKG).with_suffix("")
    package = list(rel.parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name[len("fxtool."):] for a in node.names if a.name.startswith("fxtool.")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [".".join(base + [a.name]) for a in node.names]
                out |= set(names)
            elif node.module and node.module.startswith("fxtool."):
                out.add(node.module[len("fxtool."):])
    return out


def _files(package):
    return sorted((PKG / package.replace(".", "/")).rglob("*.py"))


def test_the_scan_resolves_relative_imports():
    # back/glsl/program.py imports ...proc.namer and .intrinsics: both must be seen
    seen = imported(PKG / "back/glsl/program.py")
    assert "proc.namer" in seen and "back.glsl.intrinsics" in seen
    assert "front.lower" in imported(PKG / "front/pipeline.py")


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_does_not_import_forbidden_layers(package):
    bad = []
    for f in _files(package):
        for mod in imported(f):
            for forbidden in FORBIDDEN[package]:
                if (mod == forbidden or mod.startswith(forbidden + ".")) and \
                        (str(f.relative_to(PKG)), mod) not in ALLOWED:
                    bad.append(f"{f.relative_to(PKG)} imports fxtool.{mod}")
    assert bad == []
