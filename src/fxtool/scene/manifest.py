"""The scene manifest (TOML): read, validate and resolve it; every error is a diagnostic at its TOML line."""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..diagnostics import Span, error
from .uptodate import match_files
from ..codes import E_FIXED, M_DEFINE, M_EXCLUDE, M_KEY, M_PATH, M_SYNTAX, M_TARGET

GLSL_TARGETS = ("110", "120", "330", "100es", "300es")
TARGETS = GLSL_TARGETS + ("numpy",)

# Diagnostic codes of manifests (docs/diagnostics.md).
M_UNIFORM = E_FIXED  # a fixed uniform value that is not a number, a bool or a list of numbers

SCENE_KEYS = {"targets", "out", "include_dirs", "defines"}
EFFECT_KEYS = {"path", "techniques", "passes", "defines", "exclude", "uniforms"}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass
class Entry:
    """One `[[effect]]` table: a selection of passes of the files its path matches."""
    index: int  # 0-based position among the [[effect]] tables
    pattern: str
    files: list  # absolute paths, sorted
    techniques: tuple  # globs
    passes: tuple  # globs
    axes: dict  # define name -> tuple of values (str, or None for "not defined"); scene defines included
    excludes: list  # list[dict name -> value]
    uniforms: dict  # name -> number | bool | list of numbers
    span: Span  # the [[effect]] header
    uniform_spans: dict = field(default_factory=dict)  # name -> Span of the uniforms key
    techniques_span: Span = None  # the techniques key where the manifest gives one (E0910)
    passes_span: Span = None


@dataclass
class Manifest:
    path: str  # absolute
    root: str  # its folder
    targets: tuple
    out: str  # absolute
    include_dirs: list  # absolute
    entries: list
    text: str = ""

    def rel(self, path: str) -> str:
        """A path as the report shows it: relative to the manifest's folder."""
        return os.path.relpath(path, self.root).replace(os.sep, "/")


class _Lines:
    """Finds the TOML line of a table or key (tomllib gives values, not positions)."""
    _HEADER = re.compile(r"\s*(\[\[?)\s*([A-Za-z0-9_.\"' -]+?)\s*\]\]?")
    _KEY = re.compile(r"\s*([A-Za-z0-9_\"'-]+)\s*=")

    def __init__(self, path: str, text: str):
        self.path = path
        self.tables: list = []  # (table name, occurrence, line) in order
        self.keys: dict = {}  # (table name, occurrence, key) -> (line, col)
        seen: dict = {}
        cur = ("", 0)
        for i, line in enumerate(text.splitlines(), 1):
            m = self._HEADER.match(line)
            if m and not line.lstrip().startswith("#"):
                name = m.group(2).strip().strip("\"'")
                occ = seen.get(name, -1) + 1 if m.group(1) == "[[" else 0
                seen[name] = occ
                cur = (name, occ)
                self.tables.append((name, occ, i))
                continue
            k = self._KEY.match(line)
            if k:
                self.keys.setdefault((cur[0], cur[1], k.group(1).strip("\"'")), (i, k.start(1) + 1))

    def table(self, name: str, occ: int = 0) -> Span:
        for n, o, line in self.tables:
            if n == name and o == occ:
                return Span(self.path, line, 1)
        return Span(self.path, 1, 1)

    def key(self, table: str, occ: int, key: str) -> Span:
        at = self.keys.get((table, occ, key))
        if at is None:
            return self.table(table, occ)
        return Span(self.path, at[0], at[1], at[0], at[1] + len(key))


def _define_value(v, where: Span, name: str):
    """A define's value as the preprocessor gets it: a string, or None for `false` (not defined)."""
    if v is False:
        return None
    if v is True:
        return "1"
    if isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, str):
        if "\n" in v:
            raise error(M_DEFINE, f"define '{name}': a value cannot span lines", where)
        return v
    raise error(M_DEFINE, f"define '{name}': expected a string, a number, false, or a list of those, "
                          f"not {type(v).__name__}", where)


def _defines(table, where: Span) -> dict:
    if not isinstance(table, dict):
        raise error(M_KEY, "'defines' must be a table (defines = { NAME = \"1\" })", where)
    out = {}
    for name, v in table.items():
        if not _NAME.match(name):
            raise error(M_DEFINE, f"'{name}' is not a macro name", where)
        vals = v if isinstance(v, list) else [v]
        if not vals:
            raise error(M_DEFINE, f"define '{name}': an empty list gives no variant", where)
        axis = tuple(_define_value(x, where, name) for x in vals)
        if len(set(axis)) != len(axis):
            raise error(M_DEFINE, f"define '{name}': a value is listed twice", where)
        out[name] = axis
    return out


def _strings(v, what: str, where: Span) -> tuple:
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v) or not v:
        raise error(M_KEY, f"'{what}' must be a non-empty list of strings", where)
    return tuple(v)


def _uniform(name, v, where: Span):
    def num(x):
        return isinstance(x, (int, float, bool))
    if num(v) or (isinstance(v, list) and v and (all(num(x) for x in v) or
                                                  all(isinstance(r, list) and r and all(num(x) for x in r)
                                                      for r in v))):
        return v
    raise error(M_UNIFORM, f"uniform '{name}': expected a number, a bool, or a list of numbers "
                           "(a list of rows for a matrix)", where)


