"""`fxtool bench SPEC.toml`: run time against error of shader variants on the NumPy and GL backends."""
from __future__ import annotations

import json
import sys


def add_arguments(p) -> None:
    from ..cli import add_source_arguments
    add_source_arguments(p)
    p.add_argument("spec", help="benchmark spec (TOML)")
    p.add_argument("--backend", choices=("numpy", "gl", "all"), default="numpy", help="backend(s) to time")
    p.add_argument("--json", metavar="OUT", help="write the results as JSON")
    p.add_argument("--plot", metavar="OUT.png", help="write a time-vs-max-error plot (Pareto front marked)")
    p.add_argument("--samples", type=int, help="override the spec's sample count")
    p.add_argument("--runs", type=int, help="override the spec's number of timed runs (>= 5 recommended)")
    p.add_argument("--progress", action="store_true", default=None, help="force the progress bar on stderr")


def make_runner_factory(effect, spec, gl_context=None):
    """(backend, entry, dtype) -> Runner, caching compiled entries."""
    from .entry import entry_inputs, find_entry
    from .runners import NumpyRunner
    cache = {}

    def make(backend, entry, dtype):
        key = (backend, entry, dtype)
        if key not in cache:
            fn = find_entry(effect, entry)
            ports = entry_inputs(fn)
            if backend == "numpy":
                cache[key] = NumpyRunner(effect, entry, dtype, spec.output, spec.components, ports=ports)
            else:
                from .gl import GLRunner
                cache[key] = GLRunner(effect, entry, spec.output, spec.components, ports=ports, size=spec.gl_size,
                                      context=gl_context)
        return cache[key]
    return make


def run(args) -> int:
    from ..cli import defines_of
    import fxtool
    from .core import run_bench
    from .entry import bind_sweep, entry_inputs, find_entry
    from .report import Progress, bench_table, plot
    from .spec import load_spec
    spec = load_spec(args.spec)
    if args.samples:
        spec.samples = max(1, args.samples)
    if args.runs:
        spec.runs = max(1, args.runs)
    effect = fxtool.load(spec.effect, defines={**spec.defines, **defines_of(args)}, include_dirs=args.include_dirs)
    fns = [find_entry(effect, v.entry) for v in spec.variants] + [find_entry(effect, v.reference) for v in spec.variants]
    ports = entry_inputs(fns[0])
    sweep = bind_sweep(effect, fns, spec.uniforms)
    backends = ("numpy", "gl") if args.backend == "all" else (args.backend,)
    result = run_bench(spec, make_runner_factory(effect, spec), ports, sweep, backends,
                       progress=Progress(args.progress))
    print(bench_table(result))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    if args.plot:
        plot(result, args.plot)
    if result["skipped"] and args.backend != "numpy":
        sys.stderr.write(f"fxtool bench: {len(result['skipped'])} variant(s) skipped on gl (see table)\n")
    return 0
