"""Front-end speed: warm preprocess+parse+lower+typecheck against Lark's bare LALR parse of the same text (the lark
library's parser for grammars/fx.lark), and how preprocessing and the front end scale with file size. Ratios are
measured in one run. The cold start (`fxtool reflect` / `glsl` / `lint` against glslangValidator) is
benchmarks/bench_startup.py's.

    python benchmarks/bench_frontend.py [--lines 20000] [--runs 5]
"""
from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))

import fxtool  # noqa: E402
from fxtool.front import parser, preprocess  # noqa: E402
from synth import effect_of_lines, macro_heavy_source  # noqa: E402


def median_time(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def lark_parser():
    """The baseline: the LALR parser the lark library builds from grammars/fx.lark (fxtool's own runtime, front/lalr.py,
    runs the same tables; lark is a test dependency, not a runtime one)."""
    return parser.build_lark_parser()


def bare_parse(p, text: str, gc_off: bool):
    if gc_off:
        gc.disable()
    try:
        p.parse(text)
    finally:
        gc.enable()


def warm(args) -> None:
    src = effect_of_lines(args.lines)
    n = src.count("\n")
    pre = preprocess.preprocess(src, "bench.fx", {}, [])
    fxtool.loads(src, "bench.fx")  # build/load the parser once
    lp = lark_parser()
    t_bare = median_time(lambda: bare_parse(lp, pre.text, False), args.runs)
    t_bare_nogc = median_time(lambda: bare_parse(lp, pre.text, True), args.runs)
    t_front = median_time(lambda: fxtool.loads(src, "bench.fx"), args.runs)
    print(f"warm front end on a generated {n}-line effect (median of {args.runs}):")
    print(f"  bare Lark LALR parse (GC on)   {t_bare * 1e3:8.0f} ms  {n / t_bare:8.0f} lines/s")
    print(f"  bare Lark LALR parse (GC off)  {t_bare_nogc * 1e3:8.0f} ms  {n / t_bare_nogc:8.0f} lines/s")
    print(f"  fxtool front end (all stages)  {t_front * 1e3:8.0f} ms  {n / t_front:8.0f} lines/s")
    print(f"  ratio front end / bare parse:  {t_front / t_bare:.2f}x (GC on baseline), "
          f"{t_front / t_bare_nogc:.2f}x (GC off baseline)   target <= 2x")
    # the preprocessor's cost per line stays flat with file size (a macro on many lines, as tests/front/test_preprocess)
    per_line = {k: median_time(lambda k=k, s=macro_heavy_source(k): preprocess.preprocess(s, "big.fx"), args.runs) / k
                for k in (2500, 20000)}
    print(f"  preprocess per line, 20000 against 2500 lines: {per_line[20000] / per_line[2500]:.2f}x   target ~1x")
    fronts = {k: median_time(lambda s=effect_of_lines(k): fxtool.loads(s, "bench.fx"), args.runs) / k
              for k in (1000, 8000)}
    print(f"  front end per line, 8000 against 1000 lines: {fronts[8000] / fronts[1000]:.2f}x   target ~1x")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=20000)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    warm(args)


if __name__ == "__main__":
    main()
