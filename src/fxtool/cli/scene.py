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


def _executor(text: str) -> str:
    import re
    if text == "local" or re.fullmatch(r"dask://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):[0-9]{1,5}", text):
        return text
    raise argparse.ArgumentTypeError(f"'{text}' is not an executor (local, or dask://HOST:PORT)")


def _timeout(text: str) -> float:
    try:
        t = float(text)
    except ValueError:
        t = -1.0
    if not t >= 0 or t == float("inf"):
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds (0: no limit)")
    return t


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
    b.add_argument("--executor", type=_executor, default="local", metavar="local|dask://HOST:PORT",
                   help="where cache misses are built: a local process pool of -j N (default), or the workers of a "
                        "running Dask scheduler (pip install 'fxtool[cluster]')")
    b.add_argument("--job-timeout", type=_timeout, default=300.0, metavar="SECONDS",
                   help="a job running longer is sent once more, then reported failed (default 300; 0: no limit)")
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

    from ..scene import uptodate
    start = time.time_ns()  # before anything is read: a file changed after this is racy for the next build
    t0 = time.perf_counter()
    if args.executor.startswith("dask://"):
        _require_distributed()
    manifest_path = os.path.abspath(args.manifest)
    cache_dir = os.path.abspath(args.cache) if args.cache else os.path.join(os.path.dirname(manifest_path),
                                                                            ".fxtool-cache")
    validator = None
    if args.validate and not args.dry_run:  # E0013 before any work when glslangValidator is not on PATH
        from ..back.glsl.validate import validator_path
        validator = validator_path("--validate")
    state = None
    if not args.dry_run and validator is None:  # --validate reads the outputs again: no answer from metadata
        # the depfile names the report relative to the working folder: a depfile's state is the folder's too
        depfile = args.depfile and [os.path.abspath(args.depfile), os.getcwd()]
        state = uptodate.state_file(cache_dir, manifest_path, args.report and os.path.abspath(args.report), depfile,
                                    args.verify)
        hit = uptodate.check(state)
        if hit is not None and os.path.isfile(hit["report_path"]):
            return _answer_up_to_date(args, hit, state, start, t0)
        uptodate.forget(state)
    return _full_build(args, cache_dir, state, start, t0, validator)


def _answer_up_to_date(args, hit: dict, state: str, start: int, t0: float) -> int:
    """Nothing changed since the build that recorded `hit`: say what it said, and write its no-op report."""
    import time

    from ..outfile import write_atomic
    from ..scene import uptodate
    if hit["diagnostics"]:
        _print_diagnostics([uptodate.diag_in(d) for d in hit["diagnostics"]])
    w = sys.stdout.write
    for word, text in hit["log"]:
        if word == "failed" or args.verbose:
            w(f"[{word}] {text}\n")
    seconds = time.perf_counter() - t0
    head, was = hit["noop_head"], hit["executor"]
    if args.executor != was:  # nothing was sent; the report names the executor of this command, as a full no-op does
        import json
        head = head.replace(f'"executor": {json.dumps(was)}', f'"executor": {json.dumps(args.executor)}', 1)
    text = uptodate.noop_text(head, seconds, hit["rehashed"], len(hit["files"]))
    report_path = hit["report_path"]
    written_at = time.time_ns()
    try:
        write_atomic(report_path, text)
    except OSError as e:
        from ..codes import E_WRITE
        from ..diagnostics import Span, error
        raise error(E_WRITE, f"cannot write report: {e.strerror or e}", Span(report_path, 1, 1)) from None
    uptodate.refresh(state, hit, start, written_at, text.encode("utf-8"))
    w(_summary(hit["counts"], seconds, report_path, True) + " (up to date)\n")
    return hit["status"]


def _summary(c: dict, seconds: float, report_path, with_report: bool) -> str:
    return (f"scene: {c['requested']} requested, {c['excluded']} excluded, {c['merged']} merged, {c['unique']} "
            f"unique: {c['emitted']} emitted, {c['cache_hits']} from cache, {c['failed']} failed ({seconds:.2f} s)"
            + (f"; report {os.path.relpath(report_path)}" if with_report else ""))


