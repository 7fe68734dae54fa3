"""Reading effect sources: bytes to text, with invalid UTF-8, NUL bytes and unreadable paths as diagnostics."""
from __future__ import annotations

from .diagnostics import Span, error
from .codes import E_NUL, E_UNREADABLE, E_UTF8


def decode_source(data: bytes, filename: str) -> str:
    """UTF-8 text of a source file; invalid UTF-8 and NUL bytes are diagnostics at their exact position."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise error(E_UTF8, f"invalid UTF-8 (byte 0x{data[e.start]:02x}); effect files must be UTF-8",
                                  Span(filename, line, col)) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    nul = text.find("\x00")
    if nul >= 0:
        line = text.count("\n", 0, nul) + 1
        col = nul - (text.rfind("\n", 0, nul) + 1) + 1
        raise error(E_NUL, "NUL byte in source (binary file?)", Span(filename, line, col))
    return text


def read_source(path: str) -> str:
    try:
        with open(path, "rb") as f:
            data = f.read()
    except IsADirectoryError:
        raise error(E_UNREADABLE, "is a directory, not an effect file", Span(path, 1, 1)) from None
    except OSError as e:
        raise error(E_UNREADABLE, f"cannot read file: {e.strerror or e}", Span(path, 1, 1)) from None
    return decode_source(data, path)
