"""`fxtool stress` judges findings against the entry's declared domain (bench/declared.py): from the spec, else
annotations, else names, else the default; the adversarial search still goes outside, and every finding says
which side it is on. `--fail-on` gates on the inside, `--fail-on-outside` adds the rest."""
import json
import os

import jsonschema
import numpy as np
import pytest

import fxtool
from fxtool.bench.declared import DEFAULT_BOUND, declared_domains, is_direction_name
from fxtool.bench.domains import Domain
from fxtool.bench.entry import entry_inputs, entry_uniforms, find_entry
from fxtool.bench.schema import STRESS_SCHEMA
from fxtool.bench.spec import load_spec
from fxtool.cli import main
from helpers import REPO

UI = os.path.join(os.path.dirname(__file__), "fixtures", "ui_range.fx")
FX = os.path.join(str(REPO), "samples", "brdf", "oren_nayar.fx")
SPEC = os.path.join(str(REPO), "samples", "brdf", "bench.toml")


def _stress(tmp_path, fx, entry, *extra):
    out = tmp_path / f"{entry}.json"
    rc = main(["stress", fx, "--entry", entry, "--budget", "300", "--report", str(out), *extra])
    report = json.loads(out.read_text())
    jsonschema.validate(report, STRESS_SCHEMA)
    return rc, report


def test_domain_from_annotations_names_and_default():
    effect = fxtool.load(UI)
    fn = find_entry(effect, "ps_main")
    d = declared_domains(entry_inputs(fn), entry_uniforms(effect, fn)).describe()
    assert d["uniforms"] == {"gloss": {"domain": "[0.0, 1.0]", "source": "annotation"},
                             "tint": {"domain": "[0.0, 1.0]", "source": "annotation"},
                             "exposure": {"domain": f"[{-DEFAULT_BOUND!r}, {DEFAULT_BOUND!r}]", "source": "default"}}
    assert d["inputs"] == {"TEXCOORD0": {"domain": "unit", "source": "name"},
                           "TEXCOORD1": {"domain": f"[{-DEFAULT_BOUND!r}, {DEFAULT_BOUND!r}]", "source": "default"}}
    for name in ("normal_world", "input.dir_to_light_world", "lightDir", "view", "half_tangent"):
        assert is_direction_name(name), name
    for name in ("light_pos_world", "uv_texture", "albedo", "light_color"):
        assert not is_direction_name(name), name


def test_lane_membership_unit_hemisphere_range():
    from fxtool.bench.declared import Declared
    dec = Declared({"N": (Domain("unit"), "spec"), "L": (Domain("hemisphere", of="N"), "spec"),
                    "S": (Domain("range", lo=0.0, hi=1.0), "spec")}, {"k": (Domain("range", lo=0.0, hi=1.0), "spec")})
    one = np.float32(1.0)
    n = np.array([[0, 0, 1], [0, 0, np.nextafter(one, np.float32(2))], [0, 0, 0], [0, 0, 1e-40], [0, 0, 1]],
                 np.float32)
    light = np.array([[0, 0, 1], [1, 0, 0], [0, 0, 1], [0, 0, 1], [0, 0.6, -0.8]], np.float32)
    s = np.array([[0.5], [1.0], [0.5], [0.5], [0.0]], np.float32)
    # a unit normal (also 1 ulp long), a grazing light, in-range scalars: inside; zero or denormal normals and
    # a light below the horizon: outside
    assert dec.lanes_inside({"N": n, "L": light, "S": s}, {"k": 0.5}, 5).tolist() == [True, True, False, False, False]
    assert not dec.lanes_inside({"N": n, "L": light, "S": s}, {"k": 1e20}, 5).any()
    assert not dec.lanes_inside({"N": n, "L": light, "S": s + 2}, {"k": 0.5}, 5).any()


@pytest.fixture(scope="module")
def ui_report(tmp_path_factory):
    return _stress(tmp_path_factory.mktemp("ui"), UI, "ps_main", "--fail-on", "nan,inf,negative")


def test_nan_past_uimax_is_outside_and_passes_fail_on(ui_report):
    rc, r = ui_report
    assert rc == 0 and not r["failed"] and not r["fail_on_outside"]
    assert r["counts"] == {"nan": 0, "inf": 0, "negative": 0}
    assert r["counts_outside"]["nan"] > 0
    nan = r["findings"]["nan"]
    assert nan and all(not ex["in_domain"] and ex["uniforms"]["gloss"] == 1e20 for ex in nan)
    # the birth is located at the sqrt, outside the domain
    sites = [s for s in r["hidden_nonfinite"] if "sqrt" in s["op"]]
    assert sites and all(not s["in_domain"] for s in sites)
    # by hand: sqrt(1 - 1e20) is NaN in float32, sqrt(1 - 1) is 0
    with np.errstate(invalid="ignore"):
        assert np.isnan(np.sqrt(np.float32(1) - np.float32(1e20))) and np.sqrt(np.float32(0)) == 0


def test_fail_on_outside_adds_the_rest(tmp_path, capsys):
    rc, r = _stress(tmp_path, UI, "ps_main", "--fail-on", "nan,inf,negative", "--fail-on-outside")
    assert rc == 1 and r["failed"] and r["fail_on_outside"]
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert lines[1].startswith("  domain: TEXCOORD0 unit (name), TEXCOORD1 [-10000.0, 10000.0] (default), ")
    inside = lines.index("  inside the domain:")
    outside = next(i for i, ln in enumerate(lines) if ln.startswith("  outside the domain"))
    assert inside < outside and lines[inside + 1] == "    outputs: 0 NaN, 0 Inf, 0 negative"
    assert "(inside and outside the domain): FAILED" in text
    assert main(["stress", UI, "--entry", "ps_main", "--fail-on-outside"]) == 2  # needs --fail-on


