"""Tests of the value-range analysis (proc/ranges.py): bounds checked against NumPy evaluation of the same math
on random and adversarial inputs (soundness), hand-derived bounds (precision), and linear cost."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import fxtool
from fxtool.ir import nodes as N
from fxtool.proc import ranges

PS = """
float4 ps_main(float3 normal_in : TEXCOORD0, float3 light_in : TEXCOORD1, float3 view_in : TEXCOORD2,
               float c : TEXCOORD3) : COLOR
{{
   float3 n = normalize(normal_in);
   float3 l = normalize(light_in);
   float3 v = normalize(view_in);
   {body}
   return float4(0, 0, 0, 1);
}}
technique t {{ pass p {{ PixelShader = compile ps_3_0 ps_main(); }} }}
"""


def local_ranges(body: str) -> dict:
    effect = fxtool.loads(PS.format(body=body), "ranges.fx")
    fn = effect.function("ps_main")
    res = ranges.analyze_function(fn)
    src = PS.format(body=body).splitlines()
    res.source_line = next((i for i, t in enumerate(src, 1) if "= normalize(light_plane_raw)" in t), None)
    return {v.name: res.ranges[id(v.init)] for v in fn.locals if v.init is not None}, res


def unit(rng, k):
    x = rng.normal(size=(k, 3))
    return x / np.linalg.norm(x, axis=1, keepdims=True)


def directions(seed=1, k=20000):
    """Random unit vectors plus the adversarial cases of the Oren-Nayar forms (docs/design.md): light = v = n,
    light = n, light = -v, near-normal."""
    rng = np.random.default_rng(seed)
    n, light, v = unit(rng, k), unit(rng, k), unit(rng, k)
    light[:100] = n[:100]
    v[:50] = n[:50]
    v[100:200] = -light[100:200]
    eps = 1e-4 * unit(rng, 100)
    light[200:300] = (n[200:300] + eps) / np.linalg.norm(n[200:300] + eps, axis=1, keepdims=True)
    c = rng.normal(scale=2.0, size=k)
    c[:10] = [0, 1, -1, 1 + 1e-7, 1e-30, 3, -3, 0.5, 1e6, -1e6]
    return n, light, v, c


def dot(a, b):
    return np.sum(a * b, axis=1)


def inside(values, r, tol=1e-9):
    return bool(np.all(values >= r.lo - tol) and np.all(values <= r.hi + tol))


def test_oren_nayar_rewrite_ranges_are_sound_and_tight():
    rs, res = local_ranges("""
   float2 cos_theta = saturate(float2(dot(n, l), dot(n, v)));
   float2 cos_theta2 = cos_theta * cos_theta;
   float sin_theta = sqrt((1 - cos_theta2.x) * (1 - cos_theta2.y));
   float3 light_plane_raw = l - cos_theta.x * n;
   float3 light_plane = normalize(light_plane_raw);
   float denom = max(cos_theta.x, cos_theta.y);
   float s = dot(l, v) - dot(n, l) * dot(n, v);
   float guarded = max(max(dot(n, l), dot(n, v)), 1e-6);
""")
    n, light, v, _ = directions()
    cos_theta = np.clip(np.stack([dot(n, light), dot(n, v)], axis=1), 0, 1)
    cos2 = cos_theta * cos_theta
    sin_theta = np.sqrt((1 - cos2[:, 0]) * (1 - cos2[:, 1]))
    raw = light - cos_theta[:, :1] * n
    length = np.linalg.norm(raw, axis=1)
    denom = cos_theta.max(axis=1)
    s = dot(light, v) - dot(n, light) * dot(n, v)
    assert inside(cos_theta, rs["cos_theta"]) and (rs["cos_theta"].lo, rs["cos_theta"].hi) == (0, 1)
    assert inside(cos2, rs["cos_theta2"]) and (rs["cos_theta2"].lo, rs["cos_theta2"].hi) == (0, 1)
    assert inside(sin_theta, rs["sin_theta"])
    r = rs["light_plane_raw"]
    assert np.all(length >= r.len_lo - 1e-9) and np.all(length <= r.len_hi + 1e-9)
    # hand-derived: |l - k n| with |l| = |n| = 1, k in [0, 1] lies in [|1 - 1|, 1 + 1]; l = n reaches 0
    assert (r.len_lo, r.len_hi) == (0.0, 2.0)
    assert length[:100].max() < 1e-6
    assert inside(denom, rs["denom"]) and (rs["denom"].lo, rs["denom"].hi) == (0, 1) and denom[:50].max() > 0
    assert inside(s, rs["s"])
    assert rs["guarded"].lo == pytest.approx(1e-6)
    # only the normalize; the divisors above are not divided by yet
    assert [(h.kind, h.node.span.line) for h in res.hazards] == [("normalize", res.source_line)]


def test_projection_onto_plane_and_halfway_can_be_zero_but_offsets_cannot():
    rs, _ = local_ranges("""
   float3 plane = l - n * dot(n, l);
   float3 halfway = l + v;
   float3 offset = n * 0.5 + float3(2, 0, 0);
   float3 shifted = l - n * 0.5;
