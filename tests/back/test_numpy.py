"""NumPy backend: HLSL semantics, control flow under masks, NaN checks, against hand-written references (textures
and derivatives: test_numpy_sampling.py)."""
import math
import re

import numpy as np
import pytest

import fxtool
from fxtool.back.numpy import compile_entry, compile_pass, generate_source

from helpers import SAMPLES


def load_text(text, name="test.fx"):
    return fxtool.loads(text, filename=name)


# --------------------------------------------------------------------------- scalar semantics
SEMANTICS_FX = r"""
float4x4 M;
float3x4 R;
struct vs_out {
   float4 a : TEXCOORD0;  float4 b : TEXCOORD1;  float4 c : TEXCOORD2;  float4 d : TEXCOORD3;
   float4 e : TEXCOORD4;  float4 f : TEXCOORD5;  float4 g : TEXCOORD6;  float4 h : TEXCOORD7;
   float4 pos : POSITION;
};
vs_out vs_main(float4 x : TEXCOORD0, float4 y : TEXCOORD1)
{
   vs_out output;
   output.a = float4(fmod(x.x, y.x), frac(x.y), round(x.z), trunc(x.w));
   output.b = float4(saturate(x.x), max(x.y, y.y), min(x.z, y.z), clamp(x.w, -0.5, 0.5));
   int i = (int)x.x;
   int j = (int)y.x;
   output.c = float4(i / j, i % j, (float)(uint)abs(i) * 2, (x.y > 0 ? 1 : -1));
   float4 v = x;
   v.zx = float2(10, 20);
   v[1] = 30;
   output.d = v;
   output.e = mul(x, M);
   output.f = float4(mul(M, x).xyz, M._m12);
   output.g = float4(mul(x.xyz, R).xyz, M[2].w);
   bool4 gt = x > y;
   output.h = float4(any(gt), all(gt), (float)gt.y, (x < y).x ? 5 : 6);
   output.pos = (x > 0) ? x : y;
   return output;
}
"""


@pytest.fixture(scope="module")
def semantics():
    return compile_entry(load_text(SEMANTICS_FX), "vs_main", stage="vertex")


def run_sem(shader, x, y, M=None, R=None):
    M = np.arange(16, dtype=np.float64).reshape(4, 4) / 7 - 1 if M is None else M
    R = np.arange(12, dtype=np.float64).reshape(3, 4) / 5 - 1 if R is None else R
    return shader({"TEXCOORD0": np.asarray(x, np.float32), "TEXCOORD1": np.asarray(y, np.float32)},
                  {"M": M, "R": R}), M, R


def test_fmod_frac_round_trunc(semantics):
    x = [[-5.5, -1.25, -2.5, -2.7], [5.5, 1.25, 2.5, 2.7], [7.0, 0.0, 0.49999997, -0.5], [1, 3.5, -0.5, 0]]
    y = [[2.0, 0, 0, 0], [-2.0, 0, 0, 0], [-3.0, 0, 0, 0], [0.0, 0, 0, 0]]
    out, _, _ = run_sem(semantics, x, y)
    a = out["TEXCOORD0"]
    # fmod keeps the sign of x; frac = x - floor(x); round is half away from zero
    assert a[0].tolist() == [-1.5, 0.75, -3.0, -2.0]
    assert a[1].tolist() == [1.5, 0.25, 3.0, 2.0]
    assert a[2, :3].tolist() == [1.0, 0.0, 0.0] and a[2, 3] == 0.0
    assert np.isnan(a[3, 0])  # fmod(1, 0)
    assert a[3, 1:3].tolist() == [0.5, -1.0]


def test_nan_rules_of_min_max_saturate(semantics):
    nan = np.nan
    x = [[nan, nan, nan, nan], [2.0, 1.0, 1.0, 0.7]]
    y = [[0.0, 3.0, 4.0, 0.0], [0.0, nan, nan, 0.0]]
    out, _, _ = run_sem(semantics, x, y)
    b = out["TEXCOORD1"]
    assert b[0].tolist() == [0.0, 3.0, 4.0, -0.5]  # saturate(NaN) = 0, max(NaN, 3) = 3, clamp(NaN) = lower bound
    assert b[1].tolist() == [1.0, 1.0, 1.0, 0.5]