@pytest.fixture(scope="module")
def rewrite(tmp_path_factory):
    return _stress(tmp_path_factory.mktemp("rw"), FX, "ps_on_rewrite", "--spec", SPEC, "--fail-on", "hidden",
                   "--from-lint")


def test_rewrite_fails_on_the_nan_born_in_normalize_inside_the_domain(rewrite):
    rc, r = rewrite
    assert rc == 1 and r["failed"]
    lines = open(FX, encoding="utf-8").read().splitlines()
    light_plane = lines.index("   float3 light_plane = normalize(light - cos_theta.x * normal);") + 1
    view = lines.index("   float3 view = normalize(input.view_world);", 60) + 1
    inside = {s["line"] for s in r["hidden_nonfinite"] if s["in_domain"] and s["hidden_lanes"]}
    assert light_plane in inside
    # zero and denormal view vectors are outside the spec's hemisphere: their normalize births are too
    assert view not in {s["line"] for s in r["hidden_nonfinite"] if s["in_domain"]}
    assert view in {s["line"] for s in r["hidden_nonfinite"] if not s["in_domain"]}
    site = next(s for s in r["hidden_nonfinite"] if s["line"] == light_plane and s["in_domain"])
    ns = {}
    exec(site["examples"][0]["test_case"], {}, ns)
    n, light = (np.array(ns["inputs"][k][0], np.float64) for k in ("TEXCOORD0", "TEXCOORD1"))
    assert abs(np.linalg.norm(n) - 1) < 1e-6 and abs(np.linalg.norm(light) - 1) < 1e-6 and n @ light >= 0
    assert r["domain"]["inputs"]["TEXCOORD1"] == {"domain": "hemisphere:TEXCOORD0", "source": "spec"}
    assert r["domain"]["uniforms"]["roughness"] == {"domain": "[0.0, 1.0]", "source": "spec"}


def test_from_lint_says_where_each_hazard_was_reproduced(rewrite):
    _, r = rewrite
    by_line = {h["line"]: h for h in r["from_lint"]}
    lines = open(FX, encoding="utf-8").read().splitlines()
    light_plane = lines.index("   float3 light_plane = normalize(light - cos_theta.x * normal);") + 1
    angle_plane = lines.index("   float3 light_plane = normalize(light - dot(normal, light) * normal);") + 1
    assert by_line[light_plane]["reproduced"] == "inside" and by_line[light_plane]["evidence"]["in_domain"]
    assert by_line[angle_plane]["reproduced"] == "no"
    assert {h["reproduced"] for h in r["from_lint"]} <= {"inside", "outside", "no"}


def test_dot_form_passes_every_kind_inside_the_domain(tmp_path):
    rc, r = _stress(tmp_path, FX, "ps_on_dot", "--spec", SPEC, "--fail-on", "nan,inf,negative,hidden")
    assert rc == 0 and not r["failed"]
    assert not [s for s in r["hidden_nonfinite"] if s["in_domain"]]


def test_bench_and_stress_agree_on_the_spec_domains(tmp_path):
    """Every entry the bench spec measures gets the spec's domains in stress, for inputs and swept uniforms."""
    spec = load_spec(SPEC)
    effect = fxtool.load(FX)
    for v in spec.variants:
        fn = find_entry(effect, v.entry)
        dec = declared_domains(entry_inputs(fn), entry_uniforms(effect, fn), spec)
        for sem, (d, source) in dec.inputs.items():
            assert (d, source) == (spec.inputs[sem], "spec"), (v.entry, sem)
        for name, (d, source) in dec.uniforms.items():
            flat = np.ravel(spec.uniforms[name]).astype(float)
            assert (d.lo, d.hi, source) == (flat.min(), flat.max(), "spec"), (v.entry, name)
    # a spec written another way that bench accepts (lower-case semantics, range strings) means the same
    alt = tmp_path / "alt.toml"
    alt.write_text(f'effect = "{FX}"\nreference = "ps_lambert"\n[inputs]\ntexcoord0 = "unit"\n'
                   'texcoord1 = "hemisphere:texcoord0"\ntexcoord2 = "range:0:1"\n'
                   '[uniforms]\nalbedo = [0.5, 0.5, 0.5]\n')
    rc, r = _stress(tmp_path, FX, "ps_lambert", "--spec", str(alt))
    assert r["domain"]["inputs"]["TEXCOORD1"] == {"domain": "hemisphere:TEXCOORD0", "source": "spec"}
    assert r["domain"]["uniforms"]["albedo"] == {"domain": "[0.5, 0.5]", "source": "spec"}


@pytest.mark.parametrize("effect, entry, held", [
    ("HDRFormats/HDRFormats.fx", "BloomPS", {"uniforms": ["g_avSampleOffsets", "g_avSampleWeights"],
                                            "textures": ["s0"]}),
    # bTexture takes the first pass's compile argument (true), the default of an entry run on its own
    ("BasicHLSL/BasicHLSL.fx", "RenderScenePS", {"uniforms": [], "textures": ["MeshTextureSampler"]}),
])
def test_an_entry_with_textures_and_unset_uniforms_runs_with_them_held_fixed(tmp_path, capsys, effect, entry,
                                                                            held):
    from helpers import CORPUS
    rc, report = _stress(tmp_path, str(CORPUS / effect), entry)
    assert rc == 0
    assert report["held_fixed"] == held
    assert report["lanes"] > 0 and report["counts"]["nan"] == 0
    # the texture is sampled: outputs differ between lanes (a missing texture would have raised)
    assert report["largest_errors"] and len({tuple(e["output"]) for e in report["largest_errors"]}) > 1
    assert "held fixed (random, seed 0; not searched): " in capsys.readouterr().out
