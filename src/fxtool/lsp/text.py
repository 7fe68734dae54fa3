"""A document's lines: fxtool's 1-based character columns to LSP's 0-based UTF-16 positions, words, brace blocks."""
from __future__ import annotations

import re

_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def blank_comments(text: str) -> str:
    """`text` with its comments blanked out (newlines kept, so positions stay where they were)."""
    text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group()), text, flags=re.S)
    return re.sub(r"//[^\n]*", lambda m: " " * len(m.group()), text)


def _units(ch: str, encoding: str) -> int:
    """Code units of one character in the negotiated position encoding (utf-8, utf-16 or utf-32)."""
    if encoding == "utf-32":
        return 1
    if encoding == "utf-8":
        return len(ch.encode("utf-8", "surrogatepass"))
    return 2 if ord(ch) > 0xFFFF else 1


class Lines:
    """The text split into lines (fxtool's columns count characters; LSP's count code units of the position
    encoding negotiated with the client, UTF-16 unless it offers another)."""

    def __init__(self, text: str, encoding: str = "utf-16"):
        self.text = text
        self.lines = text.split("\n")
        self.encoding = encoding

    def line(self, line1: int) -> str:
        return self.lines[line1 - 1] if 1 <= line1 <= len(self.lines) else ""

    def to_lsp(self, line1: int, col1: int) -> tuple:
        """(line, character) of LSP for fxtool's (line, column), clamped into the document."""
        line1 = min(max(line1, 1), max(len(self.lines), 1))
        s = self.line(line1)
        col0 = min(max(col1 - 1, 0), len(s))
        if self.encoding != "utf-32" and not s.isascii():
            return line1 - 1, sum(_units(ch, self.encoding) for ch in s[:col0])
        return line1 - 1, col0

    def from_lsp(self, line0: int, char: int) -> tuple:
        """fxtool's (line, column) of an LSP position."""
        s = self.line(line0 + 1)
        if self.encoding != "utf-32" and not s.isascii():
            units, i = 0, 0
            while i < len(s) and units < char:
                units += _units(s[i], self.encoding)
                i += 1
            return line0 + 1, i + 1
        return line0 + 1, min(char, len(s)) + 1

    def word_at(self, line1: int, col1: int):
        """(word, start column, end column exclusive) of the identifier at or just before the position, or None."""
        s = self.line(line1)
        for m in _WORD.finditer(s):
            if m.start() + 1 <= col1 <= m.end() + 1:
                return m.group(), m.start() + 1, m.end() + 1
        return None

    def offset(self, line1: int, col1: int) -> int:
        return sum(len(x) + 1 for x in self.lines[:line1 - 1]) + col1 - 1

    def position(self, offset: int) -> tuple:
        line = self.text.count("\n", 0, offset) + 1
        return line, offset - (self.text.rfind("\n", 0, offset) + 1) + 1

    def block_end(self, line1: int, col1: int, stop: str = ""):
        """(line, column after) of the `}` closing the first `{` at or after the position, comments and strings
        skipped; None when there is none, or a character of `stop` (`;`) comes first (a declaration)."""
        t, i, depth = self.text, self.offset(line1, col1), 0
        n = len(t)
        while i < n:
            c = t[i]
            if c == "/" and t.startswith("//", i):
                j = t.find("\n", i)
                i = n if j < 0 else j
            elif c == "/" and t.startswith("/*", i):
                j = t.find("*/", i + 2)
                i = n if j < 0 else j + 2
                continue
            elif c == '"':
                j = t.find('"', i + 1)
                i = n if j < 0 else j + 1
                continue
            elif c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
                if depth == 0:
                    return self.position(i + 1)
                if depth < 0:
                    return None
            elif depth == 0 and c in stop:
                return None
            i += 1
        return None

    def words(self, containing=None):
        """(line, start column, word) of every identifier outside comments and strings; with `containing` (names)
        only on the lines that hold one of them (the others are skipped where no comment starts or ends in them,
        which is most, so a search for a few names does not scan every word)."""
        in_block = False
        for no, s in enumerate(self.lines, 1):
            if containing is not None and not any(n in s for n in containing) and "/*" not in s and "*/" not in s:
                continue
            i = 0
            if in_block:
                j = s.find("*/")
                if j < 0:
                    continue
                i, in_block = j + 2, False
            while i < len(s):
                c = s[i]
                if s.startswith("//", i):
                    break
                if s.startswith("/*", i):
                    j = s.find("*/", i + 2)
                    if j < 0:
                        in_block = True
                        break
                    i = j + 2
                    continue
                if c == '"':
                    j = s.find('"', i + 1)
                    i = len(s) if j < 0 else j + 1
                    continue
                m = _WORD.match(s, i)
                if m and (i == 0 or not (s[i - 1].isalnum() or s[i - 1] in "_.")):
                    yield no, i + 1, m.group()
                    i = m.end()
                elif m:
                    i = m.end()
                else:
                    i += 1
