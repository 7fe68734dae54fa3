"""Configuration (fxtool.toml include/defines, shadertoolsconfig.json, the client's settings), headers analysed
through the effects that include them, unsaved buffers as includes, stale runs, and bad input that must leave the
server answering."""
import asyncio
import json
import random

import pytest
import pytest_lsp
from lsprotocol import types as T
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities

from lsp_session import SERVER, VSCODE, change_doc, close_doc, diagnostics_after, lint_json, open_doc, uri

pytestmark = [pytest.mark.asyncio(loop_scope="module"),
              pytest.mark.filterwarnings("error::pytest_lsp.LspSpecificationWarning")]

A_FX = """#include "tint.fxh"
#ifndef USE_X
#error USE_X is not defined
#endif
#ifdef USE_Y
#error USE_Y is defined
#endif
float4 ps_main() : COLOR0 { return tint; }
technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }
"""
B_FX = """#include "lib.fxh"
#include "/Shaders/v.fxh"
#ifndef ST_DEF
#error ST_DEF is not defined
#endif
float4 ps_main() : COLOR0 { return lib_color * vcolor; }
technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }
"""
MAIN_FX = """float4x4 object_to_clip : WORLDVIEWPROJECTION;
#include "uses.fxh"
float4 vs_main(float4 pos_object : POSITION) : POSITION { return to_clip(pos_object); }
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }
"""
USES_FXH = "float4 to_clip(float4 p_object) { return mul(p_object, object_to_clip); }\n"


@pytest.fixture(scope="module")
def proj(tmp_path_factory):
    d = tmp_path_factory.mktemp("proj")
    files = {"cfg/fxtool.toml": 'include = ["inc"]\ndefines = { USE_X = "1" }\n',
             "cfg/inc/tint.fxh": "float4 tint = float4(1, 1, 1, 1);\n", "cfg/a.fx": A_FX,
             "st/shadertoolsconfig.json": json.dumps({
                 "hlsl.preprocessorDefinitions": {"ST_DEF": "1"},
                 "hlsl.additionalIncludeDirectories": ["../common"],
                 "hlsl.virtualDirectoryMappings": {"/Shaders": "virt"}}),
             "st/sub/b.fx": B_FX, "common/lib.fxh": "float4 lib_color = float4(1, 0, 0, 1);\n",
             "st/virt/v.fxh": "float4 vcolor = float4(0, 1, 0, 1);\n",
             "hdr/main.fx": MAIN_FX, "hdr/uses.fxh": USES_FXH}
    for name, text in files.items():
        (d / name).parent.mkdir(parents=True, exist_ok=True)
        (d / name).write_text(text)
    return d


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER), scope="module")
async def ws(lsp_client: LanguageClient, proj):
    await lsp_client.initialize_session(T.InitializeParams(
        capabilities=client_capabilities(VSCODE), workspace_folders=[T.WorkspaceFolder(uri(proj), "proj")]))
    yield
    await lsp_client.shutdown_session()


def codes(diags) -> list:
    return sorted(d.code for d in diags)


def errors(diags) -> list:
    return [d.message for d in diags if d.severity == T.DiagnosticSeverity.Error]


async def test_fxtool_toml_include_and_defines(ws, proj):
    path = proj / "cfg/a.fx"
    diags = await diagnostics_after(ws, lambda: open_doc(ws, path), path)
    assert errors(diags) == []
    assert [d["code"] for d in lint_json(path)] == codes(diags)  # lint reads the same configuration
    (proj / "cfg/fxtool.toml").rename(proj / "cfg/off.toml")  # the control: without it, both fail
    try:
        assert any(d["code"].startswith("E") for d in lint_json(path))
    finally:
        (proj / "cfg/off.toml").rename(proj / "cfg/fxtool.toml")


async def test_shadertoolsconfig_defines_include_dirs_and_virtual_folders(ws, proj):
    path = proj / "st/sub/b.fx"
    diags = await diagnostics_after(ws, lambda: open_doc(ws, path), path)
    assert errors(diags) == []
    conf = proj / "st/shadertoolsconfig.json"
    saved = conf.read_text()
    conf.write_text(json.dumps({"hlsl.preprocessorDefinitions": {"ST_DEF": "1"}}))
    try:
        ws.workspace_did_change_configuration(T.DidChangeConfigurationParams(settings={"fxtool": {}}))
        diags = await diagnostics_after(ws, lambda: None, path)
        msgs = " ".join(errors(diags))
        assert "cannot find include file 'lib.fxh'" in msgs and "cannot find include file '/Shaders/v.fxh'" in msgs
    finally:
        conf.write_text(saved)
        ws.workspace_did_change_configuration(T.DidChangeConfigurationParams(settings={"fxtool": {}}))
    assert errors(await diagnostics_after(ws, lambda: None, path)) == []
    close_doc(ws, path)


async def test_did_change_configuration_defines(ws, proj):
    path = proj / "cfg/a.fx"
    diags = await diagnostics_after(ws, lambda: ws.workspace_did_change_configuration(
        T.DidChangeConfigurationParams(settings={"fxtool": {"defines": {"USE_Y": "1"}}})), path)
    assert any("USE_Y is defined" in m for m in errors(diags))
    diags = await diagnostics_after(ws, lambda: ws.workspace_did_change_configuration(
        T.DidChangeConfigurationParams(settings={"fxtool": {}})), path)
    assert errors(diags) == []


