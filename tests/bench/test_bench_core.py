"""Bench/stress building blocks on plain Python callables: spec parsing, domain samplers, error statistics,
adversarial inputs, hill climbing, and the bench loop with hand-written float64 references."""
import math

import numpy as np
import pytest

from brdf_reference import angles, qualitative_on
from fxtool.bench import adversarial as A
from fxtool.bench import domains as D
from fxtool.bench.core import pareto, run_bench
from fxtool.bench.entry import Port
from fxtool.bench.runners import CallableRunner
from fxtool.bench.spec import parse_spec
from fxtool.bench.stats import error_stats, ulp32
from fxtool.diagnostics import FxError, Span

DOMAINS = {"TEXCOORD0": D.Domain("unit"), "TEXCOORD1": D.Domain("hemisphere", "TEXCOORD0"),
           "TEXCOORD2": D.Domain("hemisphere", "TEXCOORD0")}


def test_parse_domain_forms_and_errors():
    s = Span("x.toml", 1, 1)
    assert D.parse_domain("unit", "i", s) == D.Domain("unit")
    assert D.parse_domain("hemisphere:texcoord", "i", s) == D.Domain("hemisphere", "TEXCOORD0")
    assert D.parse_domain([0, 2.5], "i", s) == D.Domain("range", lo=0.0, hi=2.5)
    assert D.parse_domain("range:-1:1", "i", s) == D.Domain("range", lo=-1.0, hi=1.0)
    for bad in ("sphere", [1, 0], [1], "range:a:b", 3, "hemisphere:"):
        with pytest.raises(FxError) as e:
            D.parse_domain(bad, "inputs.X", s)
        assert e.value.diagnostics[0].code == "E0801"


def test_hemisphere_needs_existing_acyclic_normal():
    with pytest.raises(FxError, match="no domain"):
        D.order({"TEXCOORD1": D.Domain("hemisphere", "TEXCOORD0")})
    with pytest.raises(FxError, match="cyclic"):
        D.order({"A0": D.Domain("hemisphere", "B0"), "B0": D.Domain("hemisphere", "A0")})


def test_samplers_respect_their_domains():
    rng = np.random.default_rng(3)
    doms = dict(DOMAINS, TEXCOORD3=D.Domain("range", lo=0.25, hi=0.5))
    s = D.sample(doms, {"TEXCOORD3": 1}, 5000, rng)
    assert np.allclose(np.linalg.norm(s["TEXCOORD0"], axis=1), 1, atol=1e-12)
    for k in ("TEXCOORD1", "TEXCOORD2"):
        assert np.allclose(np.linalg.norm(s[k], axis=1), 1, atol=1e-12)
        assert (np.sum(s[k] * s["TEXCOORD0"], axis=1) >= -1e-12).all()
    assert s["TEXCOORD3"].shape == (5000, 1) and s["TEXCOORD3"].min() >= 0.25 and s["TEXCOORD3"].max() <= 0.5
    # uniform on the hemisphere: cos(theta) is uniform in [0, 1] (mean 1/2) for area-uniform directions
    cos_t = np.sum(s["TEXCOORD1"] * s["TEXCOORD0"], axis=1)
    assert abs(cos_t.mean() - 0.5) < 0.02


def test_spec_parsing_and_errors(tmp_path):
    spec = parse_spec({"effect": "a.fx", "reference": "ref", "variants": ["v1", {"entry": "v2", "reference": "v2"}],
                       "inputs": {"TEXCOORD0": "unit", "texcoord1": "hemisphere:TEXCOORD0"},
                       "uniforms": {"roughness": [0, 0.5], "albedo": [0.8, 0.8, 0.8]}, "samples": 100},
                      str(tmp_path / "s.toml"))
    assert [v.entry for v in spec.variants] == ["ref", "v1", "v2"]
    assert [v.reference for v in spec.variants] == ["ref", "ref", "v2"]
    assert spec.effect == str(tmp_path / "a.fx") and spec.samples == 100 and spec.runs == 5
    assert "TEXCOORD1" in spec.inputs
    for bad, msg in (({"reference": "r"}, "effect"), ({"effect": "a.fx"}, "reference"),
                     ({"effect": "a.fx", "reference": "r", "samples": 0}, "samples"),
                     ({"effect": "a.fx", "reference": "r", "bogus": 1}, "unknown"),
                     ({"effect": "a.fx", "reference": "r", "uniforms": {"x": "s"}}, "sweep")):
        with pytest.raises(FxError, match=msg):
            parse_spec(bad, "s.toml")


