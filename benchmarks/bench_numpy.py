"""Benchmark: generated NumPy for Oren-Nayar (vector and guarded dot forms) against an expert's hand-written NumPy.

Run: PYTHONPATH=src python benchmarks/bench_numpy.py [--sizes 10000,1000000,10000000] [--repeat 5] [--blocks]
For samples/brdf/oren_nayar.fx `ps_on_rewrite` (vector form) and `ps_on_dot` (guarded dot form), float32, at each
size: the median time of the runs and the peak memory (tracemalloc) of the generated shader and of the expert
baseline, and their ratios, measured in the same run (interleaved, so machine load hits both alike). The
baseline is fixed (issue 14): each input component a separate 1-D float32 array, dot products and normalize as
sums of products with one reciprocal square root, np.clip / np.maximum for saturate / max, the output assembled
once with np.empty((N, 4)) and column writes, no blocking. --blocks sweeps the lanes per block (4k-128k) at the
largest size up to 10^6. --no-page-faults runs both sides with glibc keeping freed memory
(fxtool.bench.runners.keep_freed_memory).
For the dot form, the generated code is also timed against `blocked_dot`, the same shader blocked and in place by
hand: the best blocked NumPy does here. Last, the overhead of a varying `if` executed under masks against `?:`.
"""
import argparse
import os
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
from fxtool.bench.runners import keep_freed_memory  # noqa: E402

F = np.float32


def _unit(x, y, z):
    r = F(1) / np.sqrt(x * x + y * y + z * z)
    return x * r, y * r, z * r


def _output(n, albedo, diffuse):
    out = np.empty((n, 4), F)
    out[:, 0] = albedo[0] * diffuse
    out[:, 1] = albedo[1] * diffuse
    out[:, 2] = albedo[2] * diffuse
    out[:, 3] = 1
    return out


def expert_rewrite(normal_world, light_world, view_world, roughness, albedo):
    """ps_on_rewrite (van Ouwerkerk's vector form) as a NumPy expert writes it."""
    nx, ny, nz = _unit(normal_world[:, 0], normal_world[:, 1], normal_world[:, 2])
    lx, ly, lz = _unit(light_world[:, 0], light_world[:, 1], light_world[:, 2])
    vx, vy, vz = _unit(view_world[:, 0], view_world[:, 1], view_world[:, 2])
    r2 = F(roughness) * F(roughness)
    a = F(1) - F(0.5) * r2 / (r2 + F(0.33))
    b = F(0.45) * r2 / (r2 + F(0.09))
    cos_i = np.clip(nx * lx + ny * ly + nz * lz, 0, 1)
    cos_r = np.clip(nx * vx + ny * vy + nz * vz, 0, 1)
    sin_theta = np.sqrt((1 - cos_i * cos_i) * (1 - cos_r * cos_r))
    px, py, pz = _unit(lx - cos_i * nx, ly - cos_i * ny, lz - cos_i * nz)
    qx, qy, qz = _unit(vx - cos_r * nx, vy - cos_r * ny, vz - cos_r * nz)
    cos_phi = np.clip(px * qx + py * qy + pz * qz, 0, 1)
    diffuse = cos_i * (a + b * (cos_phi * sin_theta / np.maximum(cos_i, cos_r)))
    return _output(len(diffuse), albedo, diffuse)


def expert_dot(normal_world, light_world, view_world, roughness, albedo):
    """ps_on_dot (the guarded dot form) as a NumPy expert writes it."""
    def safe_unit(x, y, z):
        r = F(1) / np.sqrt(np.maximum(x * x + y * y + z * z, F(1e-30)))
        return x * r, y * r, z * r

    nx, ny, nz = safe_unit(normal_world[:, 0], normal_world[:, 1], normal_world[:, 2])
    lx, ly, lz = safe_unit(light_world[:, 0], light_world[:, 1], light_world[:, 2])
    vx, vy, vz = safe_unit(view_world[:, 0], view_world[:, 1], view_world[:, 2])
    n_dot_l = np.clip(nx * lx + ny * ly + nz * lz, 0, 1)
    n_dot_v = np.clip(nx * vx + ny * vy + nz * vz, 0, 1)
    s = lx * vx + ly * vy + lz * vz - n_dot_l * n_dot_v
    t = np.maximum(np.maximum(n_dot_l, n_dot_v), F(1e-7))
    sigma = min(F(roughness), F(1e3))
    sigma2 = sigma * sigma
    a = F(1) - F(0.5) * sigma2 / (sigma2 + F(0.33))
    b = F(0.45) * sigma2 / (sigma2 + F(0.09))
    diffuse = n_dot_l * (a + b * np.maximum(s, 0) / t)
    return _output(len(diffuse), albedo, diffuse)


