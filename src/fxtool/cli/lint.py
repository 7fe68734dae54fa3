"""`fxtool lint`: lint effect files and folders; formats, selection, fixes, exit 0 clean / 1 findings / 2 errors."""
from __future__ import annotations

import os
import sys

from ..diagnostics import Diagnostic, FxError, Span, error
from .common import usage_error
from ..codes import E_JOBS, E_SELECTOR, E_STDIN_MIXED, E_UNREADABLE


def _codes(values) -> list:
    out = []
    for v in values or []:
        out.extend(x.strip().upper() for x in v.split(",") if x.strip())
    return out


def add_arguments(p) -> None:
    from .common import add_output_format, add_source_arguments
    from ..lint.output import FORMATS
    p.add_argument("paths", nargs="*", default=["."], metavar="PATH",
                   help="files or folders (folders are walked for *.fx, *.fxh, *.hlsl); - reads standard input")
    p.add_argument("--stdin-filename", metavar="PATH",
                   help="the name of standard input's text: for diagnostics, configuration and includes")
    add_output_format(p, FORMATS)
    p.add_argument("--statistics", action="store_true",
                   help="print the number of findings per rule (with those fixable, and a total)")
    p.add_argument("-q", "--quiet", action="store_true", help="print the findings only: no summary, no progress")
    p.add_argument("--select", action="append", metavar="CODES", help="rules to enable, by code or prefix")
    p.add_argument("--ignore", action="append", metavar="CODES", help="rules to disable, by code or prefix")
    p.add_argument("--extend-select", action="append", metavar="CODES", help="rules to enable in addition")
    p.add_argument("--fix", action="store_true", help="apply safe fixes in place")
    p.add_argument("--unsafe-fixes", action="store_true",
                   help="--fix and --diff also apply unsafe fixes (renames of names the application looks up)")
    p.add_argument("--diff", action="store_true", help="print the fixes as a unified diff, change nothing")
    p.add_argument("--add-noqa", action="store_true",
                   help="add a `// noqa: CODE` for every current finding (errors keep theirs), to adopt the rules on "
                        "existing code and fail only on new findings")
    p.add_argument("--watch", action="store_true",
                   help="lint again whenever a linted file or one of its includes changes (Ctrl-C stops)")
    p.add_argument("--exclude", action="append", metavar="PATTERNS",
                   help="files and folders to skip when walking folders, replacing the configured `exclude` "
                        "(comma-separated gitignore-style patterns)")
    p.add_argument("--extend-exclude", action="append", metavar="PATTERNS",
                   help="patterns to skip in addition to the configured `exclude`")
    p.add_argument("--config", metavar="FILE", help="use this fxtool.toml / pyproject.toml")
    p.add_argument("--color", choices=("auto", "always", "never"), default="auto", help="colour the text output")
    p.add_argument("--exit-zero", action="store_true", help="exit 0 even when there are findings")
    p.add_argument("-j", "--jobs", type=int, metavar="N",
                   help="lint N files at a time in worker processes (default: one per CPU; -j 1: no workers)")
    add_source_arguments(p, encoding_default=None)  # None: the configuration's `encoding`


def _patterns(values) -> list:
    return [x.strip() for v in values or [] for x in v.split(",") if x.strip()]


def _validate(selectors, known) -> None:
    for s in selectors:
        if s != "ALL" and not any(c.startswith(s) for c in known):
            raise usage_error(E_SELECTOR, f"unknown rule selector '{s}' (see `fxtool rule --all`)")


