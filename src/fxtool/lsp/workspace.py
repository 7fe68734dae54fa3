"""The server's documents and how each is analysed: configuration, open buffers as includes, headers via effects."""
from __future__ import annotations

import json
import os
import re
import threading
from dataclasses import dataclass, field
from functools import cached_property, partial

from ..front.includefs import OsFS
from ..lint import engine
from ..lint.config import ConfigCache, EXTENSIONS

SHADERTOOLS = "shadertoolsconfig.json"
MAX_DOCUMENT_BYTES = 4_000_000  # a 2,000-line effect is ~80 kB; linting 4 MB takes minutes
HEADER_EXTENSIONS = (".fxh", ".h", ".hlsli", ".inc")
_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*[<"]([^">\n]+)[">]', re.M)


@dataclass
class ShaderToolsConfig:
    """HLSL Tools' shadertoolsconfig.json: defines, include folders (absolute) and virtual folder -> real folder."""
    path: str | None = None
    defines: dict = field(default_factory=dict)
    include: list = field(default_factory=list)
    virtual: dict = field(default_factory=dict)


def find_shadertools(folder: str) -> str | None:
    """The shadertoolsconfig.json in `folder` or the nearest parent that has one."""
    d = os.path.abspath(folder)
    while True:
        p = os.path.join(d, SHADERTOOLS)
        if os.path.isfile(p):
            return p
        parent = os.path.dirname(d)
        if parent == d:
            return None
        d = parent


def load_shadertools(path: str | None) -> ShaderToolsConfig:
    """Its three keys; a file that is not a JSON object, or keys of the wrong shape, are ignored (an editor's
    configuration must not stop analysis), as HLSL Tools ignores them."""
    if path is None:
        return ShaderToolsConfig()
    try:
        with open(path, encoding="utf-8-sig") as f:
            data = json.load(f)
    except (OSError, ValueError):
        return ShaderToolsConfig(path)
    if not isinstance(data, dict):
        return ShaderToolsConfig(path)
    root = os.path.dirname(path)
    defs = data.get("hlsl.preprocessorDefinitions") or {}
    inc = data.get("hlsl.additionalIncludeDirectories") or []
    virt = data.get("hlsl.virtualDirectoryMappings") or {}
    return ShaderToolsConfig(
        path,
        {str(k): str(v) for k, v in defs.items()} if isinstance(defs, dict) else {},
        [os.path.normpath(os.path.join(root, d)) for d in inc if isinstance(d, str)] if isinstance(inc, list) else [],
        {"/" + k.replace("\\", "/").strip("/"): os.path.normpath(os.path.join(root, v))
         for k, v in virt.items() if isinstance(k, str) and isinstance(v, str) and k.strip("/\\")}
        if isinstance(virt, dict) else {})


class OverlayFS(OsFS):
    """The real file system with the editor's unsaved buffers over it, and shadertoolsconfig's virtual folders:
    an include of `/Virtual/x.fxh` is read from the real folder `/Virtual` maps to."""

    def __init__(self, buffers: dict, virtual: dict):
        self.buffers = buffers  # absolute path -> text
        self.virtual = virtual

    def _map(self, path: str) -> str:
        p = path.replace("\\", "/")
        for prefix, real in self.virtual.items():
            if p == prefix or p.startswith(prefix + "/"):
                return os.path.join(real, p[len(prefix):].lstrip("/"))
        return path

    def realpath(self, path: str) -> str:
        return os.path.realpath(self._map(path))

    def isfile(self, path: str) -> bool:
        p = self._map(path)
        return os.path.realpath(p) in self.buffers or os.path.isfile(p)

    def read_bytes(self, path: str) -> bytes:
        p = os.path.realpath(self._map(path))
        if p in self.buffers:
            return self.buffers[p].encode("utf-8")
        return super().read_bytes(p)


@dataclass
class Analysis:
    """One lint run of a root effect: its result, the model (None when nothing lowered) and what it read."""
    root: str
    text: str
    result: engine.FileResult
    effect: object = None
    files: dict = field(default_factory=dict)  # absolute path -> text, every file of the run
    cfg: object = None

    @cached_property
    def index(self):
        from .index import Index
        return Index(self.effect, self.files)

    @cached_property
    def context(self):
        """The lint rules' Context of the model: its space and range analyses, computed once on first use."""
        from ..lint.context import Context
        return Context(self.effect, self.root, self.cfg)

    def space_of(self, var, node=None) -> str | None:
        """The space of a vector: where the analysis saw the expression, else inferred for the variable, else
        the one its name's suffix declares."""
        from ..proc.spaces import name_space
        if self.effect is None:
            return None
        try:
            result = self.context.spaces
        except Exception:  # an analysis failure costs the hover line, never the request
            result = None
        if result is not None:
            if node is not None and id(node) in result.space_of:
                return result.space_of[id(node)]
            inferred = result.inferred.get(id(var))
            if inferred is not None and inferred[1]:
                return inferred[1]
        return name_space(var.name, self.cfg.spaces) if self.cfg else name_space(var.name)

    def range_of(self, node):
        if node is None or self.effect is None:
            return None
        try:
            return self.context.ranges.ranges.get(id(node))
        except Exception:
            return None

    @cached_property
    def d3d9_registers(self) -> dict:
        """Uniform or sampler name -> the reflection's `d3d9_registers` of it (proc/reflect.py: per shader entry
        that reads it, the registers fxc allocates), computed on first use; empty where reflection fails."""
        from ..proc.reflect import effect_to_dict
        if self.effect is None:
            return {}
        try:
            d = effect_to_dict(self.effect)
        except Exception:  # a model lint recovered past may not reflect: the hover says less, never fails
            return {}
        return {r["name"]: r.get("d3d9_registers", []) for r in d["uniforms"] + d["samplers"]}

    def glsl_name(self, var) -> str:
        """The name `fxtool glsl` gives a global (kept unless GLSL reserves it)."""
        from ..proc.namer import Namer, identifiers
        return Namer("glsl", identifiers(self.effect)).fresh(var.name)


def is_header(path: str) -> bool:
    return path.lower().endswith(HEADER_EXTENSIONS)


def includes_of(text: str) -> list:
    """The names a text #includes (unresolved)."""
    return [m.group(1).strip() for m in _INCLUDE.finditer(text)]


class Workspace:
    """Open documents (path -> text), settings from the client, and the last analysis of each root effect."""

    def __init__(self):
        self.docs: dict = {}  # absolute real path -> text
        self.roots: list = []  # workspace folders
        self.settings: dict = {}  # the client's `fxtool` settings: include, defines, select, ignore, config,
        # maxDocumentBytes, incremental
        self.analyses: dict = {}  # root path -> Analysis
        self.pieces: dict = {}  # root path -> front.incremental.Pieces: its declarations' parses, for the next run
        self._configs = ConfigCache()
        self._lock = threading.RLock()
        self._scanned: dict = {}  # header -> the workspace effect found to include it (or itself)

    def reset_configuration(self, settings: dict | None = None) -> None:
        """workspace/didChangeConfiguration: new settings, and configuration files read afresh."""
        if settings is not None:
            self.settings = settings
        self._configs = ConfigCache(self.settings.get("config") or None)
        self._scanned.clear()

    # ------------------------------------------------------------------ what a document is analysed as
    def root_of(self, path: str) -> str:
        """The effect a document is analysed as part of: itself, unless it is a header included by the first
        open effect that includes it, else by an effect in the workspace folders that includes it."""
        if not is_header(path):
            return path
        for other, a in list(self.analyses.items()):
            if other != path and other in self.docs and path in a.files:
                return other
        if path in self._scanned:
            return self._scanned[path]
        self._scanned[path] = found = self._scan_for_includer(path)
        return found

    def _scan_for_includer(self, path: str) -> str:
        """An effect in the workspace folders whose analysis reads `path`, else `path` (once per header: the
        walk is remembered until the configuration changes)."""
        name = os.path.basename(path).lower()
        for folder in self.roots:
            for dirpath, dirnames, filenames in os.walk(folder):
                dirnames[:] = [d for d in dirnames if not d.startswith(".") and d not in ("node_modules", ".venv")]
                for f in sorted(filenames):
                    if not f.lower().endswith(EXTENSIONS) or is_header(f):
                        continue
                    full = os.path.join(dirpath, f)
                    try:
                        with open(full, encoding="utf-8", errors="replace") as fh:
                            text = fh.read(1 << 20)
                    except OSError:
                        continue
                    if any(os.path.basename(n.replace("\\", "/")).lower() == name for n in includes_of(text)):
                        a = self.analyse(full)
                        if path in a.files:
                            return full
        return path

    def dependents(self, path: str) -> list:
        """Open effects whose last analysis read `path` (a header), to lint again when it changes."""
        return [r for r, a in self.analyses.items() if r != path and r in self.docs and path in a.files]

    # ------------------------------------------------------------------ running lint
    def max_bytes(self) -> int:
        """The largest document analysed (the client's `maxDocumentBytes`, else MAX_DOCUMENT_BYTES)."""
        v = self.settings.get("maxDocumentBytes")
        return v if isinstance(v, int) and not isinstance(v, bool) and v > 0 else MAX_DOCUMENT_BYTES

    def options(self, path: str):
        """(lint Config, engine.Options, OverlayFS) for a root effect: fxtool.toml / pyproject configuration
        (include, defines), shadertoolsconfig.json, then the client's settings over both."""
        cfg = self._configs.for_file(path)
        st = load_shadertools(find_shadertools(os.path.dirname(path)))
        s = self.settings
        defines = {**st.defines, **{str(k): str(v) for k, v in (s.get("defines") or {}).items()}}
        include = st.include + [os.path.abspath(d) for d in s.get("include") or [] if isinstance(d, str)]
        opts = engine.Options(select=list(s.get("select") or []), ignore=list(s.get("ignore") or []),
                              defines=defines, include_dirs=include)
        return cfg, opts, OverlayFS(self.docs, st.virtual)

    def _loader(self, root: str):
        """How a run of `root` loads its model: from its cached declaration parses (front/incremental.py) and the
        last runs' lowerings (front/lower/reuse.py), unless the client's `incremental` setting is false (then
        `fxtool.loads` itself, a whole parse and lowering each run). reuse.py puts a changed body into the last
        run's Function, which a request answered from the last analysis meanwhile may see: the edit that made the
        body is already in the client's buffer."""
        if self.settings.get("incremental", True) is False:
            self.pieces.pop(root, None)
            return None
        from ..front.incremental import Pieces
        pieces = self.pieces.get(root)
        if pieces is None:
            pieces = self.pieces[root] = Pieces()
        from .. import loads
        return partial(loads, pieces=pieces)

    def analyse(self, root: str) -> Analysis:
        """Lint `root` from its buffer (or the file) as `fxtool lint` lints it, the open buffers as includes; one
        run at a time, whichever thread asks (the front end's parser is shared)."""
        with self._lock:
            return self._analyse(root)

    def _analyse(self, root: str) -> Analysis:
        text = self.docs.get(root)
        cfg, opts, fs = self.options(root)
        if text is None:
            try:
                text = engine.read_text(root, engine.encoding_for(cfg, opts))
            except Exception as e:  # an unreadable file analyses as an empty one with its diagnostics
                from ..diagnostics import FxError
                res = engine.FileResult(root, e.diagnostics if isinstance(e, FxError) else [], failed=True)
                return Analysis(root, "", res, cfg=cfg)
        loaded: list = []
        limit = self.max_bytes()
        if len(text) > limit // 4 and len(text.encode("utf-8", "surrogatepass")) > limit:
            from ..codes import W_LSP_TOO_LARGE
            from ..diagnostics import Diagnostic, Span
            d = Diagnostic(W_LSP_TOO_LARGE, f"document of {len(text.encode('utf-8', 'surrogatepass')) / 1e6:.1f} MB "
                           f"is larger than the {limit / 1e6:g} MB the server analyses (fxtool.maxDocumentBytes)",
                           Span(root, 1, 1), "warning")
            a = Analysis(root, text, engine.FileResult(root, [d], text=text), None, {root: text}, cfg)
            self.analyses[root] = a
            return a
        res = engine.lint_text(text, root, cfg, opts, fs, loaded, load=self._loader(root))
        effect = loaded[0] if loaded else None
        files = {root: text}
        if effect is not None:
            for name, t in (effect.files or {}).items():
                if isinstance(t, str):
                    files.setdefault(os.path.realpath(os.path.abspath(name)), t)
        a = Analysis(root, text, res, effect, files, cfg)
        if len(loaded) > 1:
            a.context = loaded[1]  # the rules' Context: its space and range analyses are the ones hovers show
        self.analyses[root] = a
        return a

