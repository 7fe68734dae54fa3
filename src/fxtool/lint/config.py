"""Lint configuration: `[tool.fxtool.lint]` in pyproject.toml or `fxtool.toml`, found upward from a file."""
from __future__ import annotations

import fnmatch
import os
import re
from dataclasses import dataclass, field

from ..diagnostics import FxError, Span, error
from ..proc.spaces import DEFAULT_SPACES
from ..codes import E_CONFIG


DEFAULT_STEMS = ("pos", "position", "normal", "tangent", "binormal", "bitangent", "light", "view", "eye", "dir",
                 "direction", "halfway", "half")
DEFAULT_EXCLUDE = (".git", ".hg", ".svn", "__pycache__", ".venv", "venv", "node_modules", "build", "dist")
EXTENSIONS = (".fx", ".fxh", ".hlsl")

_KEYS = {"select", "ignore", "extend-select", "per-file-ignores", "exclude", "extend-exclude", "spaces",
         "vector-stems", "extend-vector-stems", "encoding"}
# Source keys: every command reads them as if given first with -I / -D (the command line's come after them).
SOURCE_KEYS = ("include", "defines")
_KEYS |= set(SOURCE_KEYS)


@dataclass
class Config:
    root: str | None = None  # folder of the config file (patterns are relative to it)
    path: str | None = None
    select: list = field(default_factory=lambda: ["ALL"])
    ignore: list = field(default_factory=list)
    extend_select: list = field(default_factory=list)
    per_file_ignores: dict = field(default_factory=dict)  # glob -> [codes]
    exclude: list = field(default_factory=lambda: list(DEFAULT_EXCLUDE))
    spaces: tuple = DEFAULT_SPACES
    vector_stems: tuple = DEFAULT_STEMS
    encoding: str = "auto"  # how files are decoded: auto, utf-8 or cp1252 (source.decode_source); --encoding wins
    include: list = field(default_factory=list)  # `include`: absolute folders, before the command line's -I
    defines: dict = field(default_factory=dict)  # `defines`: NAME -> value, the command line's -D over them

    def ignored_for(self, path: str) -> list:
        """Codes ignored for this file by per-file-ignores."""
        rel = self.relative(path)
        out = []
        for pattern, codes in self.per_file_ignores.items():
            if matches_pattern(rel, pattern):
                out.extend(codes)
        return out

    def relative(self, path: str) -> str:
        p = os.path.abspath(path)
        if self.root:
            try:
                return os.path.relpath(p, self.root).replace(os.sep, "/")
            except ValueError:
                pass
        return path.replace(os.sep, "/")

    def excluded(self, path: str) -> bool:
        rel = self.relative(path)
        return any(matches_pattern(rel, pat) for pat in self.exclude)


def matches_pattern(rel: str, pattern: str) -> bool:
    """gitignore-style: a pattern without '/' matches any path component; with '/', the path from the root;
    a trailing '/' matches folders (here: any leading component); `**` spans folders."""
    pat = pattern.strip()
    if not pat or pat.startswith("#"):
        return False
    parts = rel.split("/")
    if pat.endswith("/"):
        pat = pat.rstrip("/")
        if "/" not in pat:
            return any(fnmatch.fnmatchcase(p, pat) for p in parts[:-1]) or fnmatch.fnmatchcase(rel, pat)
    if "/" not in pat:
        return any(fnmatch.fnmatchcase(p, pat) for p in parts)
    pat = pat.lstrip("/")
    rx = re.escape(pat).replace(r"\*\*/", "(?:.*/)?").replace(r"\*\*", ".*").replace(r"\*", "[^/]*") \
        .replace(r"\?", "[^/]")
    return re.fullmatch(rx + "(?:/.*)?", rel) is not None


def _codes(v, key, path) -> list:
    if isinstance(v, str):
        v = [v]
    if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
        raise _bad(path, f"'{key}' must be a list of rule codes")
    return [x.strip().upper() for x in v]


def _bad(path, msg) -> FxError:
    return error(E_CONFIG, f"invalid lint configuration: {msg}", Span(path, 1, 1))


def _table(path: str) -> dict | None:
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError:
        return None
    pyproject = os.path.basename(path) == "pyproject.toml"
    if pyproject and b"fxtool" not in raw:
        return None  # no [tool.fxtool] table: not read as TOML (tomllib costs start-up time), as when it has none
    from ..tomlfile import TOMLDecodeError, loads
    try:
        data = loads(raw.decode("utf-8"))
    except (TOMLDecodeError, UnicodeDecodeError) as e:
        raise _bad(path, str(e)) from None
    if pyproject:
        t = data.get("tool", {}).get("fxtool", {})
        if not isinstance(t, dict):
            return None
        source = {k: t[k] for k in SOURCE_KEYS if k in t}  # [tool.fxtool] include / defines
        return {**t["lint"], **source} if isinstance(t.get("lint"), dict) else (source or None)
    if isinstance(data.get("lint"), dict):
        return {**data["lint"], **{k: data[k] for k in SOURCE_KEYS if k in data}}
    return data


