"""`fxtool stress` on samples/brdf/: it must find, unprompted, the NaN the seed's rewrite makes inside
`normalize` at l = n (hidden by saturate), the negative outputs of the angle form at grazing, and no NaN/Inf
anywhere (not even hidden) in the guarded dot form. Findings are re-checked by hand in NumPy."""
import json
import os

import jsonschema
import numpy as np
import pytest

from brdf_reference import qualitative_on
from fxtool.bench.schema import STRESS_SCHEMA
from fxtool.cli import main
from helpers import REPO

ROOT = str(REPO)
FX = os.path.join(ROOT, "samples", "brdf", "oren_nayar.fx")
SPEC = os.path.join(ROOT, "samples", "brdf", "bench.toml")
BUDGET = "2000"


def _line_of(text: str, needle: str) -> int:
    lines = open(FX, encoding="utf-8").read().splitlines()
    hits = [i + 1 for i, ln in enumerate(lines) if needle in ln]
    assert len(hits) == 1, needle
    return hits[0]


def _stress(tmp_path, entry, *extra):
    out = tmp_path / f"{entry}.json"
    rc = main(["stress", FX, "--entry", entry, "--spec", SPEC, "--budget", BUDGET, "--report", str(out), *extra])
    report = json.loads(out.read_text())
    jsonschema.validate(report, STRESS_SCHEMA)
    return rc, report


def _case(test_case: str):
    ns = {}
    exec(test_case, {}, ns)  # the pasteable literal must really be Python
    return ({k: np.array(v, np.float32) for k, v in ns["inputs"].items()},
            {k: np.asarray(v, np.float32) for k, v in ns["uniforms"].items()})


@pytest.fixture(scope="module")
def rewrite(tmp_path_factory):
    return _stress(tmp_path_factory.mktemp("s"), "ps_on_rewrite", "--fail-on", "hidden")


def test_rewrite_nan_in_normalize_at_l_equals_n_is_found_and_located(rewrite):
    rc, r = rewrite
    assert rc == 1 and r["failed"] and r["checked_mode"]
    line = _line_of(FX, "float3 light_plane = normalize(light - cos_theta.x * normal);")
    sites = [s for s in r["hidden_nonfinite"] if s["line"] == line]
    assert sites, [(s["line"], s["op"]) for s in r["hidden_nonfinite"]]
    site = sites[0]
    assert site["op"] == "normalize" and site["hidden_lanes"] > 0 and site["targets"]["numpy"] == "hidden"
    assert "undefined" in site["targets"]["glsl"]
    cases = [ex for ex in site["examples"] if "TEXCOORD1=normal," in ex["case"] + ","]
    assert cases, [ex["case"] for ex in site["examples"]]
    inputs, uniforms = _case(cases[0]["test_case"])
    n, light = inputs["TEXCOORD0"][0], inputs["TEXCOORD1"][0]
    # by hand, in float32: l = n, so light - saturate(n.l) * n is exactly zero and normalize divides 0 by 0
    nf, lf = n / np.sqrt(np.float32(n @ n)), light / np.sqrt(np.float32(light @ light))
    plane = lf - np.clip(np.float32(nf @ lf), 0, 1) * nf
    assert not plane.any()
    with np.errstate(invalid="ignore"):
        assert np.isnan(plane / np.sqrt(plane @ plane)).all()
    assert np.isfinite(cases[0]["output"]).all()  # ... and saturate hid it in the output


