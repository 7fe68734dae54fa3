"""Lint speed: linting (front end + every rule and analysis) against the front end alone on the same inputs; and
`fxtool lint -j 1` against the default (a worker per CPU) on the DX9 SDK corpus copied four times. Ratios are
measured in one run. The cold `fxtool lint FILE` against glslangValidator is benchmarks/bench_startup.py's.

    python benchmarks/bench_lint.py            # samples + a generated 5 000-line effect, 3 runs
    python benchmarks/bench_lint.py --full     # samples + a generated 20 000-line effect, 5 runs
    python benchmarks/bench_lint.py --only parallel|warm|edit

`edit`: linting the generated effect again after an edit inside one function, as `fxtool lint --watch` and the
language server do (the last runs' parse and lowering kept: `fxtool.loads(..., pieces=)`), against linting it
from nothing, on the same edits.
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
from bench_frontend import median_time  # noqa: E402
from synth import effect_of_lines  # noqa: E402

CORPUS = REPO / "tests" / "corpus" / "dxsdk9"
HOST_MACROS = ["-DNUM_CLUSTERS=1", "-DNUM_PCA=24", "-DMATRIX_PALETTE_SIZE_DEFAULT=35"]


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


def edit(args) -> None:
    from functools import partial
    from fxtool.front.incremental import Pieces
    text = effect_of_lines(args.lines)
    lines = text.split("\n")
    returns = [i for i, s in enumerate(lines) if s.strip().startswith("return")]
    edits = []
    for j in range(15):  # a declaration added before a return, in functions spread over the file
        k = returns[(j * 7) % len(returns)]
        edits.append("\n".join(lines[:k] + [f"float unused_{j} = 1.0; " + lines[k]] + lines[k + 1:]))
    cfg, opts = Config(), engine.Options()
    pieces = Pieces()
    kept = partial(fxtool.loads, pieces=pieces)
    engine.lint_text(text, "big.fx", cfg, opts, load=kept)

    def each(load):
        times = []
        for t in edits:
            start = time.perf_counter()
            engine.lint_text(t, "big.fx", cfg, opts, load=load)
            times.append(time.perf_counter() - start)
        return statistics.median(times)
    t_cold = statistics.median(each(None) for _ in range(args.runs))
    t_kept = statistics.median(each(kept) for _ in range(args.runs))
    print(f"lint after an edit inside a function, a generated {args.lines}-line effect "
          f"(median of {len(edits)} edits x {args.runs} runs):")
    print(f"  from nothing                  {t_cold * 1e3:8.0f} ms")
    print(f"  last parse + lowering kept    {t_kept * 1e3:8.0f} ms   ({t_cold / t_kept:.1f}x faster)")


def parallel(args) -> None:
    """`fxtool lint TREE -j 1` against the default number of workers; TREE is the corpus copied four times."""
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as d:
        for i in range(4):
            shutil.copytree(CORPUS, Path(d) / f"copy{i}")
        n = sum(1 for p in Path(d).rglob("*") if p.suffix.lower() in (".fx", ".fxh"))
        env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
        base = [sys.executable, "-m", "fxtool", "lint", d, *HOST_MACROS, "--output-format", "concise"]

        def once(extra):
            import resource
            r0, t = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
            r = subprocess.run(base + extra, capture_output=True, env=env)
            wall, r1 = time.perf_counter() - t, resource.getrusage(resource.RUSAGE_CHILDREN)
            return wall, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime, r.stdout
        out1, outn = once(["-j", "1"])[2], once([])[2]
        assert out1 == outn, "the parallel run reported other findings"
        serial, par = [], []
        for _ in range(args.runs):  # interleaved, so a change of load hits both alike
            serial.append(once(["-j", "1"])[:2])
            par.append(once([])[:2])
    ts, tp = statistics.median(w for w, _ in serial), statistics.median(w for w, _ in par)
    cs, cp = statistics.median(c for _, c in serial), statistics.median(c for _, c in par)
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"lint of the DX9 SDK corpus copied 4 times ({n} files), median of {args.runs}, {cpus} CPUs, "
          f"load average {load0:.1f} before, {os.getloadavg()[0]:.1f} after (other users of the machine):")
    def walls(runs):
        return ", ".join(f"{t:.2f}" for t, _ in runs)

    print(f"  -j 1                {ts:7.2f} s wall, {cs:6.2f} s CPU   (walls: {walls(serial)})")
    print(f"  default (-j {cpus})       {tp:7.2f} s wall, {cp:6.2f} s CPU   (walls: {walls(par)})")
    print(f"  speed-up (wall): {ts / tp:.2f}x   target >= 1.7x on 2 CPUs (same findings checked); "
          f"CPU spent by the pool: {cp / cs:.2f}x the serial run's")
    print("  (on a loaded machine the wall ratio says little: the run's processes share its CPU allowance)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="the issue's size: a 20 000-line effect, 5 runs")
    ap.add_argument("--lines", type=int, default=None)
    ap.add_argument("--runs", type=int, default=None)
    ap.add_argument("--only", choices=("warm", "edit", "parallel"), help="run one of the two parts")
    args = ap.parse_args()
    args.lines = args.lines or (20000 if args.full else 5000)
    args.runs = args.runs or (5 if args.full else 3)
    if args.only in (None, "warm"):
        warm(args)
    if args.only in (None, "edit"):
        edit(args)
    if args.only in (None, "parallel"):
        parallel(args)


if __name__ == "__main__":
    main()
