"""`fxtool stress` on what raised or ran for minutes (issue 21): an entry without varying inputs, an entry's
`uniform sampler` parameter, hemispheres whose direction cases multiply, a most negative output with an infinite
component; then the corpus entries that did."""
import itertools
import json
import time

import jsonschema
import numpy as np
import pytest

from fxtool.bench.adversarial import NORMALS, adversarial_inputs, direction_cases
from fxtool.bench.domains import Domain
from fxtool.bench.schema import STRESS_SCHEMA
from fxtool.cli import main
from helpers import REPO

CORPORA = REPO / "tests" / "corpus"
MONOGAME = ["-D", "MGFX=1", "-D", "GLSL=1", "-D", "OPENGL=1"]


def _stress(tmp_path, fx, entry, *extra):
    out = tmp_path / f"{entry}.json"
    rc = main(["stress", str(fx), "--entry", entry, "--budget", "200", "--report", str(out), *extra])
    report = json.loads(out.read_text())
    jsonschema.validate(report, STRESS_SCHEMA)
    return rc, report


def test_entry_without_varying_inputs_runs_on_lanes(tmp_path):
    fx = tmp_path / "constant.fx"
    fx.write_text("float4 ps_main() : COLOR { return float4(1, 1, 0, 0); }\n"
                  "technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }\n")
    rc, report = _stress(tmp_path, fx, "ps_main")
    assert rc == 0 and report["lanes"] > 0 and report["checked_mode"]
    assert all(r["output"] == [1.0, 1.0, 0.0, 0.0] and r["abs_error"] == 0.0 for r in report["largest_errors"])


def test_a_sampler_parameter_reads_a_fixed_texture(tmp_path, capsys):
    # the entry runs on its own with the pass's compile arguments as defaults: `s` reads the texture of `g`
    fx = tmp_path / "sampler.fx"
    fx.write_text("sampler2D g = sampler_state { MinFilter = Linear; };\n"
                  "float4 ps_main(float2 uv : TEXCOORD0, uniform sampler2D s) : COLOR { return tex2D(s, uv); }\n"
                  "technique t { pass p { PixelShader = compile ps_3_0 ps_main(g); } }\n")
    rc, report = _stress(tmp_path, fx, "ps_main")
    assert rc == 0 and report["counts"]["nan"] == 0
    assert "held fixed (random, seed 0; not searched): textures g" in capsys.readouterr().out


def test_most_negative_output_with_a_non_finite_component_is_printed(tmp_path, capsys):
    fx = tmp_path / "inf.fx"
    fx.write_text("float4 ps_main(float x : TEXCOORD0) : COLOR { return float4(-1 / x, x, 0, 1); }\n"
                  "technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }\n")
    rc, report = _stress(tmp_path, fx, "ps_main")
    assert rc == 0 and "-inf" in report["most_negative"]["output"]  # x = 0: (-inf, 0, 0, 1)
    assert "most negative output -inf at TEXCOORD0=" in capsys.readouterr().out


def _cases_in_call_order(seed, normals):
    """The direction cases adversarial_inputs draws (the same generator calls, in its order), by normal label."""
    rng = np.random.default_rng(seed)
    cases = {}
    for _ in normals:
        for label, vec in NORMALS:
            cases[label] = direction_cases(np.asarray(vec) / np.linalg.norm(vec), rng)
        base = direction_cases(np.array([0.0, 0.0, 1.0]), rng)
        few = [c for c in base if c[0] in ("normal", "oblique_45", "grazing_t1", "random")]
        for label in ("zero", "denormal", "1+1ulp", "1-1ulp"):
            cases[label] = few
    return cases


def _check_lanes_match_labels(inputs, labels, cases, deps):
    """Every lane holds the direction cases its label names, for the normal value its label names."""
    for i, label in enumerate(labels):
        parts = dict(p.split("=", 1) for p in label.split(", "))
        by_name = dict(cases[parts["N"]])
        for s in deps:
            assert np.array_equal(inputs[s][i], by_name[parts[s]]), label


def test_adversarial_lanes_are_the_full_product_when_it_fits():
    domains = {"N": Domain("unit"), "L": Domain("hemisphere", of="N"), "V": Domain("hemisphere", of="N")}
    sizes = {s: 3 for s in domains}
    inputs, labels = adversarial_inputs(domains, sizes, np.random.default_rng(7))
    cases = _cases_in_call_order(7, ["N"])
    want = [f"N={n}, L={a[0]}, V={b[0]}" for n in [lab for lab, _ in NORMALS] + ["zero", "denormal", "1+1ulp",
                                                                                  "1-1ulp"]
            for a, b in itertools.product(cases[n], repeat=2)]
    assert labels == want and len(labels) == 3 * 16 ** 2 + 4 * 4 ** 2
    _check_lanes_match_labels(inputs, labels, cases, ["L", "V"])


def test_adversarial_lanes_of_many_hemispheres_are_sampled_without_building_the_product():
    # five hemispheres over one normal: 3 * 16^5 + 4 * 4^5 = 3149824 combinations, 20000 kept (this took minutes)
    deps = [f"H{i}" for i in range(5)]
    domains = {"N": Domain("unit"), **{s: Domain("hemisphere", of="N") for s in deps}}
    t0 = time.perf_counter()
    inputs, labels = adversarial_inputs(domains, {s: 3 for s in domains}, np.random.default_rng(3))
    assert time.perf_counter() - t0 < 30
    assert len(labels) == len(set(labels)) == 20000
    _check_lanes_match_labels(inputs, labels, _cases_in_call_order(3, ["N"]), deps)


# every corpus entry stress raised on (StopIteration, TypeError) or ran past 60 s on with --budget 200
CORPUS_ENTRIES = [
    ("dxsdk9/Direct3D/IrradianceVolume/Wireframe.fx", "WireframePS", []),
    ("monogame/Tests/Assets/Effects/DefinesTest.fx", "PS_Main", MONOGAME + ["-D", "MACRO_DEFINE_TEST=3"]),
    ("monogame/Tests/Assets/Effects/ParserTest.fx", "PS_Main", MONOGAME),
    ("monogame/Tests/Assets/Effects/PreprocessorTest.fx", "PS_Main", MONOGAME),
    ("nvidia/AnisotropicHilight.fx", "anisoPS", []),
    ("nvidia/BumpReflect.fx", "BumpReflectPS", []),
    ("nvidia/BumpyGlossy.fx", "mainPS", []),
    ("nvidia/BumpyGlossyMetal.fx", "mainPS", []),
    ("nvidia/scene_toonEdges.fx", "normPS", []),
    ("nvidia/blinn.fx", "blinn_PS", []),  # its most negative output has -inf components
    ("nvidia/wood.fx", "woodPS", []),
]


@pytest.mark.parametrize("path, entry, defines", CORPUS_ENTRIES, ids=[f"{p}:{e}" for p, e, _ in CORPUS_ENTRIES])
def test_corpus_entries_stress_without_a_traceback(tmp_path, path, entry, defines):
    rc, report = _stress(tmp_path, CORPORA / path, entry, *defines)
    assert rc == 0 and report["lanes"] > report["search_lanes"] > 0
