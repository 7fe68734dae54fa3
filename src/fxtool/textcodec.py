"""Bytes to text as fxc reads an effect: UTF-8 with or without a BOM, else Windows-1252 (no diagnostics here)."""
from __future__ import annotations

ENCODINGS = ("auto", "utf-8", "cp1252")  # --encoding and the lint configuration's `encoding` key
_BOM = b"\xef\xbb\xbf"
# Windows-1252 as Windows decodes it (MultiByteToWideChar): its five undefined bytes become the code points of the
# same value, where Python's codec refuses them.
_UNDEFINED = (0x81, 0x8D, 0x8F, 0x90, 0x9D)
_CP1252 = {b: ord(bytes([b]).decode("cp1252")) for b in range(0x80, 0xA0) if b not in _UNDEFINED}
_FROM_CP1252 = {c: b for b, c in _CP1252.items()}


def decode_cp1252(data: bytes) -> str:
    """`data` as Windows reads Windows-1252: one character per byte, never an error (it agrees with Latin-1 outside
    0x80-0x9F)."""
    return data.decode("latin-1").translate(_CP1252)


def decode_text(data: bytes, encoding: str = "auto") -> tuple[str, tuple | None]:
    """(text, (index, value) of the first byte that is not UTF-8, or None): `auto` and `utf-8` read UTF-8 with or
    without a BOM, else Windows-1252; `cp1252` reads Windows-1252. Never fails (source.decode_source reports)."""
    body = data[len(_BOM):] if data.startswith(_BOM) and encoding != "cp1252" else data
    if encoding == "cp1252":
        return decode_cp1252(body), None
    try:
        return body.decode("utf-8"), None
    except UnicodeDecodeError as e:
        return decode_cp1252(body), (e.start, body[e.start])


def encode_like(text: str, data: bytes, encoding: str = "auto") -> bytes | None:
    """`text` as bytes in the form decode_text read `data`: its BOM kept, UTF-8 where `data` was UTF-8, else
    Windows-1252 (None where a character has no Windows-1252 byte), so a rewritten file keeps its encoding."""
    bom = _BOM if data.startswith(_BOM) and encoding != "cp1252" else b""
    if encoding != "cp1252" and decode_text(data, encoding)[1] is None:
        return bom + text.encode("utf-8")
    if any(0x80 <= ord(c) <= 0x9F and ord(c) not in _UNDEFINED for c in text):
        return None  # a C1 control: no Windows-1252 byte decodes to it
    try:
        return bom + text.translate(_FROM_CP1252).encode("latin-1")
    except UnicodeEncodeError:
        return None


def printable(text: str) -> str:
    """`text` with every non-printable character escaped (\\x00, \\u200b): a diagnostic never prints raw bytes."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() or c == "\t" else (f"\\x{ord(c):02x}" if ord(c) < 0x100 else
                                                           f"\\u{ord(c):04x}" if ord(c) < 0x10000 else
                                                           f"\\U{ord(c):08x}") for c in text)
