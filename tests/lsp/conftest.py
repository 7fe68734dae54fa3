"""The language-server tests' client: `fxtool lsp` started over stdio with VS Code's client capabilities."""
import asyncio
import contextlib
import io
import json
import os
import sys
from pathlib import Path

import pytest

pytest.importorskip("pytest_lsp", reason="pytest-lsp is in the test extra")
import pytest_lsp  # noqa: E402
from lsprotocol import types as T  # noqa: E402
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities  # noqa: E402

from helpers import REPO  # noqa: E402

SERVER = [sys.executable, "-m", "fxtool", "lsp"]
VSCODE = "visual-studio-code"


def uri(path) -> str:
    return Path(os.path.realpath(path)).as_uri()


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER, server_env={**os.environ}), scope="module")
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(T.InitializeParams(
        capabilities=client_capabilities(VSCODE),
        workspace_folders=[T.WorkspaceFolder(uri(REPO / "samples"), "samples")]))
    yield
    await lsp_client.shutdown_session()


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
