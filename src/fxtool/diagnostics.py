"""Diagnostics as data: source spans, diagnostic records, FxError, and the text renderer used at the CLI edge."""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from .textcodec import decode_text, printable


@dataclass(frozen=True, slots=True)
class Span:
    """A location in an original source file (1-based line and column; end is exclusive)."""
    file: str
    line: int
    col: int
    end_line: int = 0
    end_col: int = 0

    def __post_init__(self):
        if self.end_line == 0:
            object.__setattr__(self, "end_line", self.line)
            object.__setattr__(self, "end_col", self.col + 1)


UNKNOWN_SPAN = Span("<unknown>", 1, 1)


@dataclass(slots=True)
class Fix:
    """A text edit that repairs a diagnostic: replace span with `replacement`. `safe`: as ruff has it, the fix
    keeps the program's meaning for everything outside the file too; an unsafe one (renaming a name the host
    application looks up: a uniform, texture, sampler, technique, pass) is applied only with --unsafe-fixes."""
    message: str
    edits: list  # list[tuple[Span, str]]
    safe: bool = True


@dataclass(slots=True)
class Diagnostic:
    code: str
    message: str
    span: Span = UNKNOWN_SPAN
    severity: str = "error"  # "error" | "warning" | "note"
    notes: list = field(default_factory=list)  # list[tuple[Span, str]]
    fix: Fix | None = None

    @property
    def file(self) -> str:
        return self.span.file

    @property
    def line(self) -> int:
        return self.span.line

    @property
    def column(self) -> int:
        return self.span.col

    def to_dict(self) -> dict:
        return {
            "code": self.code, "severity": self.severity, "message": self.message,
            "file": self.span.file, "line": self.span.line, "column": self.span.col,
            "end_line": self.span.end_line, "end_column": self.span.end_col,
        }


class FxError(Exception):
    """Raised by the library when input cannot be processed; carries the diagnostics."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics = list(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else None
        super().__init__(format_short(first) if first else "fxtool error")


def error(code: str, message: str, span: Span = UNKNOWN_SPAN, **kw) -> FxError:
    """The one way to build a one-diagnostic error: `raise error(E_UNDECLARED, "undeclared ...", span)`, the code
    a constant of fxtool/codes.py."""
    return FxError([Diagnostic(code, message, span, **kw)])


def format_short(d: Diagnostic) -> str:
    return f"{d.span.file}:{d.span.line}:{d.span.col}: {d.severity}[{d.code}]: {d.message}"


class SourceCache:
    """Maps file names to their text so diagnostics can show the offending line."""

    def __init__(self):
        self._texts: dict[str, list[str]] = {}

    def add(self, name: str, text: str) -> None:
        self._texts[name] = text.splitlines()

    def line(self, name: str, line: int) -> str | None:
        lines = self._texts.get(name)
        if lines is None:
            try:
                with open(name, "rb") as f:
                    lines = decode_text(f.read())[0].splitlines()  # as the front end read it: columns agree
            except OSError:
                lines = []
            self._texts[name] = lines
        if 1 <= line <= len(lines):
            return lines[line - 1]
        return None


def render(d: Diagnostic, sources: SourceCache | None = None, color: bool = False) -> str:
    """`file:line:col: severity[CODE]: message`, then the source line and a caret under the span."""
    sources = sources or SourceCache()
    head = printable(format_short(d))  # never a raw byte on the terminal: non-printable characters are escaped
    if color:
        c = {"error": "31", "warning": "33"}.get(d.severity, "36")
        head = (f"\x1b[1m{printable(d.span.file)}:{d.span.line}:{d.span.col}:\x1b[0m "
                f"\x1b[1;{c}m{d.severity}[{d.code}]\x1b[0m: {printable(d.message)}")
    out = [head]
    text = sources.line(d.span.file, d.span.line)
    if text is not None:
        text = text.replace("\t", " ")
        width = max(1, (d.span.end_col - d.span.col) if d.span.end_line == d.span.line else len(text) - d.span.col + 1)
        width = min(width, max(1, len(text) - d.span.col + 1))
        col = d.span.col
        if not text.isprintable():  # the caret moves with the escapes before it and widens over escaped ones
            before, under = printable(text[:col - 1]), printable(text[col - 1:col - 1 + width])
            col, width, text = len(before) + 1, max(1, len(under)), printable(text)
        gutter = f"{d.span.line:>5} | "
        out.append(gutter + text)
        out.append(" " * (len(gutter) + col - 1) + "^" + "~" * (width - 1))
    for span, msg in d.notes:
        out.append(printable(f"  note: {span.file}:{span.line}:{span.col}: {msg}"))
    return "\n".join(out)
