"""`--fix` and `--add-noqa` write a file back in the encoding it was read in: Windows-1252 stays Windows-1252, a
BOM stays, line endings stay; a file changed since it was read is not overwritten."""
from __future__ import annotations

import pytest
from helpers import main_in_process

from fxtool.source import write_source
from fxtool.textcodec import decode_cp1252, decode_text, encode_like

BODY = (b"float4x4 mvp;\r\n// \x80 caf\xe9 \x81\x8d\x8f\x90\x9d \x9f\xff\r\n"
        b"float4 main(float4 p : POSITION) : POSITION { return mul(p, mvp); }\r\n"
        b"technique t { pass p0 { VertexShader = compile vs_2_0 main(); } }\r\n")
UTF8 = BODY.replace(b"\x80 caf\xe9 \x81\x8d\x8f\x90\x9d \x9f\xff", "\u20ac caf\u00e9 \u00ff".encode("utf-8"))
FILES = {"cp1252": BODY, "utf-8 with a BOM": b"\xef\xbb\xbf" + UTF8, "utf-8": UTF8,
         "utf-8, LF": UTF8.replace(b"\r\n", b"\n")}


@pytest.mark.parametrize("name", FILES)
def test_fix_keeps_the_files_encoding_bom_and_line_endings(tmp_path, name):
    path = tmp_path / "e.fx"
    path.write_bytes(FILES[name])
    rc, _, err = main_in_process("lint", "-q", "--fix", "--unsafe-fixes", "--select", "N003", str(path))
    assert rc == 0, err
    assert path.read_bytes() == FILES[name].replace(b"mvp", b"object_to_clip")


@pytest.mark.parametrize("name", FILES)
def test_add_noqa_keeps_the_files_encoding(tmp_path, name):
    path = tmp_path / "e.fx"
    path.write_bytes(FILES[name])
    rc, _, err = main_in_process("lint", "-q", "--add-noqa", "--select", "N003", str(path))
    assert rc == 0, err
    assert path.read_bytes() == FILES[name].replace(b"mvp;", b"mvp;  // noqa: N003")


def test_every_byte_of_a_windows_1252_file_round_trips():
    data = bytes(range(1, 256))
    assert encode_like(decode_cp1252(data), data) == data
    assert encode_like(decode_cp1252(data), data, "cp1252") == data
    bom = b"\xef\xbb\xbf" + data  # `cp1252` reads a BOM as three characters and writes them back as such
    assert encode_like(decode_text(bom, "cp1252")[0], bom, "cp1252") == bom


def test_text_that_windows_1252_cannot_hold_is_not_written(tmp_path):
    path = tmp_path / "e.fx"
    path.write_bytes(BODY)
    old = decode_text(BODY)[0]
    assert encode_like(old + "\u4e2d", BODY) is None
    assert write_source(str(path), old, old + "// \u4e2d\n") is False
    assert path.read_bytes() == BODY


def test_a_file_changed_since_it_was_read_is_not_overwritten(tmp_path):
    path = tmp_path / "e.fx"
    path.write_bytes(UTF8)
    old = decode_text(UTF8)[0]
    path.write_bytes(UTF8 + b"// edited in the editor meanwhile\n")
    assert write_source(str(path), old, old.replace("mvp", "object_to_clip")) is False
    assert path.read_bytes().endswith(b"meanwhile\n")
    assert write_source(str(tmp_path / "gone.fx"), old, old) is False
