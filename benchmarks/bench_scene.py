"""Scene builds, measured in one run (medians of --runs): -j 1 against -j N on the DX9 SDK corpus and on a
synthetic permutation-heavy effect (wall and CPU time, with the load average), a no-change rebuild and a
one-header edit as fractions of a full build (with the outputs re-emitted and the define sets parsed),
planning 10^4 variants out of 2^40 (time and peak memory), and operation counts before and after fixing
loop-count and branch uniforms. Then, as a user runs it: fresh `fxtool scene build -j N` processes on the
corpus, a full build from an empty cache interleaved with the no-op rebuilds after it (medians of
--noop-runs); and a Dask LocalCluster of 2 worker processes against `-j 2` (full builds, interleaved), with
the overhead per job sent."""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import resource
import tempfile
import textwrap
import time
import tracemalloc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
sys.path.insert(0, os.path.join(ROOT, "src"))

from fxtool.scene import load, plan  # noqa: E402
from fxtool.scene.build import Options, build  # noqa: E402

HEADER = """\
float3 shade(float3 n, float3 l, float k) { return saturate(dot(n, l)) * k; }
float3 fog(float3 c, float d) { return lerp(c, float3(0.5, 0.6, 0.7), saturate(d)); }
float alpha_of(float3 n) { return saturate(n.z * 0.75); }
"""
HEADER_EDIT = ("n.z * 0.75", "n.z * 0.8")  # alpha_of: only the lit_alpha passes call it
SYNTH = """\
#include "lib.fxh"
float4x4 object_to_clip;
float3 light_dir_world[8];
int g_NumLights = 4;
bool g_UseFog = true;
float4 vs_main(float4 pos_object : POSITION, inout float3 normal_object : TEXCOORD0) : POSITION
{ return mul(pos_object, object_to_clip); }
float3 lit_color(float3 normal_world)
{
   float3 c = 0;
   for (int i = 0; i < g_NumLights; i++) c += shade(normal_world, light_dir_world[i], 0.5);
#if QUALITY > 1
   c *= 1.5;
#endif
#ifdef RIM
   c += pow(1 - saturate(normal_world.z), RIM);
#endif
#if defined(TONEMAP) && TONEMAP == 2
   c = c / (1 + c);
#elif defined(TONEMAP)
   c = saturate(c);
#endif
   if (g_UseFog) c = fog(c, normal_world.y);
   return c;
}
float4 ps_main(float3 normal_world : TEXCOORD0) : COLOR { return float4(lit_color(normal_world), 1); }
float4 ps_alpha(float3 normal_world : TEXCOORD0) : COLOR
{
   float a = alpha_of(normal_world);
#if ALPHA_TEST
   clip(a - 0.5);
#endif
   return float4(lit_color(normal_world), a);
}
technique lit { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
technique lit_alpha { pass p0 { AlphaBlendEnable = true; VertexShader = compile vs_3_0 vs_main();
                                PixelShader = compile ps_3_0 ps_alpha(); } }
"""
SYNTH_MANIFEST = """\
[scene]
targets = ["330"]
out = "build"
include_dirs = ["inc"]
defines = { UNUSED_A = ["0", "1", "2"], UNUSED_B = [false, "1"] }
[[effect]]
path = "fx/*.fx"
defines = { QUALITY = ["0", "1", "2"], RIM = [false, "2", "4"], TONEMAP = [false, "1", "2"] }
exclude = [{ QUALITY = "0", RIM = "4" }]
[[effect]]
path = "fx/*.fx"
techniques = ["lit"]
defines = { QUALITY = ["0", "1", "2"], ALPHA_TEST = ["0", "1"] }
uniforms = { g_NumLights = 2, g_UseFog = false }
"""