def start_up() -> None:
    """The modules run() needs, imported during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()
    from ..lint import engine, registry  # noqa: F401
    registry.all_rules()


def run(args) -> int:
    from .common import defines_of
    from ..lint import engine, registry
    if args.jobs is not None and args.jobs < 1:
        raise usage_error(E_JOBS, f"-j {args.jobs}: the number of jobs must be at least 1")
    from ..codes import E_CONFIG
    from ..lint.config import ConfigCache
    known = registry.all_rules()
    opts = engine.Options(select=_codes(args.select), ignore=_codes(args.ignore),
                          extend_select=_codes(args.extend_select), defines=defines_of(args),
                          include_dirs=list(args.include_dirs or []), encoding=args.encoding,
                          unsafe_fixes=args.unsafe_fixes)
    _validate(opts.select + opts.ignore + opts.extend_select, known)
    if args.config and not os.path.isfile(args.config):
        raise error(E_CONFIG, "configuration file not found", Span(args.config, 1, 1))
    cache = ConfigCache(args.config, _patterns(args.exclude) if args.exclude else None,
                        _patterns(args.extend_exclude))
    if "-" in args.paths:
        if args.watch or args.add_noqa:
            from ..codes import E_STDIN_OPTION
            raise usage_error(E_STDIN_OPTION, "--watch and --add-noqa need files, not standard input")
        return _run_stdin(args, cache, opts)
    if args.watch:
        return _watch(args, cache, opts)
    return _run_once(args, cache, opts)[0]


def _run_once(args, cache, opts) -> tuple:
    """Lint (and fix, diff or add noqa to) the paths once: (exit code, the results)."""
    from ..lint import engine
    from ..lint.config import collect_files
    missing = [p for p in args.paths if not os.path.exists(p)]
    results = []
    for p in missing:
        results.append(engine.FileResult(p, [Diagnostic(E_UNREADABLE, "no such file or directory", Span(p, 1, 1))],
                                         failed=True))
    present = [p for p in args.paths if p not in missing]
    files = []
    for p in present:
        found = collect_files([p], cache)
        if os.path.isdir(p) and not found:  # a folder with nothing to lint says so (not "All checks passed!")
            sys.stderr.write(f"warning: no effect files (*.fx, *.fxh, *.hlsl) found in {p}\n")
        files += found
    job = (args.config, opts, "noqa" if args.add_noqa else args.fix, args.diff)
    fixed_total = 0
    diffs = []
    from ..bench.report import Progress
    progress = Progress(False if args.quiet else None, unit="files")
    for res, n, diff in _lint_all(files, job, _jobs(args.jobs, len(files)), cache, progress):
        fixed_total += n
        if diff:
            diffs.append(diff)
        results.append(res)
    failed = any(r.failed for r in results)
    if args.diff:
        sys.stdout.write("".join(diffs))
        n = len(diffs)
        sys.stderr.write(f"Would fix {n} file{'s' if n != 1 else ''}.\n" if n else "No fixes available.\n")
        return (2 if failed else (1 if diffs else 0)), results
    if args.add_noqa:
        sys.stderr.write(f"Added {fixed_total} noqa directive{'s' if fixed_total != 1 else ''}.\n")
    if not files and not missing and args.output_format == "text" and not args.statistics:
        return 0, results  # the warning said it all
    return _report(args, results, 0 if args.add_noqa else fixed_total, failed), results


def _watch(args, cache, opts) -> int:
    """Lint, then poll the linted files and their includes (and the folders for new files) twice a second;
    lint again on any change. Ends on Ctrl-C (exit 130, cli.main)."""
    import time

    def stamp(paths) -> dict:
        out = {}
        for p in paths:
            try:
                st = os.stat(p)
                out[p] = (st.st_mtime_ns, st.st_size)
            except OSError:
                out[p] = None
        return out

    from ..lint.config import collect_files
    global _WATCH_PIECES
    _WATCH_PIECES = {}
    while True:
        _, results = _run_once(args, cache, opts)
        watched = sorted({s for r in results for s in r.sources if os.path.isfile(s)}
                         | set(collect_files([p for p in args.paths if os.path.exists(p)], cache)))
        before = stamp(watched)
        sys.stderr.write(f"Watching {len(watched)} file{'s' if len(watched) != 1 else ''} for changes "
                         "(Ctrl-C stops).\n")
        sys.stdout.flush()
        sys.stderr.flush()
        while True:
            time.sleep(0.5)
            now = set(collect_files([p for p in args.paths if os.path.exists(p)], cache))
            if stamp(watched) != before or not now <= set(watched):
                break
        changed = [p for p, v in stamp(watched).items() if before.get(p) != v] or sorted(now - set(watched))
        sys.stderr.write(f"\nChanged: {', '.join(changed[:3])}{' ...' if len(changed) > 3 else ''}; linting "
                         "again.\n")


def _jobs(requested, n_files: int) -> int:
    """Worker processes to use: never more than files, none for a single file."""
    if requested is None:
        try:
            requested = len(os.sched_getaffinity(0))
        except AttributeError:  # not on Linux
            requested = os.cpu_count() or 1
    return max(1, min(requested, n_files))


_JOB = None  # (config path, engine.Options, fix, diff) of this process's lint run
_CACHE = None  # its lint.config.ConfigCache
_PIECES = None  # where files are linted in this process: path -> front.incremental.Pieces, the last runs' parses
# and lowerings (as the language server keeps them), so that a run after an edit redoes only what it changed
_WATCH_PIECES = None  # --watch: that store, kept across its runs (workers of a pool do not keep theirs: None)


def _init_worker(job, cache=None, pieces=None) -> None:
    global _JOB, _CACHE, _PIECES
    _JOB, _CACHE, _PIECES = job, cache, pieces


def _lint_one(path: str):
    """Lint one file (and fix or diff it): (FileResult, fixes applied, diff text). Runs in a worker or in-process."""
    global _CACHE
    from ..lint import engine
    from ..lint.config import ConfigCache
    config, opts, fix, diff = _JOB
    if _CACHE is None:
        _CACHE = ConfigCache(config)
    cfg = _CACHE.for_file(path)
    load = None
    if _PIECES is not None:
        from functools import partial
        from .. import loads
        from ..front.incremental import Pieces
        load = partial(loads, pieces=_PIECES.setdefault(path, Pieces()))
    res = engine.lint_file(path, cfg, opts, load)
    if fix == "noqa":
        return _add_noqa(res, path, cfg, opts)
    if (fix or diff) and not res.failed and engine.applicable_fixes(res.diagnostics, opts):
        new, n, fixed = engine.fix_result(res.text, path, cfg, opts, res=res)
        if n and new != res.text:
            if diff:
                return res, 0, engine.unified_diff(path, res.text, new)
            from ..source import write_source
            if write_source(path, res.text, new, engine.encoding_for(cfg, opts)):
                return fixed, n, ""
    return res, 0, ""


def _add_noqa(res, path: str, cfg, opts):
    """--add-noqa on one file: written (atomically) only where the result lints as before, less the suppressed
    findings, with the same errors."""
    from ..lint import engine
    if res.failed or res.text is None:
        return res, 0, ""
    new, n = engine.add_noqa(res.text, path, res.diagnostics)
    if not n:
        return res, 0, ""
    after = engine.lint_text(new, path, cfg, opts)
    errors = sorted((d.code, d.message) for d in res.diagnostics if engine.registry.get(d.code) is None)
    if after.failed or sorted((d.code, d.message) for d in after.diagnostics
                              if engine.registry.get(d.code) is None) != errors:
        return res, 0, ""
    from ..source import write_source
    if not write_source(path, res.text, new, engine.encoding_for(cfg, opts)):
        return res, 0, ""
    return after, n, ""


def _lint_all(files: list, job, jobs: int, cache=None, progress=None) -> list:
    """Every file's (result, fixes, diff), in the order of `files` whatever the number of workers; `progress`
    (bench.report.Progress) is told of each file done, and shows a long single file's phases."""
    if progress is None:
        from ..bench.report import Progress
        progress = Progress(False)
    if jobs <= 1:
        _init_worker(job, cache, _WATCH_PIECES)
        out = []
        for i, f in enumerate(files):
            with progress.watch(f if len(files) == 1 else f"{i + 1}/{len(files)} {f}"):
                out.append(_lint_one(f))
            if len(files) > 1:
                progress(i + 1, len(files), f)
        return out
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    # fork: workers start with fxtool already imported; elsewhere the platform's default start method
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    # the biggest files first, so that no worker is left with a big one at the end
    order = sorted(range(len(files)), key=lambda i: -_size(files[i]))
    out: list = [None] * len(files)
    from concurrent.futures import as_completed
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context(method), initializer=_init_worker,
                             initargs=(job,)) as pool:
        futures = {pool.submit(_lint_one, files[i]): i for i in order}
        for done, fut in enumerate(as_completed(futures), 1):
            out[futures[fut]] = fut.result()
            progress(done, len(files), files[futures[fut]])
    return out


