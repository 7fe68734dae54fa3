"""The language-server tests' client: `fxtool lsp` started over stdio with VS Code's client capabilities."""
import os

import pytest

pytest.importorskip("pytest_lsp", reason="pytest-lsp is in the test extra")
import pytest_lsp  # noqa: E402
from lsprotocol import types as T  # noqa: E402
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities  # noqa: E402

from helpers import REPO  # noqa: E402
from lsp_session import SERVER, VSCODE, uri  # noqa: E402


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER, server_env={**os.environ}), scope="module")
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(T.InitializeParams(
        capabilities=client_capabilities(VSCODE),
        workspace_folders=[T.WorkspaceFolder(uri(REPO / "samples"), "samples")]))
    yield
    await lsp_client.shutdown_session()
