"""fxtool's spans and diagnostics as LSP types: ranges, locations, diagnostics with code links and related places."""
from __future__ import annotations

import os
from urllib.parse import quote, unquote, urlparse

from lsprotocol import types as T

from ..lint import registry
from ..lint.output import DOCS_URL
from .text import Lines

SEVERITY = {"error": T.DiagnosticSeverity.Error, "warning": T.DiagnosticSeverity.Warning,
            "note": T.DiagnosticSeverity.Information}


def path_of(uri: str) -> str:
    """The absolute real path of a file: URI (other schemes keep their URI as the name)."""
    u = urlparse(uri)
    if u.scheme != "file":
        return uri
    return os.path.realpath(unquote(u.path))


def uri_of(path: str) -> str:
    return "file://" + quote(path.replace(os.sep, "/")) if os.path.isabs(path) else path


class Converter:
    """Positions of the files an analysis read (their texts: the open buffers, else the files as read)."""

    def __init__(self, files: dict, encoding: str):
        self.files = files
        self.encoding = encoding
        self._lines: dict = {}

    def lines(self, path: str) -> Lines:
        if path not in self._lines:
            text = self.files.get(path)
            if text is None:
                try:
                    with open(path, encoding="utf-8", errors="replace") as f:
                        text = f.read()
                except OSError:
                    text = ""
            self._lines[path] = Lines(text, self.encoding)
        return self._lines[path]

    def range(self, path: str, line: int, col: int, end_line: int, end_col: int) -> T.Range:
        lines = self.lines(path)
        a = lines.to_lsp(line, col)
        b = lines.to_lsp(end_line, end_col) if (end_line, end_col) >= (line, col) else a
        return T.Range(T.Position(*a), T.Position(*b))

    def span_range(self, span) -> T.Range:
        return self.range(os.path.realpath(os.path.abspath(span.file)), span.line, span.col, span.end_line,
                          span.end_col)

    def location(self, path: str, line: int, col: int, end_line: int, end_col: int) -> T.Location:
        return T.Location(uri_of(path), self.range(path, line, col, end_line, end_col))

    def diagnostic(self, d, doc_path: str, anchor=None) -> T.Diagnostic:
        """`d` on the document `doc_path`; a diagnostic in another file (an include) goes on `anchor` (the
        #include line's span) with its place in the related information."""
        file = os.path.realpath(os.path.abspath(d.span.file)) if os.path.isabs(d.span.file) or \
            os.path.exists(d.span.file) else d.span.file
        related = []
        message = d.message
        if file == doc_path:
            rng = self.span_range(d.span)
        else:
            rng = self.span_range(anchor) if anchor is not None else self.range(doc_path, 1, 1, 1, 1)
            message = f"{d.span.file}:{d.span.line}:{d.span.col}: {d.message}"
            if os.path.isabs(file):
                related.append(T.DiagnosticRelatedInformation(
                    T.Location(uri_of(file), self.span_range(d.span)), "reported here"))
        for span, note in d.notes:
            if span.file and not span.file.startswith("<"):
                related.append(T.DiagnosticRelatedInformation(
                    T.Location(uri_of(os.path.realpath(os.path.abspath(span.file))), self.span_range(span)), note))
        href = T.CodeDescription(DOCS_URL.format(code=d.code)) if registry.get(d.code) else None
        return T.Diagnostic(rng, message, severity=SEVERITY.get(d.severity, T.DiagnosticSeverity.Error),
                            code=d.code, code_description=href, source="fxtool",
                            related_information=related or None)