async def test_did_change_configuration_without_settings_pulls_them(ws, proj):
    path = proj / "cfg/a.fx"
    ws.set_configuration({"defines": {"USE_Y": "1"}}, section="fxtool")
    try:
        diags = await diagnostics_after(ws, lambda: ws.workspace_did_change_configuration(
            T.DidChangeConfigurationParams(settings=None)), path)
        assert any("USE_Y is defined" in m for m in errors(diags))
    finally:
        ws.set_configuration({}, section="fxtool")
    diags = await diagnostics_after(ws, lambda: ws.workspace_did_change_configuration(
        T.DidChangeConfigurationParams(settings=None)), path)
    assert errors(diags) == []


async def test_unsaved_header_buffer_relints_the_effect_that_includes_it(ws, proj):
    path, header = proj / "cfg/a.fx", proj / "cfg/inc/tint.fxh"
    diags = await diagnostics_after(ws, lambda: open_doc(ws, header, "float4 tint_renamed = 1;\n"), path)
    assert any("tint" in m and "undeclared" in m for m in errors(diags)), errors(diags)
    diags = await diagnostics_after(ws, lambda: change_doc(ws, header, "float4 tint = 2;\n", 2), path)
    assert errors(diags) == []
    diags = await diagnostics_after(ws, lambda: change_doc(ws, header, "float4 tint_x = 2;\n", 3), path)
    assert errors(diags) != []
    diags = await diagnostics_after(ws, lambda: close_doc(ws, header), path)  # the file on disk again
    assert errors(diags) == []


async def test_header_alone_is_analysed_as_part_of_an_effect_that_includes_it(ws, proj):
    header = proj / "hdr/uses.fxh"
    alone = lint_json(header)  # the control: on its own, object_to_clip is undeclared
    assert any(d["code"].startswith("E") and "object_to_clip" in d["message"] for d in alone)
    diags = await diagnostics_after(ws, lambda: open_doc(ws, header), header)
    assert errors(diags) == []
    close_doc(ws, header)


async def test_a_new_edit_makes_the_running_analysis_stale(ws, proj):
    path = proj / "cfg/stale.fx"
    path.write_text(A_FX)
    await diagnostics_after(ws, lambda: open_doc(ws, path), path)
    published = []
    orig = ws.diagnostics

    class Counting(dict):
        def __setitem__(self, k, v):
            if k == uri(path):
                published.append(list(v))
            super().__setitem__(k, v)

    ws.diagnostics = Counting(orig)
    try:
        def burst():
            for v in range(10, 20):
                change_doc(ws, path, A_FX.replace("return tint;", f"return tint * undefined_{v - 10};"), v)
        diags = await diagnostics_after(ws, burst, path)
        while not any("undefined_9" in m for m in errors(diags)):
            diags = await diagnostics_after(ws, lambda: None, path)
        assert len(published) < 10  # the burst's stale runs were cancelled or dropped
        undeclared = [m for m in errors(diags) if "undefined_" in m]
        assert undeclared and all("undefined_9" in m for m in undeclared)  # the last text's, no earlier one's
    finally:
        ws.diagnostics = orig
        close_doc(ws, path)


async def _hover_answers(ws, path) -> str:
    """The hover text at a known uniform of cfg/a.fx (fails when the server does not answer within 30 s)."""
    h = await asyncio.wait_for(ws.text_document_hover_async(T.HoverParams(
        T.TextDocumentIdentifier(uri(path)), T.Position(7, 36))), 30)
    assert h is not None
    return h.contents.value


async def test_malformed_messages_leave_the_server_answering(ws, proj):
    path = proj / "cfg/a.fx"
    stdin = ws._server.stdin
    # not JSON, not a message, a request without params, a notification of no method, a header of no length
    for body in (b'{"bad": 1', b"{}", b'{"jsonrpc": "2.0", "id": 99, "method": "x"}',
                 b'{"jsonrpc": "2.0", "method": "textDocument/didOpen", "params": {"textDocument": 5}}',
                 b"\xff\xfe\x00garbage"):
        stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
    stdin.write(b"X-Nonsense: 1\r\n\r\n")
    await stdin.drain()
    assert "tint" in await _hover_answers(ws, path)  # still answering, with the right document
    assert ws._server.returncode is None  # and still running


async def test_random_bytes_and_a_10_mb_document_leave_the_server_answering(ws, proj):
    rnd = proj / "random.fx"
    rng = random.Random(7)
    text = bytes(rng.randrange(256) for _ in range(50_000)).decode("latin-1")
    diags = await diagnostics_after(ws, lambda: open_doc(ws, rnd, text), rnd)
    assert diags and all(d.code.startswith("E") for d in diags if d.severity == T.DiagnosticSeverity.Error)
    assert "tint" in await _hover_answers(ws, proj / "cfg/a.fx")
    big = proj / "big.fx"
    line = "float4 value_%d = float4(1, 2, 3, 4); // padding padding padding padding\n"
    text = "".join(line % i for i in range(140_000))
    assert len(text) > 10_000_000
    diags = await diagnostics_after(ws, lambda: open_doc(ws, big, text), big)
    assert codes(diags) == ["W1000"]
    assert "tint" in await _hover_answers(ws, proj / "cfg/a.fx")
    sym = await ws.text_document_document_symbol_async(T.DocumentSymbolParams(T.TextDocumentIdentifier(uri(big))))
    assert sym == []
    close_doc(ws, big)
    close_doc(ws, rnd)
