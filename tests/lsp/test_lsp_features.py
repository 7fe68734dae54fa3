"""Hover, navigation, symbols, folding, completion, signature help, code actions and rename on a probe effect
(tests/lsp/probe), each answer written by hand."""
import shutil

import pytest
import pytest_asyncio
from lsprotocol import types as T

from lsp_session import diagnostics_after, open_doc, uri

pytestmark = [pytest.mark.asyncio(loop_scope="module"),
              pytest.mark.filterwarnings("error::pytest_lsp.LspSpecificationWarning")]

PROBE = __import__("pathlib").Path(__file__).parent / "probe"


@pytest.fixture(scope="module")
def probe_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("probe")
    for f in PROBE.iterdir():
        shutil.copy(f, d / f.name)
    return d


@pytest_asyncio.fixture(scope="module", loop_scope="module")
async def fx(client, probe_dir):
    """The probe effect opened, its first diagnostics in: (path, text)."""
    path = probe_dir / "probe.fx"
    await diagnostics_after(client, lambda: open_doc(client, path), path)
    return path, path.read_text()


def at(text: str, needle: str, nth: int = 0, offset: int = 0) -> T.Position:
    """The position of the nth occurrence of `needle` (plus `offset` characters)."""
    i = -1
    for _ in range(nth + 1):
        i = text.index(needle, i + 1)
    i += offset
    line = text.count("\n", 0, i)
    return T.Position(line, i - (text.rfind("\n", 0, i) + 1))


def doc(path):
    return T.TextDocumentIdentifier(uri(path))


async def hover(client, path, pos) -> str:
    h = await client.text_document_hover_async(T.HoverParams(doc(path), pos))
    return h.contents.value if h else ""


async def test_hover_local_vector_space_and_unit_range(client, fx):
    path, text = fx
    h = await hover(client, path, at(text, "n_world.z", offset=1))
    assert "(local) float3 n_world" in h
    assert "space: **world**" in h
    assert "range: [-1, 1], unit length" in h  # normalize(...)


async def test_hover_uniform_annotations_register_glsl_name(client, fx):
    path, text = fx
    h = await hover(client, path, at(text, "light_dir_world", 0, 2))
    assert "(uniform) float3 light_dir_world" in h
    assert 'UIName = "Light", UIMin = -1.0, UIMax = 1.0' in h
    # the reflection's allocation (fxc's): tint (probe.fxh, declared first) takes c0 in ps_main
    assert "register: c1 in ps_main; GLSL name: `light_dir_world`" in h
    assert "register: c0-c3 in vs_main;" in await hover(client, path, at(text, "object_to_clip", 0, 2))
    assert "register: s0 in ps_main;" in await hover(client, path, at(text, "albedo_sampler", 0, 2))


async def test_hover_semantic_intrinsic_state_macro_overloads(client, fx):
    path, text = fx
    assert "`TEXCOORD0`: vertex input: texture coordinate set 0" in await hover(client, path, at(text, "TEXCOORD0"))
    h = await hover(client, path, at(text, "tex2D(", offset=1))
    assert "float4 tex2D(sampler2D s, float2 t)" in h and "Samples a 2D texture" in h
    h = await hover(client, path, at(text, "CullMode", offset=2))
    assert "CullMode = None;" in h and "D3DCULL value 1" in h
    assert "#define GAIN 2.0" in await hover(client, path, at(text, "GAIN", 1, 1))
    h = await hover(client, path, at(text, "shade(normalize", offset=1))
    assert "float shade(float3 normal_world)\nfloat shade(float x)" in h


async def test_definition_across_include_into_macro_and_overloads(client, fx, probe_dir):
    path, text = fx
    locs = await client.text_document_definition_async(T.DefinitionParams(doc(path), at(text, "tint *")))
    assert [(loc.uri, loc.range.start.line, loc.range.start.character) for loc in locs] == \
        [(uri(probe_dir / "probe.fxh"), 0, 7)]
    locs = await client.text_document_definition_async(T.DefinitionParams(doc(path), at(text, "GAIN", 1)))
    assert [(loc.range.start.line, loc.range.start.character) for loc in locs] == [(1, 8)]
    locs = await client.text_document_definition_async(T.DefinitionParams(doc(path), at(text, "shade(normalize")))
    assert sorted(loc.range.start.line for loc in locs) == [7, 8]  # both overloads
    locs = await client.text_document_definition_async(T.DefinitionParams(doc(path), at(text, "vs_main();")))
    assert [(loc.range.start.line, loc.range.start.character) for loc in locs] == [(9, 7)]


