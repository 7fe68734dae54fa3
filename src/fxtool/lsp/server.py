"""The pygls server: document sync, debounced lint runs that a new edit makes stale, and the request handlers."""
from __future__ import annotations

import asyncio
import gc
import logging
import os
import sys
from concurrent.futures import ThreadPoolExecutor

from lsprotocol import types as T
from pygls.lsp.server import LanguageServer

from .. import __version__
from . import features
from .convert import Converter, path_of, uri_of
from .workspace import Workspace, includes_of, is_header

DEBOUNCE_S = 0.02  # edits closer together than this are linted once (keys typed are 100 ms or more apart)
TRIGGERS = [".", ":", "<", "=", " "]
FREEZE_AT_LEAST = 20_000  # objects in the oldest generation before the first gc.freeze()


class FxServer(LanguageServer):
    def __init__(self):
        super().__init__("fxtool", __version__, text_document_sync_kind=T.TextDocumentSyncKind.Incremental)
        self.ws = Workspace()
        self.pending: dict = {}  # root path -> asyncio task of its scheduled run
        # one analysis at a time, off the event loop: requests are answered from the last analysis meanwhile
        self.pool = ThreadPoolExecutor(1, thread_name_prefix="fxtool-lint")

    # ------------------------------------------------------------------ helpers
    @property
    def encoding(self) -> str:
        enc = self.workspace.position_encoding if self.workspace else None
        return str(getattr(enc, "value", enc) or "utf-16")

    def converter(self, analysis) -> Converter:
        return Converter(analysis.files if analysis else {}, self.encoding)

    def text_of(self, uri: str) -> str:
        return self.workspace.get_text_document(uri).source

    def analysis_for(self, path: str):
        """The last analysis that covers `path` (its root's), running one now when there is none."""
        root = self.ws.root_of(path)
        a = self.ws.analyses.get(root)
        if a is None or path not in a.files:
            a = self.ws.analyse(root)
        return a

    # ------------------------------------------------------------------ lint runs
    def schedule(self, path: str, delay: float = DEBOUNCE_S) -> None:
        """Lint the root of `path` after `delay`; a run already scheduled for it is cancelled (stale), and one
        that is running has its result dropped if the text changed meanwhile."""
        root = self.ws.root_of(path)
        roots = [root] + [r for r in self.ws.dependents(path) if r != root]
        for r in roots:
            old = self.pending.pop(r, None)
            if old is not None and not old.done():
                old.cancel()
            self.pending[r] = asyncio.get_running_loop().create_task(self._run(r, delay))

    async def _run(self, root: str, delay: float) -> None:
        try:
            await asyncio.sleep(delay)
            loop = asyncio.get_running_loop()
            a = await loop.run_in_executor(self.pool, self.ws.analyse, root)
        except asyncio.CancelledError:
            return
        except Exception as e:  # an analysis failure is logged, never the end of the server
            logging.getLogger("fxtool.lsp").exception("analysis of %s failed", root)
            self.window_log_message(T.LogMessageParams(T.MessageType.Error, f"fxtool: analysis failed: {e!r}"))
            return
        if self.ws.docs.get(root, a.text) != a.text:
            return  # an edit came while it ran: its own run publishes
        self.publish(a)
        _freeze_long_lived()

    def publish(self, a) -> None:
        """Diagnostics of the run for its root and for every open header it read (each from its own file)."""
        conv = self.converter(a)
        targets = [a.root] + [p for p in self.ws.docs if p != a.root and p in a.files and is_header(p)
                              and self.ws.root_of(p) == a.root]
        for path in targets:
            if path not in self.ws.docs and path != a.root:
                continue
            if path != a.root and self.ws.docs.get(path) != a.files.get(path):
                continue
            diags = []
            for d in a.result.diagnostics:
                file = os.path.realpath(os.path.abspath(d.span.file))
                if path == a.root or file == path:
                    diags.append(conv.diagnostic(d, path, _include_anchor(a, path, file)))
            doc = self.workspace.text_documents.get(uri_of(path)) if self.workspace else None
            self.text_document_publish_diagnostics(T.PublishDiagnosticsParams(
                uri_of(path), diags, version=doc.version if doc is not None else None))