def _size(path: str) -> int:
    try:
        return os.path.getsize(path)
    except OSError:
        return 0


def _run_stdin(args, cache, opts) -> int:
    """Editor mode, as ruff's: lint the text on standard input; with --fix print the fixed text instead."""
    from ..source import decode_source
    from ..lint import engine
    if len(args.paths) != 1:
        raise usage_error(E_STDIN_MIXED, "'-' (standard input) cannot be combined with other paths")
    path = args.stdin_filename or "<stdin>"
    cfg = cache.for_file(path if args.stdin_filename else os.path.join(os.getcwd(), "stdin.fx"))
    try:
        text = decode_source(sys.stdin.buffer.read(), path, engine.encoding_for(cfg, opts))
    except FxError as e:
        return _report(args, [engine.FileResult(path, e.diagnostics, failed=True)], 0, True)
    res = engine.lint_text(text, path, cfg, opts)
    if (args.fix or args.diff) and not res.failed:
        new, n = engine.fix_text(text, path, cfg, opts)
        if args.diff:
            sys.stdout.write(engine.unified_diff(path, text, new) if n and new != text else "")
            return 1 if n and new != text else 0
        sys.stdout.write(new)  # the fixed buffer goes back to the editor; findings that remain go to stderr
        res = engine.lint_text(new, path, cfg, opts)
        from ..lint import output
        sys.stderr.write(output.render_concise([res], args.unsafe_fixes))
        return 2 if res.failed else (1 if res.diagnostics and not args.exit_zero else 0)
    return _report(args, [res], 0, res.failed)


def _report(args, results, fixed_total, failed) -> int:
    from .. import __version__
    from ..lint import output
    out = sys.stdout
    fmt = args.output_format
    unsafe = getattr(args, "unsafe_fixes", False)
    if args.statistics:
        out.write(output.render_statistics(results, unsafe))
    elif fmt == "text":
        color = args.color == "always" or (args.color == "auto" and out.isatty() and not os.environ.get("NO_COLOR"))
        out.write(output.render_text(results, color, unsafe_fixes=unsafe))
        if not args.quiet:
            out.write(output.summary(results, fixed_total, unsafe))
    elif fmt == "concise":
        out.write(output.render_concise(results, unsafe))
    elif fmt == "json":
        out.write(output.render_json(results))
    elif fmt == "sarif":
        out.write(output.render_sarif(results, __version__))
    elif fmt == "github":
        out.write(output.render_github(results))
    if failed:
        return 2
    if args.exit_zero:
        return 0
    return 1 if any(r.diagnostics for r in results) else 0