""")
    n, light, v, _ = directions(seed=2)
    for name, values in (("plane", light - n * dot(n, light)[:, None]), ("halfway", light + v),
                         ("offset", n * 0.5 + np.array([2.0, 0, 0])), ("shifted", light - n * 0.5)):
        length = np.linalg.norm(values, axis=1)
        r = rs[name]
        assert np.all(length >= r.len_lo - 1e-9) and np.all(length <= r.len_hi + 1e-9), name
    assert rs["plane"].len_lo == 0.0 and rs["halfway"].len_lo == 0.0
    # hand-derived: |(2,0,0)| - |0.5 n| = 1.5 and |l| - |0.5 n| = 0.5
    assert rs["offset"].len_lo == pytest.approx(1.5)
    assert rs["shifted"].len_lo == pytest.approx(0.5)


def test_scalar_domains_against_numpy():
    rs, res = local_ranges("""
   float one_minus_c2 = 1 - c * c;
   float sq = c * c;
   float s = saturate(c);
   float bounded = s * 2 - 1;
   float ac = acos(dot(n, l));
   float wide = dot(n, l) * 1.5;
   float sum_sq = 1 + c * c;
   float clamped = clamp(c, -0.25, 0.75);
   float lo_bound = max(c, 1e-6);
   float sel = c > 0 ? s : -s;
""")
    n, light, _, c = directions(seed=3)
    s = np.clip(c, 0, 1)
    checks = {"one_minus_c2": 1 - c * c, "sq": c * c, "s": s, "bounded": s * 2 - 1,
              "ac": np.arccos(np.clip(dot(n, light), -1, 1)), "wide": dot(n, light) * 1.5, "sum_sq": 1 + c * c,
              "clamped": np.clip(c, -0.25, 0.75), "lo_bound": np.maximum(c, 1e-6), "sel": np.where(c > 0, s, -s)}
    for name, values in checks.items():
        assert inside(values, rs[name]), name
    assert (rs["one_minus_c2"].lo, rs["one_minus_c2"].hi) == (-math.inf, 1.0)
    assert (rs["bounded"].lo, rs["bounded"].hi) == (-1.0, 1.0)
    assert (rs["clamped"].lo, rs["clamped"].hi) == (-0.25, 0.75)
    assert (rs["wide"].lo, rs["wide"].hi) == (-1.5, 1.5)
    assert rs["sq"].zero_if_unknown and not rs["s"].zero_if_unknown
    assert res.hazards == []


def test_unknown_inputs_are_top_and_give_no_hazards():
    rs, res = local_ranges("""
   float3 raw = normalize(normal_in + light_in);
   float q = 1 / c;
   float r = sqrt(c);
   float lg = log(dot(normal_in, light_in));
""")
    assert res.hazards == []


def test_conditions_narrow_ranges():
    rs, res = local_ranges("""
   float d = saturate(dot(n, l));
   float inv = 0;
   if (d > 0)
      inv = 1 / d;
   float e = dot(n, v);
   if (e < 0.25)
      discard;
   float after = e;
   float k = d >= 0.5 ? 1 / d : 0;
""")
    assert res.hazards == []
    assert rs["after"].lo == 0.25 and rs["after"].hi == 1.0


def test_loops_widen_and_cost_is_linear():
    rs, res = local_ranges("""
   float acc = saturate(c);
   for (int i = 0; i < 4; i++)
      acc = acc * 2 - 1;
   float inv = 1 / acc;