def test_integer_arithmetic_and_casts(semantics):
    x = [[-7.9, 1, 0, 0], [7.2, -1, 0, 0], [-7.0, 1, 0, 0]]
    y = [[2.5, 0, 0, 0], [-2.0, 0, 0, 0], [-4.0, 0, 0, 0]]
    out, _, _ = run_sem(semantics, x, y)
    c = out["TEXCOORD2"]
    # (int) truncates toward zero; / and % truncate like C
    assert c[0].tolist() == [-3.0, -1.0, 14.0, 1.0]
    assert c[1].tolist() == [-3.0, 1.0, 14.0, -1.0]
    assert c[2].tolist() == [1.0, -3.0, 14.0, 1.0]


def test_swizzle_and_index_writes(semantics):
    x = [[1, 2, 3, 4], [5, 6, 7, 8]]
    out, _, _ = run_sem(semantics, x, np.zeros((2, 4)))
    assert out["TEXCOORD3"].tolist() == [[20, 30, 10, 4], [20, 30, 10, 8]]


def test_mul_forms_row_vector_convention(semantics):
    rng = np.random.default_rng(1)
    x = rng.uniform(-1, 1, (5, 4))
    out, M, R = run_sem(semantics, x, np.zeros((5, 4)))
    M32, R32, x32 = M.astype(np.float32), R.astype(np.float32), x.astype(np.float32)
    e_ref = np.array([[sum(x32[n, k] * M32[k, j] for k in range(4)) for j in range(4)] for n in range(5)])
    f_ref = np.array([[sum(M32[i, k] * x32[n, k] for k in range(4)) for i in range(3)] + [M32[1, 2]] for n in range(5)])
    g_ref = np.array([[sum(x32[n, k] * R32[k, j] for k in range(3)) for j in range(3)] + [M32[2, 3]] for n in range(5)])
    np.testing.assert_allclose(out["TEXCOORD4"], e_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(out["TEXCOORD5"], f_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(out["TEXCOORD6"], g_ref, rtol=1e-5, atol=1e-6)


def test_bool_vectors_and_componentwise_ternary(semantics):
    x = [[1, 2, 3, 4], [-1, 5, -3, 0]]
    y = [[0, 0, 0, 0], [0, 9, 0, 1]]
    out, _, _ = run_sem(semantics, x, y)
    assert out["TEXCOORD7"].tolist() == [[1, 1, 1, 6], [0, 0, 0, 5]]
    assert out["POSITION0"].tolist() == [[1, 2, 3, 4], [0, 5, 0, 1]]


# --------------------------------------------------------------------------- control flow
CONTROL_SRC = r"""
float threshold = 0.5;
int steps = 4;
float4 weights[4];

struct ps_in { float4 a : TEXCOORD0; float k : TEXCOORD1; };

float helper(float x, out float y, inout float z)
{
   y = x * 2;
   z = z + 1;
   if (x < 0) return -x;
   return x;
}

float4 ps_main(ps_in input) : COLOR
{
   float4 acc = 0;
   float x = input.a.x;
   if (x > threshold) { acc.x = 1; } else { acc.x = 2; acc.y = x; }
   int i = 0;
   float s = 0;
   for (i = 0; i < 10; i++) {
      if (i >= (int)(input.k * 5)) break;
      if (i == 1) continue;
      s += i;
   }
   acc.z = s;
   float t = 0;
   for (int j = 0; j < steps; j++) {
      t += weights[j].x;
   }
   int idx = (int)(abs(input.a.y) * 3.99);
   float w = weights[idx].y;
   float arr[3] = {1, 2, 3};
   arr[idx % 3] = 10;
   float y, z = 5;
   float h = helper(input.a.z, y, z);
   acc.w = t + w + arr[0] + arr[1] + arr[2] + h + y + z;
   while (acc.y < 3) { acc.y += 1.5; }
   if (input.a.w < -0.5) discard;
   if (input.a.w > 0.8) return float4(9, 9, 9, 9);
   return acc;
}
technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }
"""


def control_reference(a, k, threshold, steps, weights):
    """The shader above, one lane at a time, written directly in Python."""
    acc = [0.0, 0.0, 0.0, 0.0]
    x = a[0]
    if x > threshold:
        acc[0] = 1.0
    else:
        acc[0] = 2.0
        acc[1] = x
    s = 0
    for i in range(10):
        if i >= int(k * 5):
            break
        if i == 1:
            continue
        s += i
    acc[2] = s
    t = sum(weights[j][0] for j in range(steps))
    idx = int(abs(a[1]) * 3.99)
    w = weights[idx][1]
    arr = [1.0, 2.0, 3.0]
    arr[idx % 3] = 10.0
    y, z = a[2] * 2, 6.0
    h = -a[2] if a[2] < 0 else a[2]
    acc[3] = t + w + sum(arr) + h + y + z
    while acc[1] < 3:
        acc[1] += 1.5
    discarded = a[3] < -0.5
    if a[3] > 0.8:
        return [9.0] * 4, discarded
    return acc, discarded


def test_control_flow_matches_per_lane_reference():
    shader = compile_entry(load_text(CONTROL_SRC), "ps_main")
    rng = np.random.default_rng(7)
    n = 400
    a = rng.uniform(-1, 1, (n, 4)).astype(np.float32)
    k = rng.uniform(-0.5, 2.5, n).astype(np.float32)
    weights = rng.uniform(-1, 1, (4, 4)).astype(np.float32)
    out = shader({"TEXCOORD0": a, "TEXCOORD1": k}, {"weights": weights})
    assert set(out) == {"COLOR0", "discarded"}
    for lane in range(n):
        ref, disc = control_reference(a[lane].astype(np.float64), float(k[lane]), 0.5, 4, weights.astype(np.float64))
        assert out["discarded"][lane] == disc
        if not disc:
            np.testing.assert_allclose(out["COLOR0"][lane], ref, rtol=1e-5, atol=1e-5, err_msg=f"lane {lane}")
    # every path was exercised
    assert out["discarded"].any() and not out["discarded"].all()
    assert (out["COLOR0"][:, 0] == 9).any() and (out["COLOR0"][:, 0] == 1).any() and (out["COLOR0"][:, 0] == 2).any()


def test_uniform_control_flow_stays_plain_python():
    src = generate_source(load_text(CONTROL_SRC), "ps_main")
    # the loop over the uniform `steps` is a plain while loop without masks
    loop = src[src.index("\n        t = _dt(0.0)"):src.index("\n        idx =")]
    assert "np.where" not in loop and "if not (j < steps):" in loop
    straight = generate_source(fxtool.load(SAMPLES / "oren_nayar.fx"), "ps_main")
    assert "np.where" not in straight and "_live" not in straight


def test_uniform_arrays_and_compile_args():
    fx = r"""
    float4x3 bones[26];
    float4 vs_main(float4 pos : POSITION, float4 idx : BLENDINDICES, uniform int count, uniform float scale) : POSITION
    {
       float3 p = 0;
       for (int i = 0; i < count; i++) p += mul(pos, bones[(int)idx[i]]);
       return float4(p * scale, 1);
    }
    """
    e = load_text(fx)
    rng = np.random.default_rng(3)
    bones = rng.uniform(-1, 1, (26, 4, 3))
    pos = rng.uniform(-1, 1, (50, 4))
    idx = rng.integers(0, 26, (50, 4)).astype(np.float32)
    sh = compile_entry(e, "vs_main", args=(3, 2.0))
    assert compile_entry(e, "vs_main", args=(3, 2.0)) is sh  # cached
    out = sh({"POSITION": pos, "BLENDINDICES0": idx}, {"bones": bones})["POSITION0"]
    ref = np.zeros((50, 3))
    for n in range(50):
        for i in range(3):
            ref[n] += pos[n] @ bones[int(idx[n, i])]
    np.testing.assert_allclose(out[:, :3], ref * 2.0, rtol=1e-5, atol=1e-5)
    assert (out[:, 3] == 1).all()
    with pytest.raises(ValueError, match="bones"):
        sh({"POSITION": pos, "BLENDINDICES0": idx}, {"bones": np.zeros((26, 3, 4))})


# --------------------------------------------------------------------------- preshaders, structs, outputs
def test_preshader_initializer_from_uniforms():
    e = fxtool.load(SAMPLES / "seed" / "part3_diffuse.fx")
    vs = compile_entry(e, "vs_main")
    world = np.array([[2, 0, 0, 0], [0, 3, 0, 0], [0, 0, 4, 0], [1, 2, 3, 1]], np.float64)
    U = {"object_to_world": world, "object_to_clip": np.eye(4), "light_pos": [0, 0, 0], "light_color": [1, 1, 1]}
    normal = np.array([[1.0, 1.0, 1.0]])
    pos = np.array([[0.0, 0.0, 0.0, 1.0]])
    out = vs({"POSITION": pos, "NORMAL": normal}, U)
    assert out["TEXCOORD0"].tolist() == [[2.0, 3.0, 4.0]]  # (float3x3)object_to_world applied
    assert out["TEXCOORD1"].tolist() == [[-1.0, -2.0, -3.0]]
    U2 = dict(U, object_to_world3x3=np.eye(3) * 5)
    assert vs({"POSITION": pos, "NORMAL": normal}, U2)["TEXCOORD0"].tolist() == [[5.0, 5.0, 5.0]]


def test_missing_inputs_and_uniforms_are_clear_errors():
    e = fxtool.load(SAMPLES / "seed" / "part3_diffuse.fx")
    ps = compile_entry(e, "ps_main")
    with pytest.raises(ValueError, match="TEXCOORD1"):
        ps({"TEXCOORD0": np.ones((2, 3))}, {"light_color": [1, 1, 1]})
    with pytest.raises(ValueError, match="light_color"):
        ps({"TEXCOORD0": np.ones((2, 3)), "TEXCOORD1": np.ones((2, 3))}, {})



def test_an_input_the_code_never_reads_may_be_left_out():
    # as NVIDIA's Ocean.fx declares IN.Tangent and derives its tangent from the waves: fxc leaves such an input out
    # of the shader's input declaration, GLSL's linker drops the attribute; read through a copy still counts
    src = """struct vs_in { float4 pos : POSITION; float3 tangent : TEXCOORD1; float3 normal : NORMAL; };
float4 vs_main(vs_in input) : POSITION { vs_in c = input; return c.pos + float4(c.normal, 0); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }
"""
    vs = compile_entry(fxtool.loads(src, filename="unread.fx"), "vs_main", stage="vertex")
    pos, normal = np.ones((2, 4)), np.full((2, 3), 2.0)
    assert vs({"POSITION": pos, "NORMAL": normal})["POSITION0"].tolist() == [[3, 3, 3, 1]] * 2
    with pytest.raises(ValueError, match="NORMAL"):  # read through the copy `c`
        vs({"POSITION": pos, "TEXCOORD1": normal})

def test_a_uniform_of_the_wrong_shape_is_rejected_even_in_the_lane_last_layout():
    e = fxtool.load(SAMPLES / "seed" / "part3_diffuse.fx")
    ps = compile_entry(e, "ps_main")
    inputs = {"TEXCOORD0": np.ones((2, 3)), "TEXCOORD1": np.ones((2, 3))}
    for shape in [(2,), (3, 1)]:  # (3, 1) is the runtime's own layout, never a user's float3
        message = rf"uniform 'light_color' must have shape \(3,\), not {re.escape(str(shape))}"
        with pytest.raises(ValueError, match=message):
            ps(inputs, {"light_color": np.ones(shape)})


def test_position_input_takes_d3d_defaults_for_missing_components():
    e = fxtool.load(SAMPLES / "seed" / "part2_white.fx")
    vs, ps = compile_pass(e)
    out = vs({"POSITION0": np.array([[1.0, 2.0, 3.0]])}, {g.name: np.eye(4) for g in e.uniforms
                                                          if str(g.type) == "float4x4"})
    assert out["POSITION0"].tolist() == [[1.0, 2.0, 3.0, 1.0]]


# --------------------------------------------------------------------------- names, NaN checks, dtype
def test_reserved_names_sample_runs_and_matches_reference():
    e = fxtool.load(SAMPLES / "reserved_names.fx")
    vs, ps = compile_pass(e, "with", "as")
    src = ps.source
    assert "lambda_" in src and "print_" in src and "np_" in src and "def len_(" in src
    rng = np.random.default_rng(5)
    normal = rng.normal(size=(64, 3))
    uv = rng.uniform(0, 1, (64, 2))
    color = np.array([0.2, 0.4, 0.6, 0.5])
    tex = np.broadcast_to(color, (4, 4, 4))
    out = ps({"TEXCOORD0": uv, "TEXCOORD1": normal}, textures={"texture2": tex})["COLOR0"]
    # the shader, written out by hand with its uniform defaults
    n = normal / np.sqrt((normal ** 2).sum(-1, keepdims=True))
    light = np.array([0.3, 1.0, 0.2]) / np.linalg.norm([0.3, 1.0, 0.2])
    pr = np.clip(n @ light, 0, 1)
    none_ = np.floor(pr * 3) / 3
    tt = np.clip((pr - (none_ - 0.1)) / 0.2, 0, 1)
    is_ = tt * tt * (3 - 2 * tt)
    yld = (0.8 * 3.5 - math.floor(0.8 * 3.5)) * 0.25
    common = np.array([0.1, 0.1, 0.12])
    rng_ = common + (color[:3] * np.array([1.0, 0.9, 0.8]) - common) * is_[:, None]
    dl = np.power(1 - np.clip(n[:, 2], 0, 1), 1 / 0.3) * yld
    np.testing.assert_allclose(out[:, :3], rng_ + dl[:, None], rtol=2e-5, atol=2e-6)
    np.testing.assert_allclose(out[:, 3], 0.5)


def test_nan_checks_report_first_line_even_when_hidden():
    e = fxtool.load(SAMPLES / "oren_nayar.fx")
    ps = compile_entry(e, "ps_main", nan_checks=True)
    n = np.array([[0, 0, 1], [0, 0, 1]], np.float64)
    light = np.array([[0, 0, 1], [0.6, 0, 0.8]])  # lane 0: l == n -> normalize(0) -> NaN, hidden by saturate
    view = np.array([[0.6, 0, 0.8], [0, 0.6, 0.8]])
    out = ps({"TEXCOORD0": n, "TEXCOORD1": light, "TEXCOORD2": view})
    assert np.isfinite(out["COLOR0"]).all()
    assert out["nan_line"][1] == 0
    file, line, text = ps.nan_source(out["nan_line"][0])
    src = (SAMPLES / "oren_nayar.fx").read_text().split("\n")
    assert text == src[line - 1].strip() and "light_plane = normalize(light - cos_theta.x * normal)" in text
    assert ps.nan_source(0) is None
    plain = compile_entry(e, "ps_main")
    assert "nan_line" not in plain({"TEXCOORD0": n, "TEXCOORD1": light, "TEXCOORD2": view})


def test_noise_is_a_diagnostic():
    e = load_text("float4 ps_main(float3 p : TEXCOORD0) : COLOR { return noise(p); }")
    with pytest.raises(fxtool.FxError) as ei:
        compile_entry(e, "ps_main")
    assert "noise" in ei.value.diagnostics[0].message and ei.value.diagnostics[0].span.line == 1


def test_unknown_entry_is_a_diagnostic():
    e = fxtool.load(SAMPLES / "oren_nayar.fx")
    with pytest.raises(fxtool.FxError, match="no function 'nope'"):
        compile_entry(e, "nope")


def test_runaway_loop_is_a_diagnostic_not_a_hang():
    e = load_text("float4 ps_main(float x : TEXCOORD0) : COLOR { float s = 0; while (x < 2) { s += 1; } return s; }")
    sh = compile_entry(e, "ps_main")
    with pytest.raises(fxtool.FxError, match="loop ran more than"):
        sh({"TEXCOORD0": np.array([0.0, 3.0])})


# ---------------------------------------------------------------- structs, arrays, out intrinsics, discard in helpers
STRUCTS_SRC = r"""
struct pair { float2 p; float q; };
struct holder { pair inner; float w[2]; };
static float counter = 0;

void bump(float x) { counter += x; }

float first_above(float4 v, float t)
{
   for (int i = 0; i < 4; i++) {
      if (v[i] > t) return (float)i;
   }
   return -1;
}

void maybe_kill(float x) { if (x > 0.9) discard; clip(x + 0.9); }

float4 ps_main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR
{
   holder h;
   h.inner.p = a.xy;
   h.inner.q = 0;
   h.w[0] = 1; h.w[1] = 2;
   if (a.z > 0) { h.inner.q = a.z; h.w[1] = 5; } else { h.inner.p.y = -1; }
   pair pairs[3];
   pairs[0] = h.inner; pairs[1].p = b.xy; pairs[1].q = 7; pairs[2].p = float2(0, 0); pairs[2].q = 8;
   int k = (int)(abs(b.z) * 2.99);
   pair chosen = pairs[k];
   float4x4 m = 0;
   m._m01 = a.x;
   m[2][3] = a.y;
   float4 v = 0;
   v[k] = 3;
   v.xy *= 2;
   float f = first_above(a, 0.25);
   int j = 0;
   float acc = 0;
   do { acc += a.w; j++; } while (acc < 1 && j < 20);
   int s = (j << 2) | 1;
   uint u = 7u >> 1;
   float sn, cs;
   sincos(b.w, sn, cs);
   float ip;
   float fr = modf(b.w * 3, ip);
   bump(1); bump(a.x);
   pair t = (a.x > 0) ? pairs[0] : pairs[2];
   maybe_kill(b.x);
   return float4(chosen.p.x + chosen.q + h.inner.p.y + h.inner.q + h.w[1],
                 m._m01 + m._m23 + v.x + v.y + v.z + f,
                 acc + s + u + sn + cs + fr + ip,
                 counter + t.q + t.p.x);
}
"""


def structs_reference(a, b):
    """The shader above for one lane, in plain Python."""
    hp, hq, w = [a[0], a[1]], 0.0, [1.0, 2.0]
    if a[2] > 0:
        hq, w[1] = a[2], 5.0
    else:
        hp[1] = -1.0
    pairs = [(list(hp), hq), ([b[0], b[1]], 7.0), ([0.0, 0.0], 8.0)]
    k = int(abs(b[2]) * 2.99)
    ch = pairs[k]
    m01, m23 = a[0], a[1]
    v = [0.0] * 4
    v[k] = 3.0
    v[0], v[1] = 2 * v[0], 2 * v[1]
    f = next((float(i) for i in range(4) if a[i] > 0.25), -1.0)
    j, acc = 0, 0.0
    while True:  # do { ... } while (acc < 1 && j < 20)
        acc += a[3]
        j += 1
        if not (acc < 1 and j < 20):
            break
    s = (j << 2) | 1
    u = 3
    sn, cs = math.sin(b[3]), math.cos(b[3])
    x = b[3] * 3
    ip = math.trunc(x)
    fr = x - ip
    counter = 1 + a[0]
    t = pairs[0] if a[0] > 0 else pairs[2]
    disc = b[0] > 0.9 or b[0] + 0.9 < 0
    return [ch[0][0] + ch[1] + hp[1] + hq + w[1], m01 + m23 + v[0] + v[1] + v[2] + f,
            acc + s + u + sn + cs + fr + ip, counter + t[1] + t[0][0]], disc


def test_structs_arrays_loops_and_helper_discard_match_reference():
    sh = compile_entry(load_text(STRUCTS_SRC), "ps_main", dtype="float64")
    rng = np.random.default_rng(2)
    n = 300
    a = rng.uniform(-1, 1, (n, 4))
    a[:, 3] = rng.uniform(0.05, 0.6, n)
    b = rng.uniform(-1, 1, (n, 4))
    out = sh({"TEXCOORD0": a, "TEXCOORD1": b})
    for i in range(n):
        ref, disc = structs_reference(a[i], b[i])
        assert out["discarded"][i] == disc, i
        if not disc:
            np.testing.assert_allclose(out["COLOR0"][i], ref, atol=1e-9, err_msg=f"lane {i}")
    assert 0 < out["discarded"].sum() < n


def test_input_text_never_becomes_code():
    name = 'evil"""\nimport os; os.environ["FXTOOL_PWNED"] = "1"\n""".fx'
    e = fxtool.loads("float4 ps_main(float2 uv : TEXCOORD0) : COLOR { float x = 1; return x; }", filename=name)
    sh = compile_entry(e, "ps_main")
    import os
    assert "FXTOOL_PWNED" not in os.environ
    assert sh({"TEXCOORD0": np.zeros((2, 2))})["COLOR0"].tolist() == [[1.0] * 4] * 2
    first = sh.source.split("\n", 1)[0]
    assert first.startswith('"""') and first.endswith('."""') and first.count('"""') == 2


def test_for_variable_used_after_its_loop_runs():
    """fxc's legacy for-init scope: the model hoists the variable; the generated code sees it after the loop."""
    src = """float4 ps(float2 uv : TEXCOORD0) : COLOR {
    float s = 0;
    for (int i = 0; i < 3; i++) { s += uv.x; }
    for (int j = 0; j < 5; j++) { if (uv.y > j) continue; break; }
    return float4(i, j, s, 1);
}"""
    import numpy as np
    out = fxtool.loads(src, "legacy.fx").compile_numpy("ps")({"TEXCOORD0": np.array([[0.5, 0.0], [0.25, 2.5]])})
    # lane 1: uv.y = 2.5 > 0, 1, 2 continues; j = 3 breaks
    np.testing.assert_allclose(out["COLOR0"], [[3, 0, 1.5, 1], [3, 3, 0.75, 1]])


def test_a_uniform_struct_field_renamed_for_python_is_given_by_its_hlsl_name():
    """`dir` is a Python builtin, so the generated class calls the field `dir_`; a caller's dict still says `dir`
    (NVIDIA Ocean.fx's wave array raised KeyError: 'dir_')."""
    effect = fxtool.loads("struct Wave { float amp; float2 dir; };\nWave waves[2];\n"
                          "float4 ps_main(float2 uv : TEXCOORD0) : COLOR {\n"
                          "  return float4(waves[1].amp * dot(waves[1].dir, uv), waves[0].dir, 1); }\n"
                          "technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }\n")
    ps = effect.compile_numpy("ps_main")
    out = ps({"TEXCOORD0": np.array([[1.0, 2.0]], np.float32)},
             {"waves": [{"amp": 1.0, "dir": [0.5, 0.25]}, {"amp": 2.0, "dir": [3.0, 4.0]}]})
    np.testing.assert_allclose(out["COLOR0"], [[2.0 * (3.0 + 8.0), 0.5, 0.25, 1.0]])