def _freeze_long_lived() -> None:
    """After a run, gc.freeze() what is alive when the collector's oldest generation has grown past what was frozen
    before: the modules, the parser's tables and the cached declaration parses (front/incremental.py) live as long
    as the server, and each full collection walked them again (a fifth of a run on benchmarks/bench_lsp.py's
    effect). Collected first, so that only live objects are frozen; a model frozen so is kept once, not per run."""
    if len(gc.get_objects(generation=2)) > max(gc.get_freeze_count(), FREEZE_AT_LEAST):
        gc.collect()
        gc.freeze()


def _include_anchor(a, path: str, file: str):
    """The span of the #include line in `path` that leads to `file` (where its diagnostics are shown)."""
    from ..diagnostics import Span
    if file == path:
        return None
    name = os.path.basename(file).lower()
    text = a.files.get(path, "")
    for i, line in enumerate(text.split("\n"), 1):
        if "include" in line and any(os.path.basename(n.replace("\\", "/")).lower() == name
                                     for n in includes_of(line)):
            return Span(path, i, 1, i, len(line) + 1)
    return None


server = FxServer()


def _settings(value) -> dict:
    """The `fxtool` section of the client's settings (VS Code sends {"fxtool": {...}}; others the section)."""
    if isinstance(value, dict) and isinstance(value.get("fxtool"), dict):
        return value["fxtool"]
    return value if isinstance(value, dict) else {}


@server.feature(T.INITIALIZE)
def initialize(ls: FxServer, params: T.InitializeParams):
    folders = [path_of(f.uri) for f in params.workspace_folders or []]
    if not folders and params.root_uri:
        folders = [path_of(params.root_uri)]
    ls.ws.roots = [f for f in folders if os.path.isdir(f)]
    ls.ws.reset_configuration(_settings(params.initialization_options))


@server.feature(T.WORKSPACE_DID_CHANGE_CONFIGURATION)
async def did_change_configuration(ls: FxServer, params: T.DidChangeConfigurationParams):
    settings = _settings(params.settings) if params.settings else None
    if settings is None and _pulls_configuration(ls):  # the pull model: ask for the `fxtool` section
        try:
            (value,) = await ls.workspace_configuration_async(T.ConfigurationParams([T.ConfigurationItem(
                section="fxtool")]))
            settings = value if isinstance(value, dict) else {}
        except Exception:  # a client that cannot answer keeps the settings it gave before
            settings = None
    reconfigure(ls, settings)


def _pulls_configuration(ls: FxServer) -> bool:
    ws = ls.client_capabilities.workspace
    return bool(ws and ws.configuration)


def reconfigure(ls: FxServer, settings) -> None:
    """New settings (None: the same), configuration files read afresh, every open document linted again."""
    ls.ws.reset_configuration(settings)
    ls.ws.analyses.clear()
    for path in list(ls.ws.docs):
        ls.schedule(path, 0)


@server.feature(T.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: FxServer, params: T.DidOpenTextDocumentParams):
    path = path_of(params.text_document.uri)
    ls.ws.docs[path] = params.text_document.text
    ls.schedule(path, 0)


@server.feature(T.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: FxServer, params: T.DidChangeTextDocumentParams):
    path = path_of(params.text_document.uri)
    ls.ws.docs[path] = ls.text_of(params.text_document.uri)
    ls.schedule(path)


@server.feature(T.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: FxServer, params: T.DidSaveTextDocumentParams):
    path = path_of(params.text_document.uri)
    if os.path.basename(path) in ("fxtool.toml", "pyproject.toml", "shadertoolsconfig.json"):
        reconfigure(ls, None)


@server.feature(T.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: FxServer, params: T.DidCloseTextDocumentParams):
    path = path_of(params.text_document.uri)
    ls.ws.docs.pop(path, None)
    ls.ws.analyses.pop(path, None)
    ls.ws.pieces.pop(path, None)
    ls.text_document_publish_diagnostics(T.PublishDiagnosticsParams(params.text_document.uri, []))
    for r in ls.ws.dependents(path):  # the effects that read its buffer read the file again
        ls.schedule(r, 0)


