"""`fxtool scene plan|build|gc`: build only what a scene manifest uses (fxtool.scene), with a cache and a depfile."""
from __future__ import annotations

import argparse
import json
import os
import sys


def _size(text: str) -> int:
    from ..scene.cache import parse_size
    n = parse_size(text)
    if n is None:
        raise argparse.ArgumentTypeError(f"'{text}' is not a size (e.g. 500M, 2G, 4096)")
    return n


def _jobs(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = -1
    if n < 1:
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive number of jobs")
    return n


def add_arguments(parser) -> None:
    from .common import add_output_format
    sub = parser.add_subparsers(dest="scene_command", metavar="{plan,build,gc}")
    p = sub.add_parser("plan", help="count and list the variants a manifest would build (emits nothing)")
    p.add_argument("manifest", help="scene manifest (TOML)")
    add_output_format(p)
    b = sub.add_parser("build", help="build the manifest's variants into its out folder")
    b.add_argument("manifest", help="scene manifest (TOML)")
    b.add_argument("-j", dest="jobs", type=_jobs, default=0, metavar="N",
                   help="parallel jobs (default: the CPU count)")
    b.add_argument("--cache", metavar="DIR", help="cache folder (default: .fxtool-cache beside the manifest)")
    b.add_argument("--depfile", metavar="FILE", help="write a Make-syntax depfile (target: the report)")
    b.add_argument("--report", metavar="FILE", help="the JSON report (default: OUT/scene-report.json)")
    b.add_argument("--dry-run", action="store_true",
                   help="say what would be built; write nothing (the report only with --report)")
    b.add_argument("--verify", action="store_true",
                   help="check every specialised pass against its unspecialised form (NumPy, random inputs)")
    b.add_argument("--validate", action="store_true",
                   help="run glslangValidator on the GLSL written; a rejection is E0999 (exit 2)")
    b.add_argument("-v", "--verbose", action="store_true", help="also list outputs taken from the cache or merged")
    g = sub.add_parser("gc", help="bound the size of a scene cache (least recently used entries go first)")
    g.add_argument("--cache", metavar="DIR", required=True)
    g.add_argument("--max-size", type=_size, required=True, metavar="SIZE", help="e.g. 500M, 2G")
    parser.set_defaults(_scene_parser=parser)


def run(args) -> int:
    cmd = getattr(args, "scene_command", None)
    if cmd is None:
        args._scene_parser.print_help(sys.stderr)
        return 2
    return {"plan": _plan, "build": _build, "gc": _gc}[cmd](args)


def _shown(defines: dict) -> str:
    parts = [f"{k}={v}" for k, v in defines.items() if v is not None]
    return ",".join(parts) if parts else "-"


def _print_diagnostics(diags) -> None:
    """Diagnostics with paths relative to the working folder where they lie inside it."""
    from dataclasses import replace
    from .common import print_diagnostics
    cwd = os.getcwd()
    out = []
    for d in diags:
        f = d.span.file
        if os.path.isabs(f) and not os.path.relpath(f, cwd).startswith(".."):
            d = replace(d, span=replace(d.span, file=os.path.relpath(f, cwd)))
        out.append(d)
    print_diagnostics(out)


def _plan(args) -> int:
    from ..scene import load, plan
    m = load(args.manifest)
    p = plan(m)
    outs = [{"effect": v.effect, "defines": v.shown, "uniforms": v.uniforms, "variant": v.name,
             "technique": t, "pass": ps, "target": target} for v, t, ps, target in p.outputs()]
    if args.output_format == "json":
        json.dump({"schema": "fxtool.scene-plan/1", "manifest": os.path.basename(m.path), "counts": p.counts,
                   "variants": outs, "skipped": p.skipped}, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    w = sys.stdout.write
    for o in outs:
        w(f"{o['effect']}  {o['variant']}  {o['technique']}.{o['pass']}  {o['target']}\n")
    for s in p.skipped:
        w(f"skip {s['what']}: {s['reason']}\n")
    c = p.counts
    w(f"plan: {c['requested']} requested, {c['excluded']} excluded, {c['merged']} merged, {c['unique']} to build "
      "(outputs: pass x target; techniques and passes as the text shows them)\n")
    return 0


def _build(args) -> int:
    import time

    from ..diagnostics import Span, error
    from ..scene import load, plan
    from ..codes import E_INTERNAL, E_WRITE
    from ..scene.build import Options, build, remove_outputs, stale_outputs
    from .common import write_report
    from ..scene.depfile import write as write_depfile
    t0 = time.perf_counter()
    validator = None
    if args.validate and not args.dry_run:
        from ..back.glsl.validate import validator_path
        validator = validator_path("--validate")
    m = load(args.manifest)
    p = plan(m)
    t_plan = time.perf_counter() - t0
    cache_dir = os.path.abspath(args.cache) if args.cache else os.path.join(m.root, ".fxtool-cache")
    progress = _progress_bar() if sys.stderr.isatty() else None
    opts = Options(jobs=args.jobs, cache_dir=cache_dir, verify=args.verify, dry_run=args.dry_run, progress=progress)
    try:
        outcome = build(p, opts)
    except KeyboardInterrupt:
        if progress:
            sys.stderr.write("\r\x1b[K")
        sys.stderr.write("fxtool scene: interrupted; outputs written so far are complete, the report is not "
                         "updated\n")
        return 130
    finally:
        if progress:
            progress(None, None, None)
    report = outcome.report
    report["seconds"] = {"plan": round(t_plan, 4), **report["seconds"]}
    _print_diagnostics(outcome.diagnostics)
    w = sys.stdout.write
    for word, rec in outcome.log:
        if word in ("built", "failed", "would build") or args.verbose:
            what = f"{rec['technique']}.{rec['pass']} {rec['target']}" if "technique" in rec else "(did not load)"
            extra = f" = {rec['same_as']}" if word == "same" else ""
            w(f"[{word}] {rec['effect']} {rec.get('variant', _shown(rec['defines']))} {what}{extra}\n")
    report_path = args.report or os.path.join(m.out, "scene-report.json")
    # Outputs the previous build listed and this one no longer produces (a manifest change) go.
    stale = stale_outputs(m, _previous_report(report_path), outcome)
    if args.dry_run:
        report["removed"] = []
        for p in stale:
            w(f"[would remove] {m.rel(p)}\n")
    else:
        report["removed"] = remove_outputs(m, stale)
        for rel in report["removed"]:
            w(f"[removed] {rel}\n")
    c = report["counts"]
    if not args.dry_run or args.report:
        try:
            os.makedirs(os.path.dirname(os.path.abspath(report_path)), exist_ok=True)
            write_report(report_path, report)
            if args.depfile and not args.dry_run:
                target = os.path.relpath(report_path) if not args.report else args.report
                write_depfile(args.depfile, target, outcome.inputs)
        except OSError as e:
            raise error(E_WRITE, f"cannot write {e.filename or 'output'}: {e.strerror or e}",
                        Span(args.report or args.depfile or m.path, 1, 1)) from None
    w(f"scene: {c['requested']} requested, {c['excluded']} excluded, {c['merged']} merged, {c['unique']} unique: "
      f"{c['emitted']} emitted, {c['cache_hits']} from cache, {c['failed']} failed "
      f"({report['seconds']['total'] + t_plan:.2f} s)" + ("" if args.dry_run and not args.report else
                                                          f"; report {os.path.relpath(report_path)}") + "\n")
    internal = any(d.code == E_INTERNAL for d in outcome.diagnostics)
    if validator is not None:
        from ..back.glsl.validate import validate_files
        written = sorted({os.path.join(m.root, f) for o in report["outputs"] for f in o.get("files", ())})
        rejected = validate_files(written, validator)
        _print_diagnostics(rejected)
        internal = internal or bool(rejected)
    return 2 if internal else outcome.status  # an internal error (E0999) exits 2 on every command


def _previous_report(path: str):
    """The report an earlier build left at `path`, or None (missing, unreadable, not JSON)."""
    import json
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _progress_bar():
    state = {"shown": False}

    def show(done, total, label):
        if done is None:
            if state["shown"]:
                sys.stderr.write("\r\x1b[K")
                sys.stderr.flush()
            return
        width = 24
        fill = width * done // max(total, 1)
        sys.stderr.write(f"\r[{'#' * fill}{'.' * (width - fill)}] {done}/{total} {label}\x1b[K")
        sys.stderr.flush()
        state["shown"] = True
    return show


def _gc(args) -> int:
    from ..scene.cache import gc
    if not os.path.isdir(args.cache):
        from ..diagnostics import Span, error
        from ..codes import E_WRITE
        raise error(E_WRITE, "no such cache folder", Span(args.cache, 1, 1))
    r = gc(args.cache, args.max_size)
    sys.stdout.write(f"gc: removed {r['removed']} of {r['entries']} entries, "
                     f"{r['bytes_before']} -> {r['bytes_after']} bytes\n")
    return 0
