"""Front-end speed: warm preprocess+parse+lower+typecheck against Lark's bare LALR parse of the same text,
and cold `fxtool reflect` against glslangValidator compiling the same shaders. Ratios are measured in one run.

    python benchmarks/bench_frontend.py [--lines 20000] [--runs 5]
"""
from __future__ import annotations

import argparse
import gc
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))

import fxtool  # noqa: E402
from fxtool.front import parser, preprocess  # noqa: E402
from synth import effect_of_lines  # noqa: E402


def median_time(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def bare_parse(text: str, gc_off: bool):
    p = parser.get_parser()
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
    t_bare = median_time(lambda: bare_parse(pre.text, False), args.runs)
    t_bare_nogc = median_time(lambda: bare_parse(pre.text, True), args.runs)
    t_front = median_time(lambda: fxtool.loads(src, "bench.fx"), args.runs)
    print(f"warm front end on a generated {n}-line effect (median of {args.runs}):")
    print(f"  bare Lark LALR parse (GC on)   {t_bare * 1e3:8.0f} ms  {n / t_bare:8.0f} lines/s")
    print(f"  bare Lark LALR parse (GC off)  {t_bare_nogc * 1e3:8.0f} ms  {n / t_bare_nogc:8.0f} lines/s")
    print(f"  fxtool front end (all stages)  {t_front * 1e3:8.0f} ms  {n / t_front:8.0f} lines/s")
    print(f"  ratio front end / bare parse:  {t_front / t_bare:.2f}x (GC on baseline), "
          f"{t_front / t_bare_nogc:.2f}x (GC off baseline)   target <= 2x")


def strip_effect(src: str) -> str:
    """The plain HLSL of an effect for glslang's HLSL front end: no annotations, no techniques."""
    src = re.sub(r"<(\s*(string|float|int|bool)\b[^;>]*;)+\s*>", "", src)
    return src[: src.find("technique")] if "technique" in src else src


def cold_against_glslang(subcommand: list, runs: int, target: str = "") -> None:
    """Cold `fxtool <subcommand> samples/oren_nayar.fx` against glslangValidator compiling the same VS and PS."""
    sample = REPO / "samples" / "oren_nayar.fx"
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # as installed: compiled modules are cached after the first run
    cmd = [sys.executable, "-m", "fxtool", *subcommand, str(sample)]
    subprocess.run(cmd, capture_output=True, env=env)  # the parser cache exists after this
    t_fx = median_time(lambda: subprocess.run(cmd, capture_output=True, env=env), runs)
    print(f"cold `fxtool {' '.join(subcommand)} {sample.relative_to(REPO)}`: {t_fx * 1e3:.0f} ms (median of {runs})")
    glslang = shutil.which("glslangValidator")
    if not glslang:
        print("  glslangValidator not installed: no comparison")
        return
    with tempfile.TemporaryDirectory() as d:
        hlsl = Path(d) / "oren_nayar.hlsl"
        hlsl.write_text(strip_effect(sample.read_text()))
        cmds = [[glslang, "-D", "-V", "-S", stage, "-e", entry, "-o", str(Path(d) / f"{stage}.spv"), str(hlsl)]
                for stage, entry in (("vert", "vs_main"), ("frag", "ps_main"))]

        def both():
            for c in cmds:
                subprocess.run(c, check=True, capture_output=True)
        both()
        t_gl = median_time(both, runs)
    print(f"  glslangValidator, HLSL front end, VS + PS to SPIR-V: {t_gl * 1e3:.0f} ms")
    print(f"  ratio fxtool / glslangValidator: {t_fx / t_gl:.2f}x   {target}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=20000)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    warm(args)
    cold_against_glslang(["reflect"], args.runs, "target <= 3x")


if __name__ == "__main__":
    main()
