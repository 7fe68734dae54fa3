"""`fxtool bench SPEC.toml`: run time against error of shader variants on the NumPy and GL backends."""
from __future__ import annotations

import sys


def add_arguments(p) -> None:
    from .common import add_report, add_source_arguments
    add_source_arguments(p)
    p.add_argument("spec", help="benchmark spec (TOML)")
    p.add_argument("--backend", choices=("numpy", "gl", "all"), default="numpy", help="backend(s) to time")
    add_report(p)
    p.add_argument("--plot", metavar="OUT.png", help="write a time-vs-max-error plot (Pareto front marked)")
    p.add_argument("--samples", type=int, help="override the spec's sample count")
    p.add_argument("--runs", type=int, help="override the spec's number of timed runs (>= 5 recommended)")
    p.add_argument("--progress", action="store_true", default=None, help="force the progress bar on stderr")


def start_up() -> None:
    """The front end, imported and its parser built during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()


def run(args) -> int:
    """Exit 0; 1 when variants were skipped on gl (the rest measured and written); 2 on bad input."""
    from .common import check_output_path, load_effect, require_extra, write_report
    if args.plot:
        require_extra("plot", "--plot")
    if args.backend != "numpy":
        require_extra("gl", f"--backend {args.backend}")
    check_output_path(args.report, "--report")
    check_output_path(args.plot, "--plot")
    from ..bench.core import run_bench
    from ..bench.core import make_runner_factory
    from ..bench.runners import keep_freed_memory
    from ..bench.entry import bind_sweep, entry_inputs, find_entry
    from ..bench.report import Progress, bench_table, plot
    from ..bench.spec import load_spec
    spec = load_spec(args.spec)
    if args.samples:
        spec.samples = max(1, args.samples)
    if args.runs:
        spec.runs = max(1, args.runs)
    effect = load_effect(args, spec.effect, spec.defines)
    fns = [find_entry(effect, v.entry) for v in spec.variants]
    fns += [find_entry(effect, v.reference) for v in spec.variants]
    ports = entry_inputs(fns[0])
    sweep = bind_sweep(effect, fns, spec.uniforms)
    backends = ("numpy", "gl") if args.backend == "all" else (args.backend,)
    keep_freed_memory()  # timings independent of what the process freed before (bench.runners)
    result = run_bench(spec, make_runner_factory(effect, spec), ports, sweep, backends,
                       progress=Progress(args.progress))
    print(bench_table(result))
    if args.report:
        write_report(args.report, result)
    if args.plot:
        plot(result, args.plot)
    if result["skipped"]:
        sys.stderr.write(f"fxtool bench: {len(result['skipped'])} variant(s) skipped on gl (see table)\n")
        return 1
    return 0
