"""C preprocessor front for effect files: runs pcpp, maps every position of its output back to file, line, column."""
from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, Span, error
# The preprocessor's diagnostic codes (docs/diagnostics.md) are defined with the run that reports them (pcpp-free,
# so the fast path imports them too) and stay importable from here.
from ..codes import E_COMMENT, W_INCLUDE_DIR
from .preprocess_run import LineMap, unterminated_comment

_DIRECTIVE_LINE = re.compile(r"^[ \t\f\v]*#", re.M)
# What pcpp changes in a source without directives: a backslash line splice (pcpp's line ends are stripped of
# trailing white space first) and its predefined macros. Such a source takes pcpp's path.
_PCPP_ONLY = re.compile(r"\\[ \t\f\v\r]*$|__(?:LINE|FILE|COUNTER|DATE|TIME|PCPP)__", re.M)


@dataclass
class Preprocessed:
    text: str                 # preprocessed text handed to the parser
    files: dict[str, str]     # every file read (name as shown in diagnostics -> original text), for carets
    pragmas: list[tuple[Span, str]]  # each #pragma line's text after 'pragma', in order (#pragma once excluded)
    # Line table: per output line its home (source index, physical line); anchors where columns diverge.
    # Empty homes = identity mapping (the fast path).
    _homes: list = field(default_factory=list, repr=False)
    _anchors: dict = field(default_factory=dict, repr=False)  # out line -> ([out cols], [(src, phys, col, width)])
    _map: LineMap | None = field(default=None, repr=False)
    _name: str = field(default="", repr=False)
    _text_lines: list | None = field(default=None, repr=False)
    warnings: list = field(default_factory=list)  # Diagnostics: W0003 (include case), W0006 (encoding), W0007
    # (the last run's, this run's) spans by (line, col, end_line, end_col), where an editor's buffer is linted
    # again and again (front.incremental.Pieces.span_reuse): equal spans of an identity map are taken over
    _span_reuse: tuple | None = field(default=None, repr=False)

    def _where(self, line: int, col: int) -> tuple[str, int, int, int]:
        """(file, line, col, width): width is 1 for a real character, the macro name's length inside an expansion."""
        if not self._homes:
            return (self._name or next(iter(self.files), "<string>")), line, col, 1
        homes = self._homes
        extra = 0
        if line < 1:
            line = 1
        elif line > len(homes):
            extra, line = line - len(homes), len(homes)
        src, phys = homes[line - 1]
        width = 1
        anchors = self._anchors.get(line)
        if anchors:
            cols, targets = anchors
            i = bisect.bisect_right(cols, col) - 1
            if i >= 0:
                src, phys, tcol, twidth = targets[i]
                if twidth:  # inside a macro expansion: everything maps to the use site
                    col, width = tcol, twidth
                else:
                    col = tcol + (col - cols[i])
        name, mline = self._map.map(src, phys)
        return name, mline + extra, col, width

    def locate(self, line: int, col: int) -> tuple[str, int, int]:
        """Map a 1-based (line, col) in `text` to (file, line, col) in the original source."""
        name, mline, mcol, _ = self._where(line, col)
        return name, mline, mcol

    def span(self, line: int, col: int, end_line: int = 0, end_col: int = 0) -> Span:
        """Map a span of `text` (end exclusive) to a diagnostics.Span in the original source."""
        if not self._homes:  # identity map (the fast path's text): no table, one lookup of the name
            return self._identity_span(line, col, end_line, end_col)
        name, sl, sc, sw = self._where(line, col)
        if not end_line or (end_line, end_col) <= (line, col):
            return Span(name, sl, sc, sl, sc + sw)
        if end_col > 1:  # map the last character, then step past it
            last = self._where(end_line, end_col - 1)
        else:
            if self._text_lines is None:
                self._text_lines = self.text.split("\n")
            prev = self._text_lines[end_line - 2] if 2 <= end_line <= len(self._text_lines) + 1 else ""
            last = self._where(end_line - 1, max(1, len(prev)))
        lname, ll, lc, lw = last
        if lname != name or (ll, lc) < (sl, sc):
            return Span(name, sl, sc, sl, sc + sw)
        return Span(name, sl, sc, ll, lc + lw)

    def reuse_spans(self, pieces) -> None:
        """Take over from the last run of `pieces` (front.incremental.Pieces) the spans of positions that kept their
        place, where `text` maps to itself (a line table changes from run to run)."""
        if not self._homes:
            self._span_reuse = pieces.span_reuse(self._name)

    def _identity_span(self, line: int, col: int, end_line: int, end_col: int) -> Span:
        """span() where `text` is the source itself: what _where's identity branch gives, without its calls."""
        if end_col > 1 or not end_line or (end_line, end_col) <= (line, col):  # what the text does not change
            if self._span_reuse is None:
                return self._plain_span(line, col, end_line, end_col)
            before, now = self._span_reuse
            key = (line, col, end_line, end_col)
            sp = before.get(key)
            if sp is None:
                sp = self._plain_span(line, col, end_line, end_col)
            now[key] = sp
            return sp
        name = self._name or next(iter(self.files), "<string>")
        if self._text_lines is None:
            self._text_lines = self.text.split("\n")
        prev = self._text_lines[end_line - 2] if 2 <= end_line <= len(self._text_lines) + 1 else ""
        ll, lc = end_line - 1, max(1, len(prev))
        if (ll, lc) < (line, col):
            return Span(name, line, col, line, col + 1)
        return Span(name, line, col, ll, lc + 1)

    def _plain_span(self, line: int, col: int, end_line: int, end_col: int) -> Span:
        name = self._name or next(iter(self.files), "<string>")
        if not end_line or (end_line, end_col) <= (line, col):
            return Span(name, line, col, line, col + 1)
        return Span(name, line, col, end_line, end_col)


