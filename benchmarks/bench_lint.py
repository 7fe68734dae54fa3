"""Lint speed: linting (front end + every rule and analysis) against the front end alone on the same inputs,
and cold `fxtool lint FILE` against glslangValidator on the same file. Ratios are measured in one run.

    python benchmarks/bench_lint.py            # samples + a generated 5 000-line effect, 3 runs
    python benchmarks/bench_lint.py --full     # samples + a generated 20 000-line effect, 5 runs
"""
from __future__ import annotations

import argparse
import os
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
from fxtool.diagnostics import FxError  # noqa: E402
from fxtool.lint import engine  # noqa: E402
from fxtool.lint.config import Config  # noqa: E402
from synth import effect_of_lines  # noqa: E402


def median_time(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def inputs(lines: int) -> list:
    """(name, text) of every sample that loads, plus the generated effect."""
    out = []
    for p in sorted((REPO / "samples").rglob("*.fx")):
        text = p.read_text(encoding="utf-8")
        try:
            fxtool.loads(text, str(p))
        except FxError:
            continue  # deliberately broken samples
        out.append((str(p), text))
    out.append(("generated.fx", effect_of_lines(lines)))
    return out


def warm(args) -> None:
    srcs = inputs(args.lines)
    n = sum(t.count("\n") for _, t in srcs)
    cfg, opts = Config(), engine.Options()

    def front():
        for name, text in srcs:
            fxtool.loads(text, name)

    def lint():
        for name, text in srcs:
            engine.lint_text(text, name, cfg, opts)

    front()
    lint()  # parser cache, rule imports
    t_front = median_time(front, args.runs)
    t_lint = median_time(lint, args.runs)
    findings = sum(len(engine.lint_text(t, name, cfg, opts).diagnostics) for name, t in srcs)
    print(f"warm, {len(srcs) - 1} samples + a generated {args.lines}-line effect = {n} lines "
          f"(median of {args.runs}), {findings} findings:")
    print(f"  front end alone               {t_front * 1e3:8.0f} ms  {n / t_front:8.0f} lines/s")
    print(f"  lint (front end + all rules)  {t_lint * 1e3:8.0f} ms  {n / t_lint:8.0f} lines/s")
    print(f"  ratio lint / front end: {t_lint / t_front:.2f}x   target <= 1.5x")


def cold(args) -> None:
    from bench_frontend import strip_effect
    sample = REPO / "samples" / "oren_nayar.fx"
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # as installed: compiled modules are cached after the first run
    cmd = [sys.executable, "-m", "fxtool", "lint", "--output-format", "concise", str(sample)]
    subprocess.run(cmd, capture_output=True, env=env)  # the parser cache exists after this
    t_fx = median_time(lambda: subprocess.run(cmd, capture_output=True, env=env), args.runs)
    print(f"cold `fxtool lint {sample.relative_to(REPO)}`: {t_fx * 1e3:.0f} ms (median of {args.runs})")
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
        t_gl = median_time(both, args.runs)
    print(f"  glslangValidator, HLSL front end, VS + PS to SPIR-V: {t_gl * 1e3:.0f} ms")
    print(f"  ratio fxtool lint / glslangValidator: {t_fx / t_gl:.2f}x")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="the issue's size: a 20 000-line effect, 5 runs")
    ap.add_argument("--lines", type=int, default=None)
    ap.add_argument("--runs", type=int, default=None)
    args = ap.parse_args()
    args.lines = args.lines or (20000 if args.full else 5000)
    args.runs = args.runs or (5 if args.full else 3)
    warm(args)
    cold(args)


if __name__ == "__main__":
    main()