async def test_references_and_highlights(client, fx):
    path, text = fx
    refs = await client.text_document_references_async(T.ReferenceParams(
        context=T.ReferenceContext(include_declaration=True), text_document=doc(path),
        position=at(text, "albedo_map;")))
    assert sorted((r.range.start.line, r.range.start.character) for r in refs) == [(4, 8), (5, 54)]
    refs = await client.text_document_references_async(T.ReferenceParams(
        context=T.ReferenceContext(include_declaration=False), text_document=doc(path), position=at(text, "o;")))
    assert sorted(r.range.start.line for r in refs) == [12, 13, 14]
    hl = await client.text_document_document_highlight_async(T.DocumentHighlightParams(doc(path), at(text, "k =")))
    assert sorted((h.range.start.line, h.range.start.character) for h in hl) == [(18, 10), (20, 54)]


async def test_document_symbols_nest_techniques_passes_shaders(client, fx):
    path, _ = fx
    syms = await client.text_document_document_symbol_async(T.DocumentSymbolParams(doc(path)))
    names = [(s.name, s.kind) for s in syms]
    assert names == [("object_to_clip", T.SymbolKind.Property), ("light_dir_world", T.SymbolKind.Property),
                     ("albedo_map", T.SymbolKind.Variable), ("albedo_sampler", T.SymbolKind.Variable),
                     ("vs_out", T.SymbolKind.Struct), ("shade", T.SymbolKind.Function),
                     ("shade", T.SymbolKind.Function), ("vs_main", T.SymbolKind.Function),
                     ("ps_main", T.SymbolKind.Function), ("main", T.SymbolKind.Class),
                     ("wv", T.SymbolKind.Property)]
    tech = syms[-2]
    assert (tech.range.start.line, tech.range.end.line) == (22, 30)
    assert [(p.name, [c.name for c in p.children]) for p in tech.children] == [("p0", ["vs_main", "ps_main"])]
    assert [f.name for f in syms[4].children] == ["pos_clip", "normal_world"]


async def test_folding_ranges(client, fx):
    path, _ = fx
    folds = await client.text_document_folding_range_async(T.FoldingRangeParams(doc(path)))
    assert sorted((f.start_line, f.end_line) for f in folds) == [(9, 15), (16, 21), (22, 30), (24, 29)]


async def _complete(client, path, text, needle, nth=0, offset=0):
    res = await client.text_document_completion_async(T.CompletionParams(doc(path), at(text, needle, nth, offset)))
    items = res.items if isinstance(res, T.CompletionList) else res
    return {i.label for i in items}


async def test_completion_members_swizzles_states_semantics(client, fx):
    path, text = fx
    assert await _complete(client, path, text, "o.pos_clip", offset=2) == {"pos_clip", "normal_world"}
    sw = await _complete(client, path, text, "i.normal_world.xy", offset=15)
    assert {"x", "y", "z", "xy", "xyz", "r", "rgb"} <= sw and "w" not in sw and "xyzw" not in sw
    assert {"None", "CW", "CCW"} == await _complete(client, path, text, "None;")
    states = await _complete(client, path, text, "CullMode")
    assert {"VertexShader", "ZEnable", "AlphaBlendEnable", "CullMode"} <= states
    assert {"MinFilter", "AddressU", "Texture"} <= await _complete(client, path, text, "MinFilter")
    assert {"Linear", "Point", "Anisotropic"} <= await _complete(client, path, text, "Linear;")
    sem = await _complete(client, path, text, "TEXCOORD0")
    assert {"POSITION", "TEXCOORD0", "TEXCOORD7", "COLOR0", "WORLDVIEWPROJECTION"} <= sem
    assert {"UIName", "UIMin", "UIMax"} <= await _complete(client, path, text, "UIName")
    body = await _complete(client, path, text, "return tex2D")
    assert {"normalize", "tex2D", "k", "n_world", "i", "light_dir_world", "shade", "ps_main"} <= body
    assert "pos_object" not in body  # another function's parameter
    assert {"pass"} == await _complete(client, path, text, "pass p0")