def blocked_dot(normal_world, light_world, view_world, roughness, albedo, block=65536):
    """ps_on_dot written by hand the way blocked NumPy is best written: the generated code's block size, each input
    transposed once per block, products accumulated into reused buffers, every step in place, each output
    component written once. Not a baseline of the issue's: it shows how far the generated code is from the best
    that blocked NumPy does on this machine."""
    n_all = len(normal_world)
    out = np.empty((n_all, 4), F)
    sigma = min(F(roughness), F(1e3))
    sigma2 = sigma * sigma
    a = F(1) - F(0.5) * sigma2 / (sigma2 + F(0.33))
    b = F(0.45) * sigma2 / (sigma2 + F(0.09))

    def dot(u, v, acc, tmp):
        np.multiply(u[0], v[0], out=acc)
        np.multiply(u[1], v[1], out=tmp)
        acc += tmp
        np.multiply(u[2], v[2], out=tmp)
        acc += tmp
        return acc

    for lo in range(0, n_all, block):
        hi = min(lo + block, n_all)
        n = hi - lo
        tmp = np.empty(n, F)
        units = []
        for src in (normal_world, light_world, view_world):
            v = np.empty((3, n), F)
            v[...] = src[lo:hi].T
            d = dot(v, v, np.empty(n, F), tmp)
            np.fmax(d, F(1e-30), out=d)
            np.sqrt(d, out=d)
            np.divide(F(1), d, out=d)
            v *= d
            units.append(v)
        nw, lw, vw = units
        n_dot_l = dot(nw, lw, np.empty(n, F), tmp)
        np.fmin(np.fmax(n_dot_l, F(0), out=n_dot_l), F(1), out=n_dot_l)
        n_dot_v = dot(nw, vw, np.empty(n, F), tmp)
        np.fmin(np.fmax(n_dot_v, F(0), out=n_dot_v), F(1), out=n_dot_v)
        s = dot(lw, vw, np.empty(n, F), tmp)
        s -= np.multiply(n_dot_l, n_dot_v, out=tmp)
        t = np.fmax(np.fmax(n_dot_l, n_dot_v, out=tmp), F(1e-7), out=tmp)
        np.fmax(F(0), s, out=s)
        s *= b
        s /= t
        s += a
        s *= n_dot_l
        o = out[lo:hi]
        for c in range(3):
            np.multiply(albedo[c], s, out=o[:, c])
        o[:, 3] = 1
    return out


FORMS = (("vector form", "ps_on_rewrite", expert_rewrite), ("guarded dot form", "ps_on_dot", expert_dot))


def make_inputs(n, seed=0):
    rng = np.random.default_rng(seed)
    inputs = {k: rng.normal(size=(n, 3)).astype(F) for k in ("TEXCOORD0", "TEXCOORD1", "TEXCOORD2")}
    inputs["TEXCOORD1"][:, 2] = np.abs(inputs["TEXCOORD1"][:, 2]) + 0.1
    return inputs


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


