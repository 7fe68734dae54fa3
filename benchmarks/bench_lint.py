"""Lint speed: linting (front end + every rule and analysis) against the front end alone on the same inputs,
and cold `fxtool lint FILE` against glslangValidator on the same file. Ratios are measured in one run.

    python benchmarks/bench_lint.py            # samples + a generated 5 000-line effect, 3 runs
    python benchmarks/bench_lint.py --full     # samples + a generated 20 000-line effect, 5 runs
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))

import fxtool  # noqa: E402
from fxtool.diagnostics import FxError  # noqa: E402
from fxtool.lint import engine  # noqa: E402
from fxtool.lint.config import Config  # noqa: E402
from bench_frontend import cold_against_glslang, median_time  # noqa: E402
from synth import effect_of_lines  # noqa: E402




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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="the issue's size: a 20 000-line effect, 5 runs")
    ap.add_argument("--lines", type=int, default=None)
    ap.add_argument("--runs", type=int, default=None)
    args = ap.parse_args()
    args.lines = args.lines or (20000 if args.full else 5000)
    args.runs = args.runs or (5 if args.full else 3)
    warm(args)
    cold_against_glslang(["lint", "--output-format", "concise"], args.runs)


if __name__ == "__main__":
    main()