async def test_signature_help_intrinsics_and_user_overloads(client, fx):
    path, text = fx
    h = await client.text_document_signature_help_async(T.SignatureHelpParams(
        doc(path), at(text, "i.normal_world.xy) *")))
    assert [s.label for s in h.signatures] == ["float4 tex2D(sampler2D s, float2 t)"] and h.active_parameter == 1
    h = await client.text_document_signature_help_async(T.SignatureHelpParams(doc(path), at(text, "normalize(i.")))
    assert [s.label for s in h.signatures] == ["float shade(float3 normal_world)", "float shade(float x)"]
    assert h.active_parameter == 0


async def test_code_actions_fix_preferred_and_noqa(client, fx):
    path, text = fx
    pos = at(text, "o;")
    acts = await client.text_document_code_action_async(T.CodeActionParams(
        text_document=doc(path), range=T.Range(pos, pos), context=T.CodeActionContext(diagnostics=[])))
    titles = [a.title for a in acts]
    fix = next(a for a in acts if "N005" in a.title and "noqa" not in a.title)
    assert fix.is_preferred is True
    edits = fix.edit.changes[uri(path)]
    assert sorted((e.range.start.line, e.range.start.character, e.new_text) for e in edits) == \
        [(11, 11, "output"), (12, 4, "output"), (13, 4, "output"), (14, 11, "output")]
    noqa = next(a for a in acts if "noqa" in a.title)
    assert "Suppress N005 on this line (// noqa: N005)" in titles
    (edit,) = noqa.edit.changes[uri(path)]
    assert edit.new_text == "    vs_out o;  // noqa: N005"


async def test_unsafe_fix_is_offered_but_not_preferred(client, fx):
    path, text = fx
    pos = at(text, "wv :")
    acts = await client.text_document_code_action_async(T.CodeActionParams(
        text_document=doc(path), range=T.Range(pos, pos), context=T.CodeActionContext(diagnostics=[])))
    fix = next(a for a in acts if "N002" in a.title and "noqa" not in a.title)
    assert fix.is_preferred is False and fix.title.endswith("[unsafe]")
    assert [(e.range.start.line, e.new_text) for e in fix.edit.changes[uri(path)]] == [(31, "object_to_view")]


async def rename(client, path, pos, new_name):
    return await client.text_document_rename_async(T.RenameParams(text_document=doc(path), position=pos,
                                                                  new_name=new_name))


async def test_rename_local_and_refusals(client, fx):
    path, text = fx
    ws = await rename(client, path, at(text, "k ="), "shade_k")
    assert sorted((e.range.start.line, e.range.start.character) for e in ws.changes[uri(path)]) == \
        [(18, 10), (20, 54)]
    with pytest.raises(Exception, match="visible to the application"):
        await rename(client, path, at(text, "tint *"), "tint_color")
    with pytest.raises(Exception, match="already in use"):  # n_world exists in ps_main
        await rename(client, path, at(text, "k ="), "n_world")
    with pytest.raises(Exception, match="not a name"):
        await rename(client, path, at(text, "k ="), "float3")
    with pytest.raises(Exception, match="unsafe fix"):  # the lint engine's unsafe rename
        await rename(client, path, at(text, "wv :"), "object_to_view")
    ws = await rename(client, path, at(text, "pos_clip ="), "position_clip")  # a field of no uniform's struct
    assert sorted((e.range.start.line, e.range.start.character) for e in ws.changes[uri(path)]) == \
        [(6, 23), (12, 6)]
    prep = await client.text_document_prepare_rename_async(T.PrepareRenameParams(doc(path), at(text, "k =")))
    assert prep.placeholder == "k"
