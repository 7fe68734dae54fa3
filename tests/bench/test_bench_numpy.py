"""`fxtool bench` on samples/brdf/ with the NumPy backend: the error figures of the exact-in-theory variants
agree with the same statistics computed against the hand-written float64 references; JSON follows the schema."""
import json
import os

import jsonschema
import numpy as np
import pytest

import fxtool
from brdf_reference import eon, fujii_on, lambert, qualitative_on
from fxtool.bench.core import make_runner_factory
from fxtool.bench.core import run_bench
from fxtool.bench.entry import bind_sweep, entry_inputs, find_entry
from fxtool.bench.schema import BENCH_SCHEMA
from fxtool.bench.spec import load_spec
from fxtool.cli import main
from helpers import REPO

ROOT = str(REPO)
SPEC = os.path.join(ROOT, "samples", "brdf", "bench.toml")


@pytest.fixture(scope="module")
def bench():
    spec = load_spec(SPEC)
    spec.samples, spec.runs = 20000, 5
    effect = fxtool.load(spec.effect)
    fns = [find_entry(effect, v.entry) for v in spec.variants]
    sweep = bind_sweep(effect, fns, spec.uniforms)
    data = {}
    res = run_bench(spec, make_runner_factory(effect, spec), entry_inputs(fns[0]), sweep, ("numpy",), data=data)
    return spec, res, data


def _hand_reference(model, inputs, u):
    n, light, v = (inputs[k].astype(np.float64) for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
    rough, albedo = float(u["roughness"]), np.asarray(u["albedo"], np.float64)
    if model == "on":
        return qualitative_on(n, light, v, rough)[:, None] * albedo
    if model == "fujii":
        return fujii_on(n, light, v, rough)[:, None] * albedo
    if model == "eon":
        return eon(n, light, v, rough, albedo)
    return lambert(n, light)[:, None] * albedo


MODELS = {"ps_on_dot": "on", "ps_on_angle": "on", "ps_on_rewrite": "on", "ps_on_fujii": "fujii",
          "ps_eon_exact": "eon", "ps_eon_approx": "eon", "ps_lambert": "lambert"}


def test_json_follows_schema(bench):
    _, res, _ = bench
    jsonschema.validate(json.loads(json.dumps(res)), BENCH_SCHEMA)
    assert [r["entry"] for r in res["results"]][0] == "ps_on_dot"
    assert all(r["runs"] == 5 and len(r["times_s"]) == 5 for r in res["results"])


def test_backend_float64_reference_equals_hand_reference(bench):
    _, _, data = bench
    for entry, ref in data["references"].items():
        hand = np.concatenate([_hand_reference(MODELS[entry], i, u) for i, u in data["batches"]])
        assert np.abs(ref - hand).max() < 1e-12, entry


@pytest.mark.parametrize("entry", list(MODELS))
def test_error_figures_agree_with_independent_float64(bench, entry):
    spec, res, data = bench
    row = next(r for r in res["results"] if r["entry"] == entry)
    out = data["outputs"][("numpy", entry)]
    assert out.dtype == np.float32
    hand = np.concatenate([_hand_reference(MODELS[row["reference"]], i, u) for i, u in data["batches"]])
    err = np.abs(out.astype(np.float64) - hand).max(axis=1)
    e = row["errors"]
    assert e["nan"] == 0 and e["inf"] == 0 and e["finite_lanes"] == 20000
    assert e["max_abs"] == pytest.approx(err.max(), rel=1e-6, abs=1e-12)
    assert e["p999_abs"] == pytest.approx(np.percentile(err, 99.9), rel=1e-6, abs=1e-12)
    big = np.abs(hand) >= spec.rel_floor
    rel = np.where(big, np.abs(out - hand) / np.where(big, np.abs(hand), 1), 0).max()
    assert e["max_rel"] == pytest.approx(rel, rel=1e-6, abs=1e-12)
    ulp = np.spacing(np.maximum(np.abs(hand).astype(np.float32), np.finfo(np.float32).tiny)).astype(np.float64)
    assert e["ulp_median"] == pytest.approx(np.median((np.abs(out - hand) / ulp).max(axis=1)), rel=1e-3, abs=1e-3)
    # the worst input, fed back through the hand reference, reproduces the max error
    w = row["worst"]
    ins = {k: np.array([v], np.float32) for k, v in w["inputs"].items()}
    again = np.abs(np.array(w["output"]) - _hand_reference(MODELS[row["reference"]], ins, w["uniforms"])[0]).max()
    assert again == pytest.approx(e["max_abs"], rel=1e-6)


def test_float32_precision_ordering(bench):
    """Sanity, not constants (docs/design.md, Oren-Nayar accuracy): the dot form is the most accurate qualitative
    form."""
    _, res, _ = bench
    e = {r["entry"]: r["errors"]["max_abs"] for r in res["results"]}
    assert e["ps_on_dot"] < 1e-6
    assert e["ps_on_dot"] <= e["ps_on_angle"]
    assert e["ps_eon_approx"] > 10 * e["ps_eon_exact"]  # the polynomial albedo is an approximation


def test_cli_writes_table_json_and_plot(tmp_path, capsys):
    out, png = tmp_path / "b.json", tmp_path / "b.png"
    rc = main(["bench", SPEC, "--samples", "2000", "--runs", "5", "--report", str(out), "--plot", str(png)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "ps_on_rewrite" in text and "max abs" in text
    res = json.loads(out.read_text())
    jsonschema.validate(res, BENCH_SCHEMA)
    from PIL import Image
    img = np.asarray(Image.open(png).convert("L"))
    assert img.shape[0] > 200 and img.std() > 5  # a real figure, not a blank canvas


def test_bad_spec_is_a_diagnostic(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('effect = "x.fx"\nreference = 3\n')
    assert main(["bench", str(bad)]) == 2
    assert "E0800" in capsys.readouterr().err
    bad.write_text("effect = [\n")
    assert main(["bench", str(bad)]) == 2
    assert "not valid TOML" in capsys.readouterr().err
