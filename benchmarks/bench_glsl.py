"""Benchmark: fxtool's GLSL backend over every sample pass and target (warm), against glslang -D + spirv-cross.

Reports the median ms per pass for emit only (effect already loaded) and for load + emit, per target, and the
ratio against the glslang+SPIRV-Cross pipeline (two glslangValidator and two spirv-cross processes per pass)
on the passes both handle. Medians of several runs; small by default, `--full` for more repetitions.

    python benchmarks/bench_glsl.py [--full] [--runs N]
"""
from __future__ import annotations

import argparse
import glob
import os
import shutil
import statistics
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "tools"))

TARGETS = ("110", "120", "330", "100es", "300es")


def sample_paths():
    return sorted(p for p in glob.glob(os.path.join(REPO, "samples", "**", "*.fx"), recursive=True)
                  if not p.endswith("part3_verbatim_broken.fx"))


def median_ms(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--full", action="store_true", help="more repetitions (slower, steadier)")
    ap.add_argument("--runs", type=int, default=None, help="repetitions per measurement")
    args = ap.parse_args(argv)
    runs = args.runs or (15 if args.full else 5)
    peer_runs = max(1, runs // 3)

    import fxtool
    from fxtool.back.glsl import emit_pass
    from fxtool.diagnostics import FxError

    effects = {p: fxtool.load(p) for p in sample_paths()}
    passes = [(p, t.name, ps.name) for p, e in effects.items() for t in e.techniques for ps in t.passes]
    print(f"{len(effects)} samples, {len(passes)} passes, {runs} runs (median)")

    # fxtool, warm: every pass to every target it can express
    print(f"\n{'target':8} {'passes':>6} {'emit ms/pass':>13} {'load+emit ms/pass':>18}")
    for target in TARGETS:
        ok = []
        for p, tech, name in passes:
            try:
                emit_pass(effects[p], tech, name, target)
                ok.append((p, tech, name))
            except FxError:
                pass
        emit = median_ms(lambda: [emit_pass(effects[p], t, n, target) for p, t, n in ok], runs) / len(ok)
        loads = {p for p, _, _ in ok}
        load = median_ms(lambda: [fxtool.load(p) for p in loads], max(1, runs // 2)) / len(ok)
        print(f"{target:8} {len(ok):>6} {emit:>13.3f} {emit + load:>18.3f}")

    if not (shutil.which("glslangValidator") and shutil.which("spirv-cross")):
        print("\nglslangValidator/spirv-cross not installed: no peer ratio")
        return 0
    import peer_compare
    work = tempfile.mkdtemp(prefix="fxtool-bench-")
    try:
        both = []
        stripped = {}
        for p, tech, name in passes:
            ps = next(x for x in effects[p].technique(tech).passes if x.name == name)
            if ps.vertex_shader is None or ps.pixel_shader is None:
                continue
            if p not in stripped:
                stripped[p] = peer_compare.strip_effect(peer_compare.preprocessed(p))
            entries = (ps.vertex_shader.function.name, ps.pixel_shader.function.name)
            if peer_compare.peer_transpile(stripped[p], *entries, work)[0] is not None:
                both.append((p, tech, name, entries))
        if not both:
            print("\nthe peer pipeline handled no pass: no ratio")
            return 0
        peer = median_ms(lambda: [peer_compare.peer_transpile(stripped[p], *en, work) for p, _, _, en in both],
                         peer_runs) / len(both)
        ours = median_ms(lambda: [emit_pass(effects[p], t, n, "330") for p, t, n, _ in both], runs) / len(both)
        ours_load = ours + median_ms(lambda: [fxtool.load(p) for p in {b[0] for b in both}],
                                     max(1, runs // 2)) / len(both)
        print(f"\npasses both pipelines turn into GLSL 330: {len(both)} of {len(passes)}")
        print(f"glslang -D + spirv-cross: {peer:9.3f} ms/pass (4 processes per pass)")
        print(f"fxtool emit:              {ours:9.3f} ms/pass   ratio peer/fxtool = {peer / ours:6.1f}x")
        print(f"fxtool load + emit:       {ours_load:9.3f} ms/pass   ratio peer/fxtool = {peer / ours_load:6.1f}x")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