""")
    assert res.hazards == []  # acc is unknown after the loop: no claim is made
    counts = []
    for k in (50, 100, 200):
        lines = ["float x0 = saturate(c);"]
        for i in range(1, k):
            lines.append(f"float x{i} = max(x{i - 1} * 0.5 + dot(n, l), 1e-3);")
            if i % 7 == 0:
                lines.append(f"if (x{i} > 0.5) {{ x{i} = x{i} * 0.5; }} else {{ x{i} = 1 / x{i}; }}")
        effect = fxtool.loads(PS.format(body="\n".join(lines)), "linear.fx")
        fn = effect.function("ps_main")
        nodes = sum(1 for _ in N.walk(fn.body))
        calls = []
        original = ranges._Analyzer._expr

        def counting(self, e, _orig=original):
            calls.append(1)
            return _orig(self, e)

        ranges._Analyzer._expr = counting
        try:
            ranges.analyze_function(fn)
        finally:
            ranges._Analyzer._expr = original
        counts.append((len(calls), nodes))
    for evals, nodes in counts:
        assert evals <= 2 * nodes
    assert counts[2][0] / counts[0][0] < 4.5  # 4x the code costs about 4x the evaluations


# ---------------------------------------------------------------------------- hazards through calls
HELPERS = Path(__file__).resolve().parent / "fixtures" / "ranges" / "helper_calls.fx"


def test_a_hazard_inside_a_helper_is_found_from_its_call_and_named_with_it():
    from fxtool.lint import engine
    from fxtool.lint.config import Config
    from test_lint_recovery import expected_markers
    res = engine.lint_file(str(HELPERS), Config(), engine.Options(select=["H"]))
    assert sorted((d.span.line, d.code) for d in res.diagnostics) == expected_markers(HELPERS)
    text = HELPERS.read_text().splitlines()
    call_line = next(i for i, t in enumerate(text, 1) if "plane_dir(normal_world, light_world)" in t)
    (d,) = res.diagnostics
    assert d.message.endswith(f"reachable through the call 'plane_dir(normal_world, light_world)' at line {call_line}")
    assert [(sp.line, msg.split("'")[1]) for sp, msg in d.notes] == [(call_line, "plane_dir")]
    # the analysis without calls sees nothing there: parameters alone are unknown
    effect = fxtool.load(str(HELPERS))
    assert ranges.analyze_function(effect.function("plane_dir")).hazards == []


def test_the_helper_hazard_is_real_and_the_guarded_caller_is_clean_in_numpy():
    """Evaluate both entries (float64) where the analysis says NaN is reachable (l = n) and where the guard
    keeps it away (dot(n, l) < 0.99, sampled up to the edge)."""
    effect = fxtool.load(str(HELPERS))
    rng = np.random.default_rng(5)
    # l = n along the axes (normalize is exact there, so l - n * dot(n, l) is exactly 0): NaN in every lane
    axes = np.repeat(np.eye(3) * np.array([[1.0], [-2.0], [0.5]]), 4, axis=0)
    plane = effect.compile_numpy("ps_plane", dtype="float64")
    out = plane({"TEXCOORD0": axes, "TEXCOORD1": axes.copy()}, {})["COLOR0"]
    assert np.isnan(out[:, :3]).all()
    n = rng.normal(size=(256, 3))
    guarded = effect.compile_numpy("ps_guarded", dtype="float64")
    # light directions at angles to n from 0 to 30 degrees: the guard lets through those past ~8.1 degrees
    u = n / np.linalg.norm(n, axis=1, keepdims=True)
    perp = np.cross(u, rng.normal(size=(256, 3)))
    perp /= np.linalg.norm(perp, axis=1, keepdims=True)
    angle = np.linspace(0, np.radians(30), 256)[:, None]
    light = np.cos(angle) * u + np.sin(angle) * perp
    view = rng.normal(size=(256, 3))
    res = guarded({"TEXCOORD0": n, "TEXCOORD1": light, "TEXCOORD2": view}, {"roughness": 0.5})["COLOR0"]
    taken = (u * light).sum(axis=1) < 0.99
    assert taken.any() and (~taken).any() and np.isfinite(res[:, :3]).all()


def test_a_guard_through_a_local_reaches_the_helper_and_a_write_drops_it():
    src = """
float3 plane_dir(float3 n, float3 l) { return normalize(l - n * saturate(dot(n, l))); }
float4 ps_main(float3 n_in : TEXCOORD0, float3 l_in : TEXCOORD1) : COLOR0
{
   float3 n = normalize(n_in);
   float3 l = normalize(l_in);
   float3 d = 0;
   float c = dot(n, l);
   if (c < 0.5) {
      d = plane_dir(n, l);          // guarded: dot(n, l) < 0.5
      l = normalize(l_in + n_in);
      d += plane_dir(n, l);         // l was written: the guard no longer holds
   }
   return float4(d, 1);
}
technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }
"""
    effect = fxtool.loads(src, "guard.fx")
    (h,) = ranges.analyze(effect).hazards
    assert h.kind == "normalize" and h.node.span.line == 2 and [c.span.line for c in h.via] == [12]


def test_a_hand_written_reflection_keeps_the_length():
    r = local_ranges("float3 refl = 2 * dot(v, n) * n - v;")[0]["refl"]
    assert (r.len_lo, r.len_hi) == (1.0, 1.0)
    rng = np.random.default_rng(2)
    n = rng.normal(size=(1000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    v = rng.normal(size=(1000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    refl = 2 * (v * n).sum(axis=1, keepdims=True) * n - v
    assert np.allclose(np.linalg.norm(refl, axis=1), 1.0)