def _where(ls: FxServer, uri: str, pos: T.Position):
    path = path_of(uri)
    a = ls.analysis_for(path)
    conv = ls.converter(a)
    line, col = conv.lines(path).from_lsp(pos.line, pos.character)
    return a, path, line, col, conv


@server.feature(T.TEXT_DOCUMENT_HOVER)
def on_hover(ls: FxServer, params: T.HoverParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    return features.hover_at(a, path, line, col, conv)


@server.feature(T.TEXT_DOCUMENT_DEFINITION)
def on_definition(ls: FxServer, params: T.DefinitionParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    return features.definition(a, path, line, col, conv)


@server.feature(T.TEXT_DOCUMENT_REFERENCES)
def on_references(ls: FxServer, params: T.ReferenceParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    return features.references(a, path, line, col, conv, params.context.include_declaration)


@server.feature(T.TEXT_DOCUMENT_DOCUMENT_HIGHLIGHT)
def on_highlight(ls: FxServer, params: T.DocumentHighlightParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    return features.highlights(a, path, line, col, conv)


@server.feature(T.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
def on_symbols(ls: FxServer, params: T.DocumentSymbolParams):
    path = path_of(params.text_document.uri)
    a = ls.analysis_for(path)
    return features.document_symbols(a, path, ls.converter(a))


@server.feature(T.TEXT_DOCUMENT_FOLDING_RANGE)
def on_folding(ls: FxServer, params: T.FoldingRangeParams):
    return features.folding(ls.text_of(params.text_document.uri))


@server.feature(T.TEXT_DOCUMENT_COMPLETION, T.CompletionOptions(trigger_characters=TRIGGERS))
def on_completion(ls: FxServer, params: T.CompletionParams):
    uri = params.text_document.uri
    path = path_of(uri)
    text = ls.text_of(uri)
    a = ls.ws.analyses.get(ls.ws.root_of(path))  # the last model: completion never waits for a run
    from .text import Lines
    line, col = Lines(text, ls.encoding).from_lsp(params.position.line, params.position.character)
    return features.completion(a, text, path, line, col)


@server.feature(T.TEXT_DOCUMENT_SIGNATURE_HELP, T.SignatureHelpOptions(trigger_characters=["(", ","]))
def on_signature_help(ls: FxServer, params: T.SignatureHelpParams):
    uri = params.text_document.uri
    path = path_of(uri)
    text = ls.text_of(uri)
    a = ls.ws.analyses.get(ls.ws.root_of(path))
    from .text import Lines
    line, col = Lines(text, ls.encoding).from_lsp(params.position.line, params.position.character)
    return features.signature_help(a, text, path, line, col)


@server.feature(T.TEXT_DOCUMENT_CODE_ACTION,
                T.CodeActionOptions(code_action_kinds=[T.CodeActionKind.QuickFix]))
def on_code_action(ls: FxServer, params: T.CodeActionParams):
    path = path_of(params.text_document.uri)
    a = ls.analysis_for(path)
    return features.code_actions(a, path, params.range, ls.converter(a), params.text_document.uri)


@server.feature(T.TEXT_DOCUMENT_PREPARE_RENAME)
def on_prepare_rename(ls: FxServer, params: T.PrepareRenameParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    try:
        occ = features.rename_target(a, path, line, col)
    except features.RenameRefused as e:
        raise _refused(e) from None
    return T.PrepareRenamePlaceholder(conv.range(path, occ.line, occ.col, occ.line, occ.end_col), occ.target.name)


@server.feature(T.TEXT_DOCUMENT_RENAME)
def on_rename(ls: FxServer, params: T.RenameParams):
    a, path, line, col, conv = _where(ls, params.text_document.uri, params.position)
    try:
        return features.rename(a, path, line, col, params.new_name, conv, params.text_document.uri)
    except features.RenameRefused as e:
        raise _refused(e) from None


def _refused(e):
    """The LSP error RequestFailed (-32803) with the reason, which clients show."""
    from pygls.exceptions import JsonRpcException
    return JsonRpcException(str(e), code=-32803)


def main() -> int:
    """Serve on standard input and output until the client exits."""
    logging.basicConfig(stream=sys.stderr, level=logging.WARNING)
    server.start_io()
    return 0