def timed(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def peak_memory(fn):
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


def compare(gen, base, repeat):
    """(median time, peak) of gen and of base, the runs interleaved in rounds so that load hits both alike."""
    tg, tb = [], []
    for _ in range(2):
        tg += timed(gen, (repeat + 1) // 2)
        tb += timed(base, (repeat + 1) // 2)
    return statistics.median(tg), peak_memory(gen), statistics.median(tb), peak_memory(base)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="10000,1000000,10000000", help="lane counts, comma-separated")
    ap.add_argument("--repeat", type=int, default=5, help="runs per measurement (median reported)")
    ap.add_argument("--blocks", action="store_true", help="also sweep the lanes per block, 4k-128k")
    ap.add_argument("--no-page-faults", action="store_true",
                    help="glibc keeps freed memory (no trimming; no mmap below 32 MiB), so neither side page-faults "
                         "its temporaries again on every call")
    args = ap.parse_args(argv)
    if args.no_page_faults:
        if not keep_freed_memory():
            raise SystemExit("--no-page-faults: mallopt failed (not glibc?)")
        print("allocator: glibc keeps freed memory, no mmap below 32 MiB (--no-page-faults)")
    sizes = [int(float(x)) for x in args.sizes.split(",")]
    effect = fxtool.load(REPO / "samples" / "brdf" / "oren_nayar.fx")
    uniforms = {"roughness": 0.5, "albedo": (0.8, 0.8, 0.8)}
    albedo = np.full(3, 0.8, F)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; float32; median of {args.repeat}")
    for label, entry, expert in FORMS:
        ps = compile_entry(effect, entry)
        print(f"Oren-Nayar {label} ({entry}): generated vs expert NumPy")
        for n in sizes:
            inputs = make_inputs(n)
            t0, t1, t2 = inputs["TEXCOORD0"], inputs["TEXCOORD1"], inputs["TEXCOORD2"]

            def gen(ps=ps, inputs=inputs):
                return ps(inputs, uniforms)["COLOR0"]

            def base(expert=expert, t0=t0, t1=t1, t2=t2):
                with np.errstate(all="ignore"):
                    return expert(t0, t1, t2, 0.5, albedo)

            g, h = gen(), base()
            both = np.isfinite(g) & np.isfinite(h)  # np.clip/np.maximum keep a NaN that HLSL's saturate/max drop
            agree = np.isfinite(g) == np.isfinite(h)  # NaN where both directions graze, in both
            assert agree.mean() > 0.9999 and np.allclose(g[both], h[both], rtol=1e-4, atol=1e-5), "results disagree"
            del g, h
            tg, mg, tb, mb = compare(gen, base, args.repeat)
            print(f"  {n:>9} lanes  generated {tg * 1e3:9.2f} ms {mg / 2**20:8.1f} MiB   expert {tb * 1e3:9.2f} ms "
                  f"{mb / 2**20:8.1f} MiB   time {tg / tb:.2f}x  memory {mg / mb:.2f}x")
            if expert is expert_dot and n > 65536:
                def hand(t0=t0, t1=t1, t2=t2):
                    with np.errstate(all="ignore"):
                        return blocked_dot(t0, t1, t2, 0.5, albedo)
                h = hand()
                assert np.allclose(h[np.isfinite(h)], gen()[np.isfinite(h)], rtol=1e-5, atol=1e-6), "blocked disagrees"
                tg2, _, th, _ = compare(gen, hand, args.repeat)
                print(f"  {'':>9}        generated {tg2 * 1e3:9.2f} ms against hand-written blocked NumPy "
                      f"{th * 1e3:9.2f} ms   time {tg2 / th:.2f}x")
        if args.blocks:
            n = min(max(sizes), 1_000_000)
            inputs = make_inputs(n)
            row = []
            for block in (4096, 8192, 16384, 32768, 65536, 131072, n):
                t = statistics.median(timed(lambda ps=ps, i=inputs, b=block: ps(i, uniforms, block=b), args.repeat))
                row.append(f"{block}: {t * 1e3:.1f} ms")
            print(f"  lanes per block at {n} lanes: " + ", ".join(row))
    print(f"(targets at 10^6 lanes: time <= 0.8x, memory <= 0.5x; load average now {os.getloadavg()[0]:.1f})")

    n = min(sizes[-1], 1_000_000)
    inputs = make_inputs(n)
    e2 = fxtool.loads(BRANCHY, filename="branchy.fx")
    pb = compile_entry(e2, "ps_branch")
    psel = compile_entry(e2, "ps_select")
    i2 = {"TEXCOORD0": inputs["TEXCOORD0"], "TEXCOORD1": inputs["TEXCOORD2"]}
    assert np.allclose(pb(i2)["COLOR0"], psel(i2)["COLOR0"])
    tb, mb, ts, ms = compare(lambda: pb(i2), lambda: psel(i2), args.repeat)
    print(f"Varying if under masks vs the same shader with ?: (select), {n} lanes:")
    print(f"  masked if {tb * 1e3:8.1f} ms  peak {mb / 2**20:6.1f} MiB;  select {ts * 1e3:8.1f} ms  "
          f"peak {ms / 2**20:6.1f} MiB;  overhead {tb / ts:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
