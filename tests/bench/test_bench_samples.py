"""samples/brdf/: every formulation loads, shares one input signature, is reachable from a pass, says which
model it computes and which entry is its exact reference; the shipped spec parses and names real entries."""
import os
import re

import pytest

import fxtool
from fxtool.bench.entry import bind_sweep, entry_inputs, find_entry
from fxtool.bench.spec import load_spec
from fxtool.diagnostics import FxError
from helpers import REPO

ROOT = str(REPO)
FX = os.path.join(ROOT, "samples", "brdf", "oren_nayar.fx")
SPEC = os.path.join(ROOT, "samples", "brdf", "bench.toml")
ENTRIES = ["ps_on_angle", "ps_on_rewrite", "ps_on_dot", "ps_on_fujii", "ps_eon_exact", "ps_eon_approx", "ps_lambert"]


@pytest.fixture(scope="module")
def effect():
    return fxtool.load(FX)


def test_entries_share_one_signature(effect):
    sigs = {e: [(p.semantic, p.size) for p in entry_inputs(find_entry(effect, e))] for e in ENTRIES}
    first = sigs[ENTRIES[0]]
    assert first == [("POSITION0", 4), ("TEXCOORD0", 3), ("TEXCOORD1", 3), ("TEXCOORD2", 3)]
    assert all(s == first for s in sigs.values())


def test_every_entry_is_a_pass_pixel_shader_with_the_vertex_shader(effect):
    bound = {p.pixel_shader.function.name: p.vertex_shader.function.name
             for t in effect.techniques for p in t.passes}
    assert {e: "vs_main" for e in ENTRIES} == bound


def test_comments_name_model_and_reference():
    text = open(FX, encoding="utf-8").read()
    for e in ENTRIES:
        m = re.search(r"((?://[^\n]*\n)+)float4 " + e + r"\(", text)
        assert m, e
        comment = m.group(1)
        assert "reference" in comment.lower(), e
        ref = re.search(r"Exact reference: (\w+)|exact reference of", comment)
        assert ref, e
        if ref.group(1) and ref.group(1) != "itself":
            assert ref.group(1) in ENTRIES


def test_rewrite_keeps_the_seed_listing_lines():
    """The seed's lines from `// Roughness, A and B` on, verbatim (seed-readable.md)."""
    seed = open("/work/shared/seed/seed-readable.md", encoding="utf-8").read() if os.path.exists(
        "/work/shared/seed/seed-readable.md") else None
    if seed is None:
        pytest.skip("seed text not available")
    listing = seed[seed.index("// Input vectors"):]
    listing = listing[listing.index("// Roughness, A and B"):listing.index("```")]
    lines = [ln.strip() for ln in listing.splitlines() if ln.strip() and "input.roughness" not in ln]
    text = open(FX, encoding="utf-8").read()
    body = text[text.index("float4 ps_on_rewrite("):text.index("// normalize() that returns 0")]
    body_lines = [ln.strip() for ln in body.splitlines()]
    for ln in lines:
        assert ln in body_lines, ln


def test_shipped_spec_names_real_entries_and_uniforms(effect):
    spec = load_spec(SPEC)
    assert spec.samples == 1_000_000 and spec.runs >= 5 and spec.reference == "ps_on_dot"
    names = [v.entry for v in spec.variants]
    assert sorted(names) == sorted(ENTRIES)
    fns = [find_entry(effect, n) for n in names]
    sweep = bind_sweep(effect, fns, spec.uniforms)
    assert [float(u["roughness"]) for u in sweep] == [0.0, 0.25, 0.5, 1.0]
    assert all(list(u["albedo"]) == [0.8, 0.8, 0.8] for u in sweep)


def test_unknown_entry_and_uniform_are_diagnostics(effect):
    with pytest.raises(FxError) as e:
        find_entry(effect, "ps_nope")
    assert e.value.diagnostics[0].code == "E0802" and "ps_on_dot" in e.value.diagnostics[0].message
    with pytest.raises(FxError) as e:
        bind_sweep(effect, [find_entry(effect, "ps_on_dot")], {"glossiness": [1.0]})
    assert e.value.diagnostics[0].code == "E0803"
    with pytest.raises(FxError) as e:
        bind_sweep(effect, [find_entry(effect, "ps_on_dot")], {"albedo": [[1.0, 2.0]]})
    assert e.value.diagnostics[0].code == "E0803"
