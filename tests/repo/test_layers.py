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
    "testing": {"cli"},
    "preview": {"front", "cli", "bench", "scene"},
    "lsp": {"cli"},  # the language server is the top layer with the CLI (which starts it)
}
for _package in FORBIDDEN:  # and no layer below imports it
    if _package != "lsp":
        FORBIDDEN[_package].add("lsp")
ALLOWED: set = set()  # (file, module) exceptions to FORBIDDEN: none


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


def module_of(dotted: str):
    """The file of fxtool module `dotted` ("proc.spaces" -> proc/spaces.py, "proc" -> proc/__init__.py), or None
    when the name is not a module (an attribute of one)."""
    base = PKG.joinpath(*dotted.split(".")) if dotted else PKG
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    return None


def import_graph():
    """Module file -> the module files it imports, every import statement counted (inside functions too, and
    `from .pkg import module` as an import of that module); the packages a module is in are left out."""
    graph = {}
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG).with_suffix("")
        package = list(rel.parts[:-1])
        targets = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name[len("fxtool."):] for a in node.names if a.name.startswith("fxtool.")]
            elif isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("fxtool")):
                if node.level:
                    mod = ".".join(package[:len(package) - node.level + 1] + ([node.module] if node.module else []))
                else:
                    mod = node.module[len("fxtool."):] if node.module != "fxtool" else ""
                names = [mod] + [f"{mod}.{a.name}" if mod else a.name for a in node.names]
            for name in names:
                target = module_of(name)
                # a package's own __init__ is imported before any of its modules: no edge back to it
                if target is not None and target != path and not (target.name == "__init__.py" and
                                                                   target.parent in path.parents):
                    targets.add(target)
        graph[path] = targets
    return graph


def cycles(graph) -> list:
    """The strongly connected components with more than one module (Tarjan), each as sorted relative paths."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(str(c.relative_to(PKG)) for c in component))

    for v in graph:
        if v not in index:
            visit(v)
    return sorted(out)


def test_the_cycle_finder_sees_a_loop_through_a_function_local_import():
    a, b, c = PKG / "a.py", PKG / "b.py", PKG / "c.py"
    assert cycles({a: {b}, b: {a}, c: {a}}) == [["a.py", "b.py"]]
    graph = import_graph()
    assert PKG / "front" / "lower" / "__init__.py" in graph.get(PKG / "front" / "pipeline.py", ()) or \
        PKG / "front" / "lower.py" in graph.get(PKG / "front" / "pipeline.py", ())


def test_no_import_loops():
    assert cycles(import_graph()) == []