def test_error_stats_on_known_errors():
    ref = np.array([[1.0], [2.0], [0.5], [0.0], [3.0], [1e-4]])
    out = ref.copy()
    out[0, 0] = np.float32(1.0) + np.float32(2 ** -23)  # exactly one float32 ulp above 1
    out[1, 0] = 2.0 + 3e-3
    out[3, 0] = np.nan
    out[4, 0] = -np.inf
    out[5, 0] = 2e-4  # rel error 1 but |ref| < rel_floor: not in max_rel
    st = error_stats(out, ref, rel_floor=1e-3)
    assert st["nan"] == 1 and st["inf"] == 1 and st["negative"] == 1 and st["finite_lanes"] == 4
    assert st["max_abs"] == pytest.approx(3e-3, rel=1e-12)
    assert st["max_rel"] == pytest.approx(1.5e-3, rel=1e-12)
    assert st["worst_lane"] == 1
    # ulps: lane0 = 1 ulp at 1.0; lane1 = 3e-3 / 2^-22; lane2 = 0; lane5 = 1e-4 / ulp(1e-4) = 1e-4 / 2^-37
    assert st["ulp_max"] == pytest.approx(1e-4 / 2 ** -37)
    assert st["ulp_median"] == pytest.approx((1.0 + 3e-3 / 2 ** -22) / 2)
    assert ulp32(np.array([1.0, 0.75, 0.0]))[:2].tolist() == [2 ** -23, 2 ** -24]


def test_p999_is_the_percentile_of_lane_errors():
    ref = np.zeros((10000, 2))
    out = ref.copy()
    out[:, 1] = np.arange(10000) * 1e-6  # lane error = max over components
    st = error_stats(out, ref)
    assert st["p999_abs"] == pytest.approx(np.percentile(np.arange(10000) * 1e-6, 99.9))
    assert st["max_abs"] == pytest.approx(9999e-6)


