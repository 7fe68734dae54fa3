"""Reading effect sources: bytes to text (UTF-8, else Windows-1252), NUL bytes and unreadable paths as diagnostics;
writing a fixed source back in the encoding it was read in."""
from __future__ import annotations

from .diagnostics import Diagnostic, FxError, Span, error
from .codes import E_NUL, E_UNREADABLE, E_UTF8, W_ENCODING
from .textcodec import decode_text, encode_like


def _position(text: str, index: int) -> tuple[int, int]:
    """1-based (line, column) of character `index` of `text`."""
    return text.count("\n", 0, index) + 1, index - (text.rfind("\n", 0, index) + 1) + 1


def decode_source(data: bytes, filename: str, encoding: str = "auto", warnings: list | None = None) -> str:
    """The text of a source file. `auto`: UTF-8 with or without a BOM, else Windows-1252 (what fxc reads on Windows)
    with W0006 at the first byte that is not UTF-8, appended to `warnings`; `utf-8`: invalid UTF-8 is E0004;
    `cp1252`: every byte is a character. A NUL byte is E0005 whatever else the file holds. Positions are those of
    the decoded text (a Windows-1252 file's columns count bytes)."""
    text, bad = decode_text(data, encoding)
    nul = text.find("\x00")
    if nul >= 0:
        line, col = _position(text, nul)
        raise error(E_NUL, "NUL byte in source (binary file?)", Span(filename, line, col))
    if bad is not None:
        index, byte = bad
        line, col = _position(text, index)  # Windows-1252: one character per byte
        if encoding == "utf-8":
            raise error(E_UTF8, f"invalid UTF-8 (byte 0x{byte:02x}) where the encoding asked for is UTF-8",
                        Span(filename, line, col))
        if warnings is not None:
            warnings.append(Diagnostic(W_ENCODING, f"not UTF-8 (byte 0x{byte:02x}): the file is read as "
                                       "Windows-1252, as fxc reads it on Windows", Span(filename, line, col),
                                       "warning"))
    return text


def read_bytes(path: str) -> bytes:
    """A source file's bytes; an unreadable path is E0006."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except IsADirectoryError:
        raise error(E_UNREADABLE, "is a directory, not an effect file", Span(path, 1, 1)) from None
    except OSError as e:
        raise error(E_UNREADABLE, f"cannot read file: {e.strerror or e}", Span(path, 1, 1)) from None


def read_source(path: str, encoding: str = "auto", warnings: list | None = None) -> str:
    """The text of the effect file at `path` (decode_source)."""
    return decode_source(read_bytes(path), path, encoding, warnings)


def write_source(path: str, old_text: str, new_text: str, encoding: str = "auto") -> bool:
    """Replace the file at `path`, read as `old_text`, with `new_text` in the same encoding (BOM kept; a
    Windows-1252 file stays Windows-1252), atomically. False, writing nothing, when the file no longer reads as
    `old_text` (changed since it was read) or `new_text` cannot be written in its encoding."""
    from .outfile import write_atomic
    try:
        data = read_bytes(path)
    except FxError:
        return False
    if decode_text(data, encoding)[0] != old_text:
        return False
    out = encode_like(new_text, data, encoding)
    if out is None:
        return False
    write_atomic(path, out)
    return True