def test_rewrite_nan_outputs_fail_ci(tmp_path):
    rc, r = _stress(tmp_path, "ps_on_rewrite", "--fail-on", "nan")
    assert rc == 1 and r["counts"]["nan"] > 0
    for ex in r["findings"]["nan"]:
        assert "nan" in ex["output"]  # JSON writes non-finite floats as strings
        inputs, _ = _case(ex["test_case"])
        n, light, v = (inputs[k][0] for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
        lengths = [float(np.float32(x @ x)) for x in (n, light, v)]
        with np.errstate(invalid="ignore", divide="ignore"):
            nf, lf, vf = (x / np.sqrt(np.float32(x @ x)) for x in (n, light, v))
            cos_max = max(np.clip(nf @ lf, 0, 1), np.clip(nf @ vf, 0, 1))
        # by hand: a zero-length (or underflowing) input, or both directions grazing: 0 / max(0, 0)
        assert min(lengths) == 0 or cos_max == 0, ex["case"]


def test_angle_form_goes_negative_at_grazing(tmp_path):
    rc, r = _stress(tmp_path, "ps_on_angle", "--fail-on", "negative")
    assert rc == 1 and r["counts"]["negative"] > 0
    m = r["most_negative"]
    assert min(m["output"]) < -0.01
    inputs, uniforms = _case(m["test_case"])
    n, light, v = (inputs[k].astype(np.float64) for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
    nl = float((n @ light.T)[0, 0]) / np.linalg.norm(n) / np.linalg.norm(light)
    nv = float((n @ v.T)[0, 0]) / np.linalg.norm(n) / np.linalg.norm(v)
    assert abs(nl) < 1e-6 and abs(nv) < 1e-6  # both directions graze
    # the model itself is not negative there (hand float64, clamped to the hemisphere like the shader)
    exact = qualitative_on(n, np.where(nl < 0, light - 2 * nl * n, light), np.where(nv < 0, v - 2 * nv * n, v),
                           float(uniforms["roughness"]))
    assert exact[0] >= 0


def test_guarded_dot_form_has_no_nan_anywhere(tmp_path):
    rc, r = _stress(tmp_path, "ps_on_dot", "--fail-on", "nan,inf,negative,hidden")
    assert rc == 0 and not r["failed"]
    assert r["counts"] == {"nan": 0, "inf": 0, "negative": 0}
    assert r["hidden_nonfinite"] == [] and r["checked_mode"]
    assert r["lanes"] >= r["adversarial_lanes"] > 1000 and r["search_lanes"] > 0
    assert set(r["uniform_cases"]) >= {"roughness=zero (0)", "roughness=tiny (1e-08)", "roughness=huge (1e+20)"}


def test_bad_fail_on_kind_is_a_usage_error(capsys):
    assert main(["stress", FX, "--entry", "ps_on_dot", "--fail-on", "nan,oops"]) == 2
    assert "E0806" in capsys.readouterr().err


def test_stress_without_spec_derives_domains(tmp_path, capsys):
    out = tmp_path / "r.json"
    # --json: the old spelling of --report
    rc = main(["stress", FX, "--entry", "ps_lambert", "--budget", "500", "--json", str(out)])
    r = json.loads(out.read_text())
    assert rc == 0 and r["lanes"] > 500
    assert "largest errors" in capsys.readouterr().out


def test_from_lint_confirms_the_rewrite_hazards_with_inputs(tmp_path):
    rc, r = _stress(tmp_path, "ps_on_rewrite", "--from-lint")
    assert r["lint_source"] and r["from_lint"] is not None, r["lint_source"]
    by_line = {h["line"]: h for h in r["from_lint"]}
    light_plane = _line_of(FX, "float3 light_plane = normalize(light - cos_theta.x * normal);")
    division = _line_of(FX, "float diffuse_oren_nayar = cos_phi * sin_theta / max(cos_theta.x, cos_theta.y);")
    assert by_line[light_plane]["code"] == "H001" and by_line[light_plane]["confirmed"]
    assert by_line[division]["code"] == "H002" and by_line[division]["confirmed"]
    inputs, _ = _case(by_line[division]["evidence"]["example"]["test_case"])
    assert inputs["TEXCOORD0"].shape == (1, 3)
    # findings in other entries (the angle form's normalize) are reported as not reachable, not as confirmed
    angle_plane = _line_of(FX, "float3 light_plane = normalize(light - dot(normal, light) * normal);")
    assert not by_line[angle_plane]["confirmed"] and "call tree" in by_line[angle_plane]["why_not"]


def test_gl_target_replays_the_hidden_nan(tmp_path):
    """--gl draws the hidden-NaN lanes in Mesa: the reported verdict matches the pixels it read back."""
    from fxtool.diagnostics import FxError
    try:
        import fxtool
        from fxtool.bench.gl import GLRunner
        GLRunner(fxtool.load(FX), "ps_on_rewrite", size=8)
    except FxError as e:
        pytest.skip(f"gl backend unavailable: {e}")
    rc, r = _stress(tmp_path, "ps_on_rewrite", "--gl")
    line = _line_of(FX, "float3 light_plane = normalize(light - cos_theta.x * normal);")
    site = next(s for s in r["hidden_nonfinite"] if s["line"] == line)
    gl_out = [ex["gl_output"] for ex in site["examples"]]
    assert gl_out and site["targets"]["gl"] in ("hidden", "partly hidden", "visible")
    finite = [all(isinstance(x, float) for x in o) for o in gl_out]
    assert site["targets"]["gl"] == ("hidden" if all(finite) else "partly hidden" if any(finite) else "visible")
    finite = all(finite)
    # Mesa agrees with the NumPy output on these lanes to float32 precision when it hides the NaN
    if finite:
        for ex in site["examples"]:
            assert np.allclose(ex["gl_output"], ex["output"], atol=1e-6)


@pytest.mark.parametrize("argv, code", [
    (["--entry", "ps_missing"], "E0802"),
    (["--entry", "ps_on_dot", "--budget", "-1"], "E0806"),
])
def test_bad_stress_input_is_a_diagnostic(argv, code, capsys):
    assert main(["stress", FX, *argv]) == 2
    err = capsys.readouterr().err
    assert code in err and "Traceback" not in err


def test_input_without_domain_is_a_diagnostic(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(f'effect = "{FX}"\nreference = "ps_on_dot"\n[inputs]\nTEXCOORD0 = "unit"\n')
    assert main(["stress", FX, "--entry", "ps_on_dot", "--spec", str(spec)]) == 2
    assert "E0805" in capsys.readouterr().err
