"""What the language-server tests share: the server command, document helpers, lint's JSON for comparison (a module
of its own name: test modules import from it, never from a conftest, whose module name several folders share)."""
import asyncio
import contextlib
import io
import json
import os
import sys
from pathlib import Path

import pytest

pytest.importorskip("pytest_lsp", reason="pytest-lsp is in the test extra")
from lsprotocol import types as T  # noqa: E402
from pytest_lsp import LanguageClient  # noqa: E402


SERVER = [sys.executable, "-m", "fxtool", "lsp"]
VSCODE = "visual-studio-code"


def uri(path) -> str:
    return Path(os.path.realpath(path)).as_uri()


async def diagnostics_after(client: LanguageClient, action, path, timeout: float = 60.0) -> list:
    """Run `action` (opening or changing `path`), then wait for the diagnostics published for it after that."""
    key = uri(path)
    client.diagnostics.pop(key, None)
    action()
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout
    while key not in client.diagnostics:
        if loop.time() > end:
            raise AssertionError(f"no diagnostics for {path} in {timeout} s")
        await asyncio.sleep(0.02)
    return list(client.diagnostics[key])


def open_doc(client: LanguageClient, path, text=None, version: int = 1) -> None:
    client.text_document_did_open(T.DidOpenTextDocumentParams(T.TextDocumentItem(
        uri(path), "hlsl", version, Path(path).read_text(encoding="utf-8", errors="replace") if text is None
        else text)))


def change_doc(client: LanguageClient, path, text: str, version: int) -> None:
    client.text_document_did_change(T.DidChangeTextDocumentParams(
        T.VersionedTextDocumentIdentifier(version=version, uri=uri(path)),
        [T.TextDocumentContentChangeWholeDocument(text=text)]))


def close_doc(client: LanguageClient, path) -> None:
    client.text_document_did_close(T.DidCloseTextDocumentParams(T.TextDocumentIdentifier(uri(path))))


def lint_json(path, *args) -> list:
    """`fxtool lint --output-format json PATH` run in this process: what the server must publish."""
    from fxtool.cli import main
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(["lint", "--output-format", "json", *args, str(path)])
    return json.loads(out.getvalue())