def test_adversarial_lanes_contain_the_named_cases():
    inputs, labels = A.adversarial_inputs(DOMAINS, {}, np.random.default_rng(0))
    assert len(labels) == len(inputs["TEXCOORD0"]) > 500
    idx = {lab: i for i, lab in enumerate(labels)}
    n, light, v = (inputs[k] for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
    i = idx["TEXCOORD0=z, TEXCOORD1=normal, TEXCOORD2=normal"]
    assert (n[i] == light[i]).all() and (light[i] == v[i]).all()
    i = idx["TEXCOORD0=tilted, TEXCOORD1=grazing_t1, TEXCOORD2=grazing_-t1"]
    assert np.allclose(light[i], -v[i]) and abs(float(np.dot(n[i].astype(float), light[i]))) < 1e-6
    i = idx["TEXCOORD0=z, TEXCOORD1=grazing_t1, TEXCOORD2=grazing_t2"]
    assert abs(float(np.dot(light[i], v[i]))) < 1e-7 and abs(float(n[i] @ light[i])) < 1e-7
    i = idx["TEXCOORD0=z, TEXCOORD1=normal+1ulp, TEXCOORD2=zero"]
    assert np.linalg.norm(light[i].astype(np.float64)) == 1 + 2 ** -23 and not v[i].any()
    i = idx["TEXCOORD0=z, TEXCOORD1=off_normal_1e-7, TEXCOORD2=denormal"]
    ln, nn = light[i].astype(float), n[i].astype(float)
    ang = math.atan2(np.linalg.norm(np.cross(ln, nn)), ln @ nn)
    assert 0 < ang < 1e-6
    assert 0 < abs(v[i]).max() < np.finfo(np.float32).tiny
    assert any(lab.startswith("TEXCOORD0=zero") for lab in labels)
    assert any("below_horizon" in lab for lab in labels)


def test_uniform_cases_add_extremes_for_scalars():
    cases = A.uniform_cases([{"roughness": 0.5, "albedo": [1, 1, 1]}], ["roughness"])
    values = [u["roughness"] for _, u in cases]
    assert values == [0.5, 0.0, 1e-8, 1e-40, 1e20]
    assert all(u["albedo"] == [1, 1, 1] for _, u in cases)


def test_climb_finds_a_narrow_peak_random_sampling_misses():
    """Error that peaks sharply 1e-6 rad around a direction; hill climbing from a coarse start reaches it."""
    target = np.array([0.6, 0.0, 0.8])
    doms = {"TEXCOORD0": D.Domain("unit")}

    def error_of(inputs):
        d = inputs["TEXCOORD0"].astype(np.float64)
        ang = np.arccos(np.clip(d @ target, -1, 1))
        return 1.0 / (ang + 1e-6)

    rng = np.random.default_rng(5)
    rand = A.random_inputs(doms, {}, 4000, rng)
    random_best = error_of(rand).max()
    pop, err, used = A.climb(error_of, doms, {}, 4000, np.random.default_rng(5))
    assert used <= 4000
    assert err[0] > 50 * random_best  # within ~1e-4 rad of the peak, far closer than the best random lane
    assert err[0] == pytest.approx(error_of({"TEXCOORD0": pop["TEXCOORD0"][:1]})[0])


def _f32_dot_form(inputs, uniforms):
    """The guarded dot form computed in float32 NumPy: a stand-in for a backend-compiled variant."""
    f = np.float32
    n, light, v = (inputs[k] / np.linalg.norm(inputs[k], axis=1, keepdims=True)
                   for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2"))
    nl = np.clip(np.sum(n * light, axis=1), 0, 1)
    nv = np.clip(np.sum(n * v, axis=1), 0, 1)
    s = np.sum(light * v, axis=1) - nl * nv
    r2 = uniforms["roughness"] * uniforms["roughness"]
    a = f(1) - f(0.5) * r2 / (r2 + f(0.33))
    b = f(0.45) * r2 / (r2 + f(0.09))
    return {"COLOR0": (nl * (a + b * np.maximum(0, s) / np.maximum(np.maximum(nl, nv), f(1e-7))))[:, None]}


def _f64_reference(inputs, uniforms):
    return {"COLOR0": qualitative_on(inputs["TEXCOORD0"], inputs["TEXCOORD1"], inputs["TEXCOORD2"],
                                     float(uniforms["roughness"]))[:, None]}


def test_run_bench_on_callables_measures_error_against_the_reference():
    spec = parse_spec({"effect": "x.fx", "reference": "ref", "variants": ["dot"], "samples": 20000, "runs": 5,
                       "inputs": {"TEXCOORD0": "unit", "TEXCOORD1": "hemisphere:TEXCOORD0",
                                  "TEXCOORD2": "hemisphere:TEXCOORD0"}, "uniforms": {"roughness": [0.25, 1.0]}})
    fns = {"ref": _f64_reference, "dot": _f32_dot_form}

    def make_runner(backend, entry, dtype):
        fn = _f64_reference if dtype == "float64" else fns[entry]
        return CallableRunner(fn, dtype=dtype)

    ports = [Port(f"TEXCOORD{i}", 3, f"input.t{i}", Span("x", 1, 1)) for i in range(3)]
    sweep = [{"roughness": np.float64(0.25)}, {"roughness": np.float64(1.0)}]
    res = run_bench(spec, make_runner, ports, sweep, backends=("numpy",))
    rows = {r["entry"]: r for r in res["results"]}
    assert res["samples"] == 20000 and res["schema"] == "fxtool.bench/1"
    dot = rows["dot"]
    assert dot["runs"] == 5 and dot["lanes_timed"] == 20000 and dot["speed_vs_reference"] > 0
    assert rows["ref"]["speed_vs_reference"] == pytest.approx(1.0)
    # Recompute the worst lane's error by hand from the reported inputs.
    w = dot["worst"]
    ins = {k: np.array([w["inputs"][k]]) for k in w["inputs"]}
    again = abs(_f32_dot_form({k: a.astype(np.float32) for k, a in ins.items()},
                              {"roughness": np.float32(w["uniforms"]["roughness"])})["COLOR0"][0, 0]
                - _f64_reference(ins, w["uniforms"])["COLOR0"][0, 0])
    assert again == pytest.approx(dot["errors"]["max_abs"], rel=1e-6)
    assert 0 < dot["errors"]["max_abs"] < 1e-5  # float32 rounding, not a formula error
    assert dot["errors"]["nan"] == 0 and dot["errors"]["finite_lanes"] == 20000


def test_pareto_front():
    pts = [(1.0, 1e-3), (2.0, 1e-6), (3.0, 1e-5), (0.5, 1e-1), (2.0, 1e-3)]
    assert pareto(pts) == [0, 1, 3]


def test_hand_references_agree_with_each_other():
    """The angle-form reference and the dot identity s = l.v - (n.l)(n.v) = cos dphi sin ti sin tr, in float64."""
    rng = np.random.default_rng(11)
    s = D.sample(DOMAINS, {}, 2000, rng)
    n, light, v = s["TEXCOORD0"], s["TEXCOORD1"], s["TEXCOORD2"]
    ti, tr, cos_dphi = angles(n, light, v)
    dot_s = np.sum(light * v, axis=1) - np.sum(n * light, axis=1) * np.sum(n * v, axis=1)
    assert np.allclose(dot_s, cos_dphi * np.sin(ti) * np.sin(tr), atol=1e-12)
    nl, nv = np.sum(n * light, axis=1), np.sum(n * v, axis=1)
    dot_form = nl * (1 - 0.5 * 0.25 / 0.58 + 0.45 * 0.25 / 0.34 * np.maximum(0, dot_s) / np.maximum(nl, nv))
    assert np.allclose(qualitative_on(n, light, v, 0.5), dot_form, atol=1e-10)


def test_climb_respects_a_small_budget():
    calls = []

    def error_of(inputs):
        calls.append(len(inputs["TEXCOORD0"]))
        return np.zeros(len(inputs["TEXCOORD0"]))

    doms = {"TEXCOORD0": D.Domain("unit")}
    assert A.climb(error_of, doms, {}, 0, np.random.default_rng(0))[2] == 0 and not calls
    _, _, used = A.climb(error_of, doms, {}, 10, np.random.default_rng(0))
    assert used == sum(calls) <= 10


def test_progress_bar_draws_on_its_stream_only_when_enabled():
    import io

    from fxtool.bench.report import Progress
    s = io.StringIO()
    Progress(enabled=True, stream=s)(3, 6, "ps_on_dot on numpy")
    assert s.getvalue().startswith("\r[" + "#" * 15 + "." * 15 + "] 3/6 ps_on_dot")
    quiet = io.StringIO()
    Progress(enabled=False, stream=quiet)(3, 6, "x")
    assert quiet.getvalue() == ""


def test_uniform_cases_label_matrix_and_vector_uniforms():
    """A sweep case's label spells each value: a number, or a vector's or a matrix's components (a 4x4 uniform
    parameter of a vertex shader raised TypeError here: NVIDIA DebugSpaces.fx worldVS)."""
    m = np.arange(16, dtype=np.float64).reshape(4, 4)
    cases = A.uniform_cases([{"gain": np.float64(0.5), "tint": np.array([1.0, 0.25]), "xf": m}], [])
    assert cases[0][0] == "gain=0.5, tint=[1, 0.25], xf=[" + ", ".join(str(i) for i in range(16)) + "]"