def preprocess(source: str, filename: str = "<string>", defines: dict[str, str] | None = None,
               include_dirs: list[str] | None = None, fs=None, encoding: str = "auto") -> Preprocessed:
    """Preprocess effect source; raise FxError with diagnostics (never print, never leak a traceback).

    `fs` is where included files are read from (front.includefs; the real file system by default); `encoding`
    how they are decoded (source.decode_source)."""
    missing = _missing_include_dirs(include_dirs, fs)
    if not defines and not _DIRECTIVE_LINE.search(source) and not _PCPP_ONLY.search(source):
        # Fast path: nothing for a preprocessor to do, so pcpp is not even imported (CLI cold start). pcpp gives
        # the same text up to trailing white space, so the same diagnostics and positions
        # (tests/front/test_preprocess_paths.py).
        bad = unterminated_comment(source)
        if bad:
            raise error(E_COMMENT, "unterminated /* comment", Span(filename, bad[0], bad[1], bad[0], bad[1] + 2))
        return Preprocessed(source, {filename: source}, [], _name=filename, warnings=missing)
    from .pcpp_preprocessor import preprocess_with_pcpp  # pcpp on first use: the fast path never pays for it
    text, files, pragmas, homes, anchors, line_map, warnings = preprocess_with_pcpp(
        source, filename, dict(defines or {}), list(include_dirs or []), fs, encoding)
    pre = Preprocessed(text, files, pragmas, homes, anchors, line_map, filename)
    pre.warnings = missing + warnings
    return pre


def _missing_include_dirs(include_dirs, fs) -> list:
    """W0007 for each -I folder that does not exist (it is searched as an empty folder)."""
    if not include_dirs:
        return []
    if fs is None:
        from .includefs import OsFS
        fs = OsFS()
    return [Diagnostic(W_INCLUDE_DIR, f"include folder '{d}' does not exist", Span("<command line>", 1, 1),
                       "warning") for d in include_dirs if not fs.isdir(d)]