def median_time(fn, runs):
    ts = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def cpu_seconds() -> float:
    """CPU time of this process and of its reaped children (the pool's workers)."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def median_wall_cpu(fn, runs):
    walls, cpus = [], []
    for _ in range(runs):
        c, t = cpu_seconds(), time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t)
        cpus.append(cpu_seconds() - c)
    return statistics.median(walls), statistics.median(cpus)


def full_build(manifest, jobs, cache):
    shutil.rmtree(cache, ignore_errors=True)
    shutil.rmtree(os.path.join(os.path.dirname(manifest), "build"), ignore_errors=True)
    return build(plan(load(manifest)), Options(jobs=jobs, cache_dir=cache))


def rebuild(manifest, cache):
    return build(plan(load(manifest)), Options(jobs=1, cache_dir=cache))


def corpus_scene(d):
    shutil.copytree(os.path.join(ROOT, "tests", "corpus", "dxsdk9", "Direct3D"), os.path.join(d, "Direct3D"))
    m = os.path.join(d, "scene.toml")
    with open(m, "w") as f:
        f.write('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\npath = "Direct3D/**/*.fx"\n')
    return m


def synth_scene(d, copies=4):
    os.makedirs(os.path.join(d, "fx"))
    os.makedirs(os.path.join(d, "inc"))
    for i in range(copies):
        with open(os.path.join(d, "fx", f"synth_{i}.fx"), "w") as f:
            f.write(SYNTH.replace("0.5);", f"0.{i + 5});"))
    with open(os.path.join(d, "inc", "lib.fxh"), "w") as f:
        f.write(HEADER)
    m = os.path.join(d, "scene.toml")
    with open(m, "w") as f:
        f.write(SYNTH_MANIFEST)
    return m


def measure_scene(name, manifest, header, runs, n):
    cache = os.path.join(os.path.dirname(manifest), ".fxtool-cache")
    outcome = full_build(manifest, 1, cache)
    c, w = outcome.report["counts"], outcome.report["work"]
    load0 = os.getloadavg()[0]
    t1, c1 = median_wall_cpu(lambda: full_build(manifest, 1, cache), runs)
    tn, cn = median_wall_cpu(lambda: full_build(manifest, n, cache), runs)
    load1 = os.getloadavg()[0]
    full_build(manifest, 1, cache)
    t0 = median_time(lambda: rebuild(manifest, cache), runs)
    rows = [(name, f"outputs: {c['unique']} unique, {c['merged']} merged, {c['excluded']} excluded, "
                   f"{c['failed']} failed, of {c['requested']} requested; define sets: {w['forms']}, "
                   f"{w['parsed']} parsed, {w['answered']} answered without a parse"),
            (name, f"full build -j 1 {t1:.2f} s (CPU {c1:.2f} s), -j {n} {tn:.2f} s (CPU {cn:.2f} s): "
                   f"speed-up {t1 / tn:.2f}x, CPU ratio {cn / c1:.2f} (1-min load average {load0:.2f} before, "
                   f"{load1:.2f} after)"),
            (name, f"no-change rebuild {t0 * 1000:.0f} ms = {100 * t0 / t1:.1f}% of a -j 1 full build (target <= 5%)")]
    if header:
        edits, text = [], open(header).read()
        old, new = HEADER_EDIT
        for i in range(runs):
            with open(header, "w") as f:  # a new value each run: the same passes change, to code not in the cache
                f.write(text.replace(old, f"{new}{i + 1}"))
            t = time.perf_counter()
            r = rebuild(manifest, cache)
            edits.append(time.perf_counter() - t)
        te = statistics.median(edits)
        rc, total = r.report["counts"], len([o for o in r.report["outputs"] if not o.get("failed")])
        rows.append((name, f"one edited header (a function only lit_alpha calls) {te:.2f} s = {100 * te / t1:.1f}% "
                           f"of a full build: {rc['emitted']} of {total} outputs re-emitted "
                           f"({rc['unique']} unique; the rest same_as or from cache), "
                           f"{r.report['work']['parsed']} define sets parsed, "
                           f"{r.report['work']['edits_not_reaching']} replayed (the edit reaches none of their "
                           f"passes), {r.report['work']['answered']} answered"))
    return rows


def plan_big(d, mentioned, runs):
    names = [f"D{i:02d}" for i in range(40)]
    body = "".join(f"#ifdef {x}\n   c += {i};\n#endif\n" for i, x in enumerate(names[:mentioned]))
    fx = os.path.join(d, f"big{mentioned}.fx")
    with open(fx, "w") as f:
        f.write("float4 ps_main() : COLOR\n{\n   float c = 0;\n" + body + "   return c;\n}\n"
                "technique t { pass p0 { PixelShader = compile ps_3_0 ps_main(); } }\n")
    m = os.path.join(d, f"big{mentioned}.toml")
    with open(m, "w") as f:
        f.write(textwrap.dedent(f"""\
            [scene]
            targets = ["330"]
            [[effect]]
            path = "big{mentioned}.fx"
            defines = {{ {", ".join(f'{x} = [false, "1"]' for x in names)} }}
            exclude = [{{ D00 = "1", D01 = "1" }}]
        """))
    t = median_time(lambda: plan(load(m)), runs)
    tracemalloc.start()
    p = plan(load(m))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return p, t, peak


def ops_rows():
    import fxtool
    from fxtool.proc.specialize import operation_count, specialize
    cases = [("samples/point_lights.fx", "pixel_lit", {"light_count_active": 0}),
             ("samples/point_lights.fx", "pixel_lit", {"light_count_active": 2}),
             ("samples/parallax_occlusion.fx", None, {"min_steps": 8, "max_steps": 8}),
             ("benchmarks: synthetic", "lit", {"g_NumLights": 0, "g_UseFog": False}),
             ("benchmarks: synthetic", "lit", {"g_NumLights": 1, "g_UseFog": True}),
             ("benchmarks: synthetic", "lit", {"g_NumLights": 2, "g_UseFog": True}),
             ("benchmarks: synthetic", "lit", {"g_NumLights": 3, "g_UseFog": True})]
    rows = []
    with tempfile.TemporaryDirectory() as d:
        synth = os.path.join(d, "synth.fx")
        with open(synth, "w") as f:
            f.write(SYNTH.replace('#include "lib.fxh"', HEADER))
        for path, tech, fixed in cases:
            effect = fxtool.load(synth if path.startswith("bench") else os.path.join(ROOT, path))
            spec = specialize(effect, fixed)
            for ti, t in enumerate(effect.techniques):
                if tech not in (None, t.name):
                    continue
                for pi, p in enumerate(t.passes):
                    before = operation_count(effect, p)
                    after = operation_count(spec, spec.techniques[ti].passes[pi])
                    shown = ", ".join(f"{k}={v}" for k, v in fixed.items())
                    rows.append(f"  {path} {t.name}.{p.name} [{shown}]: {before} -> {after} operations")
                break
    return rows


def cli_build(manifest, jobs) -> float:
    """Wall time of a fresh `fxtool scene build -j N` process."""
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "fxtool", "scene", "build", manifest, "-j", str(jobs)], env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t


def noop_rows(manifest, runs, n):
    """Fresh processes, interleaved: a full build from an empty cache, the no-op right after it (what the full
    build wrote is after its start: hashed again), and the no-op after that (metadata only)."""
    root = os.path.dirname(manifest)
    fulls, first, second = [], [], []
    load0 = os.getloadavg()[0]
    for _ in range(runs):
        shutil.rmtree(os.path.join(root, ".fxtool-cache"), ignore_errors=True)
        shutil.rmtree(os.path.join(root, "build"), ignore_errors=True)
        fulls.append(cli_build(manifest, n))
        first.append(cli_build(manifest, n))
        with open(os.path.join(root, "build", "scene-report.json")) as f:
            rehashed_first = json.load(f)["up_to_date"]
        second.append(cli_build(manifest, n))
        with open(os.path.join(root, "build", "scene-report.json")) as f:
            rehashed_second = json.load(f)["up_to_date"]
    tf, t1, t2 = (statistics.median(x) for x in (fulls, first, second))
    return [f"fresh `fxtool scene build -j {n}` processes, medians of {runs}, interleaved (1-min load average "
            f"{load0:.2f} before, {os.getloadavg()[0]:.2f} after): full build from an empty cache {tf:.2f} s; "
            f"no-op right after it {t1 * 1000:.0f} ms = {100 * t1 / tf:.1f}% "
            f"({rehashed_first['rehashed']} of {rehashed_first['files_checked']} files hashed again); "
            f"the no-op after that {t2 * 1000:.0f} ms = {100 * t2 / tf:.1f}% "
            f"({rehashed_second['rehashed']} hashed again) (target <= 5%)"]


def cluster_rows(manifest, runs, n):
    """A Dask LocalCluster (2 worker processes, 127.0.0.1) against a local -j N, full builds from an empty cache."""
    try:
        import distributed
    except ImportError:
        return ["cluster: distributed is not installed (pip install 'fxtool[cluster]'): not measured"]
    import logging
    root = os.path.dirname(manifest)
    cache = os.path.join(root, ".fxtool-cache")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, silence_logs=logging.CRITICAL) as cluster:
        url = "dask://" + cluster.scheduler_address.split("://", 1)[1]

        def full(executor):
            shutil.rmtree(cache, ignore_errors=True)
            shutil.rmtree(os.path.join(root, "build"), ignore_errors=True)
            t = time.perf_counter()
            outcome = build(plan(load(manifest)), Options(jobs=n, cache_dir=cache, executor=executor))
            return time.perf_counter() - t, outcome.report["jobs"]["sent"]
        cold, _ = full(url)  # the workers import fxtool and build the parser
        local, remote, sent = [], [], 0
        for _ in range(runs):
            local.append(full("local")[0])
            t, sent = full(url)
            remote.append(t)
    tl, tr = statistics.median(local), statistics.median(remote)
    return [f"Dask LocalCluster, 2 worker processes, against -j {n} (full builds from an empty cache, in one process, "
            f"medians of {runs}, interleaved): local {tl:.2f} s, cluster {tr:.2f} s ({tr / tl:.2f}x; the first "
            f"cluster build, cold workers, {cold:.2f} s); {sent} jobs sent: overhead "
            f"{1000 * (tr - tl) / sent:+.1f} ms per job"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("-j", type=int, default=os.cpu_count() or 2, help="N for the -j N builds")
    ap.add_argument("--noop-runs", type=int, default=5, help="runs of the fresh-process no-op measurement")
    ap.add_argument("--only", choices=["noop", "cluster"], help="measure only the no-op or the cluster rows")
    a = ap.parse_args()
    if a.only:
        with tempfile.TemporaryDirectory() as d:
            m = corpus_scene(d)
            rows = noop_rows(m, a.noop_runs, a.j) if a.only == "noop" else cluster_rows(m, a.runs, a.j)
        print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        for r in rows:
            print(f"  DX9 SDK corpus: {r}")
        return 0
    print(f"median of {a.runs} runs; -j N with N = {a.j}; {os.cpu_count()} CPUs; "
          f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as d:
        rows = measure_scene("DX9 SDK corpus (target 330)", corpus_scene(os.path.join(d, "corpus")), None, a.runs, a.j)
        m = synth_scene(os.path.join(d, "synth"))
        rows += measure_scene("synthetic permutations", m, os.path.join(d, "synth", "inc", "lib.fxh"), a.runs, a.j)
        corpus = os.path.join(d, "corpus", "scene.toml")
        rows += [("DX9 SDK corpus", r) for r in noop_rows(corpus, a.noop_runs, a.j) + cluster_rows(corpus, a.runs, a.j)]
        for name, text in rows:
            print(f"  {name}: {text}")
        small, ts, peak_small = plan_big(d, 7, a.runs)
        big, tb, peak_big = plan_big(d, 14, a.runs)
        for p, t, peak in ((small, ts, peak_small), (big, tb, peak_big)):
            print(f"  plan: {len(p.variants)} variants kept of {p.counts['requested']} (2^40) in {t * 1000:.0f} ms "
                  f"(target <= 1 s), peak {peak / 1024:.0f} KiB = {peak / len(p.variants):.0f} B per variant")
    print("operation counts, before -> after fixing loop-count and branch uniforms:")
    for r in ops_rows():
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
