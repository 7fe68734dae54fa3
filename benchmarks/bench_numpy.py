"""Benchmark: generated NumPy for the seed's Oren-Nayar pixel shader against hand-written NumPy (time and peak memory).

Run: PYTHONPATH=src python benchmarks/bench_numpy.py [--full] [--repeat 5]
Default 100 000 pixels (quick on a shared machine); --full uses 1 000 000. Reports medians of the runs and
ratios measured in the same run, plus the overhead of a varying `if` executed under masks.
"""
import argparse
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))

import fxtool  # noqa: E402
from fxtool.back.numpy import compile_entry  # noqa: E402


def hand_written(normal_world, light_world, view_world, roughness, albedo, light_color):
    """The seed's listing (van Ouwerkerk's rewrite) in idiomatic vectorized NumPy, float32."""
    def dot(a, b):  # faster than einsum or (a * b).sum(-1) for 3-vectors on large batches
        return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]

    def normalize(v):
        return v / np.sqrt(dot(v, v))[:, None]

    normal = normalize(normal_world)
    light = normalize(light_world)
    view = normalize(view_world)
    r2 = roughness * roughness
    a = 1 - 0.5 * r2 / (r2 + 0.33)
    b = 0.45 * r2 / (r2 + 0.09)
    cos_i = np.fmin(np.fmax(dot(normal, light), 0), 1)
    cos_r = np.fmin(np.fmax(dot(normal, view), 0), 1)
    sin_theta = np.sqrt((1 - cos_i * cos_i) * (1 - cos_r * cos_r))
    light_plane = normalize(light - cos_i[:, None] * normal)
    view_plane = normalize(view - cos_r[:, None] * normal)
    cos_phi = np.fmin(np.fmax(dot(light_plane, view_plane), 0), 1)
    diffuse = cos_i * (a + b * (cos_phi * sin_theta / np.fmax(cos_i, cos_r)))
    out = np.empty((len(diffuse), 4), np.float32)
    out[:, :3] = (albedo * light_color) * diffuse[:, None]
    out[:, 3] = 1
    return out


BRANCHY = r"""
float3 light_color = float3(1, 1, 1);
float4 ps_branch(float3 normal_world : TEXCOORD0, float3 light_world : TEXCOORD1) : COLOR
{
   float3 n = normalize(normal_world);
   float3 l = normalize(light_world);
   float d = dot(n, l);
   float3 c;
   if (d > 0) { c = light_color * d; } else { c = float3(0.1, 0.1, 0.1) * -d; }
   return float4(c, 1);
}
float4 ps_select(float3 normal_world : TEXCOORD0, float3 light_world : TEXCOORD1) : COLOR
{
   float3 n = normalize(normal_world);
   float3 l = normalize(light_world);
   float d = dot(n, l);
   float3 c = (d > 0) ? light_color * d : float3(0.1, 0.1, 0.1) * -d;
   return float4(c, 1);
}
"""


def measure(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return statistics.median(times), peak


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--full", action="store_true", help="1 000 000 pixels (default 100 000)")
    ap.add_argument("--n", type=int, default=None, help="number of pixels")
    ap.add_argument("--repeat", type=int, default=5, help="runs per measurement (median reported)")
    args = ap.parse_args(argv)
    n = args.n or (1_000_000 if args.full else 100_000)
    rng = np.random.default_rng(0)
    inputs = {k: rng.normal(size=(n, 3)).astype(np.float32) for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2")}
    inputs["TEXCOORD1"][:, 2] = np.abs(inputs["TEXCOORD1"][:, 2]) + 0.1
    uniforms = {"roughness": 0.5}
    effect = fxtool.load(REPO / "samples" / "oren_nayar.fx")
    ps = compile_entry(effect, "ps_main")
    albedo = np.full(3, 0.8, np.float32)
    light_color = np.ones(3, np.float32)
    r = np.float32(0.5)

    def gen():
        return ps(inputs, uniforms)["COLOR0"]

    def hand():
        with np.errstate(all="ignore"):
            return hand_written(inputs["TEXCOORD0"], inputs["TEXCOORD1"], inputs["TEXCOORD2"], r, albedo, light_color)

    with np.errstate(all="ignore"):
        g, h = gen(), hand()
        assert np.array_equal(np.isnan(g), np.isnan(h))  # NaN where both directions graze, in both
        diff = np.nanmax(np.abs(g - h))
    # interleave the measurements so machine load affects both alike
    tg, mg = measure(gen, args.repeat)
    th, mh = measure(hand, args.repeat)
    tg2, _ = measure(gen, args.repeat)
    th2, _ = measure(hand, args.repeat)
    tg, th = min(tg, tg2), min(th, th2)
    print(f"Oren-Nayar pixel shader (seed rewrite), float32, {n} pixels, median of {args.repeat}:")
    print(f"  generated   {tg * 1e3:8.1f} ms   peak {mg / 2**20:7.1f} MiB")
    print(f"  hand-written{th * 1e3:8.1f} ms   peak {mh / 2**20:7.1f} MiB")
    print(f"  time ratio {tg / th:.2f}x (target <= 1.3x), memory ratio {mg / mh:.2f}x (target <= 2x), "
          f"max |difference| {diff:.2e}")

    e2 = fxtool.loads(BRANCHY, filename="branchy.fx")
    pb = compile_entry(e2, "ps_branch")
    psel = compile_entry(e2, "ps_select")
    i2 = {"TEXCOORD0": inputs["TEXCOORD0"], "TEXCOORD1": inputs["TEXCOORD2"]}
    assert np.allclose(pb(i2)["COLOR0"], psel(i2)["COLOR0"])
    tb, mb = measure(lambda: pb(i2), args.repeat)
    ts, ms = measure(lambda: psel(i2), args.repeat)
    print(f"Varying if under masks vs the same shader with ?: (select), {n} pixels:")
    print(f"  masked if {tb * 1e3:8.1f} ms  peak {mb / 2**20:6.1f} MiB;  select {ts * 1e3:8.1f} ms  "
          f"peak {ms / 2**20:6.1f} MiB;  overhead {tb / ts:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