def parse(text: str, path: str) -> Manifest:
    """A manifest from its text; `path` (absolute) names it in diagnostics and anchors relative paths."""
    from ..tomlfile import TOMLDecodeError, loads
    try:
        data = loads(text)
    except TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        last = text.splitlines() or [""]
        line, col = (int(m.group(1)), int(m.group(2))) if m else (len(last), len(last[-1]) + 1)
        msg = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", str(e)) or "invalid TOML"
        raise error(M_SYNTAX, f"invalid TOML: {msg}", Span(path, line, col)) from None
    lines = _Lines(path, text)
    root = os.path.dirname(path)
    for k in data:
        if k not in ("scene", "effect"):
            raise error(M_KEY, f"unknown table '{k}' (expected [scene] and [[effect]])", lines.key("", 0, k)
                        if ("", 0, k) in lines.keys else lines.table(k))
    scene = data.get("scene")
    if not isinstance(scene, dict):
        raise error(M_KEY, "the manifest needs a [scene] table", Span(path, 1, 1))
    for k in scene:
        if k not in SCENE_KEYS:
            raise error(M_KEY, f"unknown key '{k}' in [scene] (expected {', '.join(sorted(SCENE_KEYS))})",
                        lines.key("scene", 0, k))
    targets = _strings(scene.get("targets", ["330"]), "targets", lines.key("scene", 0, "targets"))
    for t in targets:
        if t not in TARGETS:
            raise error(M_TARGET, f"unknown target '{t}' (expected one of {', '.join(TARGETS)})",
                        lines.key("scene", 0, "targets"))
    targets = tuple(dict.fromkeys(targets))
    out = scene.get("out", "build/shaders")
    if not isinstance(out, str) or not out:
        raise error(M_KEY, "'out' must be a folder name", lines.key("scene", 0, "out"))
    idirs = scene.get("include_dirs", [])
    if not isinstance(idirs, list) or not all(isinstance(d, str) for d in idirs):
        raise error(M_KEY, "'include_dirs' must be a list of folders", lines.key("scene", 0, "include_dirs"))
    scene_defines = _defines(scene.get("defines", {}), lines.key("scene", 0, "defines"))
    effects = data.get("effect", [])
    if not isinstance(effects, list) or not effects:
        raise error(M_KEY, "the manifest lists no [[effect]]", lines.table("scene"))
    entries = []
    for i, e in enumerate(effects):
        entries.append(_entry(i, e, lines, root, scene_defines))
    return Manifest(path, root, targets, os.path.normpath(os.path.join(root, out)),
                    [os.path.normpath(os.path.join(root, d)) for d in idirs], entries, text)


def _entry(i: int, e: dict, lines: _Lines, root: str, scene_defines: dict) -> Entry:
    head = lines.table("effect", i)

    def at(k):
        return lines.key("effect", i, k)
    for k in e:
        if k not in EFFECT_KEYS:
            raise error(M_KEY, f"unknown key '{k}' in [[effect]] (expected {', '.join(sorted(EFFECT_KEYS))})", at(k))
    pattern = e.get("path")
    if not isinstance(pattern, str) or not pattern:
        raise error(M_KEY, "[[effect]] needs a 'path' (a file or a glob such as \"fx/**/*.fx\")", head)
    full = os.path.normpath(os.path.join(root, pattern))
    if os.path.relpath(full, root).startswith(".."):
        raise error(M_PATH, f"'{pattern}' lies outside the manifest's folder", at("path"))
    files = match_files(root, pattern)
    if not files:
        raise error(M_PATH, f"'{pattern}' matches no file", at("path"))
    axes = dict(scene_defines)
    axes.update(_defines(e.get("defines", {}), at("defines")))
    excludes = e.get("exclude", [])
    if isinstance(excludes, dict):
        excludes = [excludes]
    if not isinstance(excludes, list) or not all(isinstance(x, dict) and x for x in excludes):
        raise error(M_EXCLUDE, "'exclude' must be a list of tables ({ NAME = value, ... })", at("exclude"))
    ex_out = []
    for x in excludes:
        rule = {}
        for name, v in x.items():
            if name not in axes:
                raise error(M_EXCLUDE, f"exclude names '{name}', which is not a define of this entry", at("exclude"))
            val = _define_value(v, at("exclude"), name)
            if val not in axes[name]:
                shown = ", ".join("false" if a is None else repr(a) for a in axes[name])
                raise error(M_EXCLUDE, f"exclude: {name} = {v!r} is not one of its values ({shown})", at("exclude"))
            rule[name] = val
        ex_out.append(rule)
    uniforms = e.get("uniforms", {})
    if not isinstance(uniforms, dict):
        raise error(M_KEY, "'uniforms' must be a table (uniforms = { name = value })", at("uniforms"))
    for name, v in uniforms.items():
        if not _NAME.match(name):
            raise error(M_UNIFORM, f"'{name}' is not a uniform name", at("uniforms"))
        _uniform(name, v, at("uniforms"))
    return Entry(i, pattern, files, _strings(e.get("techniques", ["*"]), "techniques", at("techniques")),
                 _strings(e.get("passes", ["*"]), "passes", at("passes")), axes, ex_out, dict(uniforms), head,
                 {n: at("uniforms") for n in uniforms}, at("techniques") if "techniques" in e else None,
                 at("passes") if "passes" in e else None)


def load(path: str) -> Manifest:
    path = os.path.abspath(path)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise error(M_SYNTAX, f"cannot read manifest: {e.strerror or e}", Span(path, 1, 1)) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise error(M_SYNTAX, "the manifest is not UTF-8", Span(path, 1, 1)) from None
    return parse(text, path)