def find_config(start: str) -> str | None:
    """The nearest fxtool.toml, or pyproject.toml with [tool.fxtool.lint], at or above `start`."""
    d = os.path.abspath(start if os.path.isdir(start) else os.path.dirname(os.path.abspath(start)))
    while True:
        for name in ("fxtool.toml", "pyproject.toml"):
            p = os.path.join(d, name)
            if os.path.isfile(p) and _table(p) is not None:
                return p
        parent = os.path.dirname(d)
        if parent == d:
            return None
        d = parent


def load_config(path: str | None) -> Config:
    if path is None:
        return Config()
    t = _table(path)
    cfg = Config(root=os.path.dirname(os.path.abspath(path)), path=path)
    if t is None:
        return cfg
    unknown = set(t) - _KEYS
    if unknown:
        raise _bad(path, f"unknown key '{sorted(unknown)[0]}'")
    if "select" in t:
        cfg.select = _codes(t["select"], "select", path)
    cfg.ignore = _codes(t.get("ignore", []), "ignore", path)
    cfg.extend_select = _codes(t.get("extend-select", []), "extend-select", path)
    pfi = t.get("per-file-ignores", {})
    if not isinstance(pfi, dict):
        raise _bad(path, "'per-file-ignores' must be a table of glob = [codes]")
    cfg.per_file_ignores = {k: _codes(v, f"per-file-ignores.{k}", path) for k, v in pfi.items()}
    for key in ("exclude", "extend-exclude", "spaces", "vector-stems", "extend-vector-stems"):
        v = t.get(key)
        if v is not None and (not isinstance(v, list) or not all(isinstance(x, str) for x in v)):
            raise _bad(path, f"'{key}' must be a list of strings")
    if "exclude" in t:
        cfg.exclude = list(t["exclude"])
    cfg.exclude += list(t.get("extend-exclude", []))
    if "spaces" in t:
        cfg.spaces = tuple(s.lower() for s in t["spaces"])
    if "vector-stems" in t:
        cfg.vector_stems = tuple(s.lower() for s in t["vector-stems"])
    cfg.vector_stems += tuple(s.lower() for s in t.get("extend-vector-stems", []))
    if "encoding" in t:
        from ..textcodec import ENCODINGS
        if t["encoding"] not in ENCODINGS:
            raise _bad(path, f"'encoding' must be one of {', '.join(ENCODINGS)}")
        cfg.encoding = t["encoding"]
    _source_keys(t, cfg, path)
    return cfg


def _source_keys(t: dict, cfg: Config, path: str) -> None:
    """`include = ["dir", ...]` (relative to the configuration's folder) and `defines = { NAME = "value" }`."""
    inc = t.get("include", [])
    if not isinstance(inc, list) or not all(isinstance(x, str) for x in inc):
        raise _bad(path, "'include' must be a list of folders")
    cfg.include = [os.path.normpath(os.path.join(cfg.root, d)) for d in inc]
    defs = t.get("defines", {})
    if not isinstance(defs, dict) or not all(isinstance(v, (str, int, float)) and not isinstance(v, bool)
                                             for v in defs.values()):
        raise _bad(path, "'defines' must be a table of NAME = \"value\"")
    cfg.defines = {k: str(v) for k, v in defs.items()}


def with_sources(cfg, defines: dict, include_dirs: list) -> tuple:
    """(defines, include folders) of a command: the configuration's first, the command line's after (its -D wins
    over a configured value); idempotent, so a result passed through again is unchanged."""
    include = list(getattr(cfg, "include", []) or [])
    return ({**(getattr(cfg, "defines", None) or {}), **(defines or {})},
            include + [d for d in include_dirs or [] if d not in include])


class ConfigCache:
    """One Config per config file, looked up per linted file; the command line's --exclude replaces each one's
    `exclude`, its --extend-exclude adds to it."""

    def __init__(self, explicit: str | None = None, exclude: list | None = None, extend_exclude=()):
        self.explicit = explicit
        self.exclude, self.extend_exclude = exclude, list(extend_exclude)
        self._by_path: dict = {}

    def for_file(self, path: str) -> Config:
        p = self.explicit or find_config(path)
        if p not in self._by_path:
            cfg = load_config(p)
            if self.exclude is not None:
                cfg.exclude = list(self.exclude)
            cfg.exclude += self.extend_exclude
            self._by_path[p] = cfg
        return self._by_path[p]


def collect_files(paths, cache: ConfigCache) -> list:
    """Files to lint: explicit files always; folders walked for *.fx, *.fxh, *.hlsl minus excludes."""
    out = []
    for p in paths:
        if os.path.isdir(p):
            for dirpath, dirnames, filenames in os.walk(p):
                cfg = cache.for_file(os.path.join(dirpath, "x.fx"))
                dirnames[:] = sorted(d for d in dirnames if not cfg.excluded(os.path.join(dirpath, d) + "/x")
                                     and not cfg.excluded(os.path.join(dirpath, d)))
                for f in sorted(filenames):
                    full = os.path.join(dirpath, f)
                    if f.lower().endswith(EXTENSIONS) and not cfg.excluded(full):
                        out.append(full)
        else:
            out.append(p)
    return out