def _require_distributed() -> None:
    import importlib.util
    if importlib.util.find_spec("distributed") is None:
        from ..codes import E_MISSING_PACKAGE
        from .common import usage_error
        raise usage_error(E_MISSING_PACKAGE, "--executor dask:// needs the optional package 'distributed', which "
                                             "cannot be imported: pip install 'fxtool[cluster]'")


def _full_build(args, cache_dir: str, state, start: int, t0: float, validator=None) -> int:
    import time

    from ..diagnostics import Span, error
    from ..scene import load, plan, uptodate
    from ..codes import E_INTERNAL, E_WRITE
    from ..scene.build import Options, build, remove_outputs, stale_outputs
    from ..scene.dispatch import ExecutorError
    from .common import write_report
    from ..scene.depfile import write as write_depfile
    m = load(args.manifest)
    p = plan(m)
    t_plan = time.perf_counter() - t0
    progress = _progress_bar() if sys.stderr.isatty() else None
    opts = Options(jobs=args.jobs, cache_dir=cache_dir, verify=args.verify, dry_run=args.dry_run, progress=progress,
                   executor=args.executor, job_timeout=args.job_timeout)
    try:
        outcome = build(p, opts)
    except KeyboardInterrupt:
        if progress:
            sys.stderr.write("\r\x1b[K")
        sys.stderr.write("fxtool scene: interrupted; outputs written so far are complete, the report is not "
                         "updated\n")
        return 130
    except ExecutorError as e:
        if progress:
            sys.stderr.write("\r\x1b[K")
        sys.stderr.write(f"fxtool scene: error: {e}\n")
        return 2
    finally:
        if progress:
            progress(None, None, None)
    report = outcome.report
    report["seconds"] = {"plan": round(t_plan, 4), **report["seconds"]}
    report["up_to_date"] = {"from_metadata": False, "files_checked": 0, "rehashed": 0}
    _print_diagnostics(outcome.diagnostics)
    w = sys.stdout.write
    log = []  # [word, text] as a no-op rebuild prints it: what was built now comes from the cache
    for word, rec in outcome.log:
        what = f"{rec['technique']}.{rec['pass']} {rec['target']}" if "technique" in rec else "(did not load)"
        extra = f" = {rec['same_as']}" if word == "same" else ""
        text = f"{rec['effect']} {rec.get('variant', _shown(rec['defines']))} {what}{extra}"
        if word in ("built", "failed", "would build") or args.verbose:
            w(f"[{word}] {text}\n")
        log.append(["cached" if word == "built" else word, text])
    report_path = args.report or os.path.join(m.out, "scene-report.json")
    # Outputs the previous build listed and this one no longer produces (a manifest change) go.
    stale = stale_outputs(m, _previous_report(report_path), outcome)
    if args.dry_run:
        report["removed"] = []
        for path in stale:
            w(f"[would remove] {m.rel(path)}\n")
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
    w(_summary(c, report['seconds']['total'] + t_plan, report_path, not args.dry_run or args.report) + "\n")
    internal = any(d.code == E_INTERNAL for d in outcome.diagnostics)
    if validator is not None:
        from ..back.glsl.validate import validate_files
        written = sorted({os.path.join(m.root, f) for o in report["outputs"] for f in o.get("files", ())})
        rejected = validate_files(written, validator)
        _print_diagnostics(rejected)
        internal = internal or bool(rejected)
    status = 2 if internal else outcome.status  # an internal error (E0999) exits 2 on every command
    if state is not None and outcome.complete and not any(d.code == E_WRITE for d in outcome.diagnostics):
        written = [os.path.abspath(report_path)]
        if args.depfile:
            written.append(os.path.abspath(args.depfile))
        uptodate.record(state, start, m, outcome.hashes, written, os.path.abspath(report_path), report, log,
                        [d.to_dict() for d in outcome.diagnostics], status)
    return status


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
