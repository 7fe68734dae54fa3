"""`scene build`: plan, look up the cache, run the missing jobs in a process pool, write outputs and the report."""
from __future__ import annotations

import os
import signal
import time

from ..diagnostics import E_UNREADABLE, Diagnostic, Span
from ..outfile import atomic_path, uninterrupted
from ..record import field, record
from . import cache as C
from .jobs import Job, JobResult, PassOut, Task, diag_in, run_job
from .plan import Plan, canonical, glsl_targets

SCHEMA = "fxtool.scene/1"
E_WRITE = "E0908"


@record
class Options:
    jobs: int = 0  # 0: the CPU count
    cache_dir: str = ""
    verify: bool = False
    dry_run: bool = False
    progress: object = None  # callable(done, total, label) or None


@record
class Outcome:
    report: dict
    inputs: list  # every file read, absolute, sorted (the depfile's prerequisites)
    status: int
    diagnostics: list = field(default_factory=list)
    log: list = field(default_factory=list)  # (status word, record) in build order


def make_jobs(plan: Plan, verify: bool) -> tuple:
    """(jobs, diagnostics): one job per effect file and preprocessed form, tasks in plan order."""
    m = plan.manifest
    groups: dict = {}
    target_in_name = len(glsl_targets(m)) > 1
    for v in plan.variants:
        groups.setdefault((v.file, canonical(v.defines)), []).append(v)
    jobs, diags, sources = [], [], {}
    for (f, _), variants in sorted(groups.items(), key=lambda kv: kv[0][0]):  # by file, then plan order
        if f not in sources:
            try:
                with open(f, "rb") as fh:
                    sources[f] = fh.read()
            except OSError as e:
                sources[f] = None
                diags.append(Diagnostic(E_UNREADABLE, f"cannot read file: {e.strerror or e}", Span(f, 1, 1)))
        if sources[f] is None:
            continue
        v0 = variants[0]
        stem = os.path.splitext(v0.effect)[0]
        tasks = [Task(f"{stem}/{v.name}", v.shown, v.uniforms, v.uniform_spans, v.selections, m.targets,
                      target_in_name, list(v.scanned)) for v in variants]
        jobs.append(Job(v0.effect, f, sources[f], dict(v0.defines), list(m.include_dirs), tasks,
                        sorted(plan.scans[f].files), verify, not plan.scans[f].missing))
    return jobs, diags


def safe_run(job: Job) -> JobResult:
    """run_job, with an unexpected exception turned into a diagnosed failure of this job alone."""
    try:
        return run_job(job)
    except (Exception, RecursionError) as e:  # one broken effect must not cost the build
        from ..lint.engine import INTERNAL
        d = Diagnostic(INTERNAL, f"internal error while building {job.effect}: {type(e).__name__}: {e}",
                       Span(job.filename, 1, 1))
        return JobResult({job.filename: C.bytes_hash(job.source)}, [], [d], [], {}, loaded=False, cacheable=False)


def _quiet_worker():
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops the pool


def _run_all(jobs: list, n: int, progress) -> list:
    results = [None] * len(jobs)
    if n <= 1 or len(jobs) <= 1:
        for i, j in enumerate(jobs):
            results[i] = safe_run(j)
            if progress:
                progress(i + 1, len(jobs), j.effect)
        return results
    import multiprocessing
    # Workers ignore Ctrl-C from birth (the terminal signals the whole group): the parent stops the pool.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        pool = multiprocessing.get_context().Pool(min(n, len(jobs)), initializer=_quiet_worker)
    finally:
        signal.signal(signal.SIGINT, previous)
    try:
        done = 0
        for i, r in pool.imap_unordered(_indexed, list(enumerate(jobs)), chunksize=1):
            results[i] = r
            done += 1
            if progress:
                progress(done, len(jobs), jobs[i].effect)
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
    return results


def _indexed(item):
    i, job = item
    return i, safe_run(job)


def _replay(cache: C.Cache, entry: dict):
    """A JobResult from a level-a entry whose inputs are unchanged, or None when a level-b blob is gone."""
    passes = []
    for rec in entry["passes"]:
        files = {}
        if rec["content"]:
            blob = cache.get("b", rec["content"])
            if blob is None or sorted(blob["files"]) != rec["names"]:
                return None
            files = {k: v.encode("utf-8") for k, v in blob["files"].items()}
        passes.append(PassOut(rec["task"], rec["technique"], rec["pass"], rec["target"], files, rec["content"],
                              rec["ops_before"], rec["ops_after"], [diag_in(d) for d in rec["diagnostics"]]))
    return JobResult(entry["inputs"], passes, [diag_in(d) for d in entry["diagnostics"]], entry["skipped"], {},
                     loaded=entry["loaded"])


def _entry_of(r: JobResult) -> dict:
    return {"inputs": r.inputs, "passes": [p.record() for p in r.passes],
            "diagnostics": [d.to_dict() for d in r.diagnostics], "skipped": r.skipped, "loaded": r.loaded}


def _write_bytes(path: str, data: bytes) -> bool:
    """Write `path` atomically unless it already holds `data` (untouched files keep their times)."""
    try:
        with open(path, "rb") as f:
            if f.read() == data:
                return False
    except OSError:
        pass
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with uninterrupted(), atomic_path(path) as tmp, open(tmp, "wb") as f:
        f.write(data)
    return True


def build(plan: Plan, opts: Options) -> Outcome:
    m = plan.manifest
    t_start = time.perf_counter()
    seconds = {}
    cache = C.Cache(opts.cache_dir, writable=not opts.dry_run)
    jobs, diags = make_jobs(plan, opts.verify)
    # ---- cache lookups
    t0 = time.perf_counter()
    results: list = [None] * len(jobs)
    from_cache = [False] * len(jobs)
    keys = [j.key() for j in jobs]
    for i, j in enumerate(jobs):
        entry = cache.get("a", keys[i])
        if entry is not None and C.inputs_unchanged(entry["inputs"]):
            r = _replay(cache, entry)
            if r is not None:
                results[i], from_cache[i] = r, True
    seconds["cache"] = time.perf_counter() - t0
    todo = [i for i in range(len(jobs)) if results[i] is None]
    # ---- run what the cache does not have
    t0 = time.perf_counter()
    if not opts.dry_run:
        n = opts.jobs or os.cpu_count() or 1
        ran = _run_all([jobs[i] for i in todo], n, opts.progress)
        for i, r in zip(todo, ran):
            results[i] = r
    seconds["build"] = time.perf_counter() - t0
    # ---- outputs
    t0 = time.perf_counter()
    outcome = _assemble(plan, jobs, results, from_cache, cache, opts, diags)
    seconds["write"] = time.perf_counter() - t0
    if not opts.dry_run:
        for i in todo:
            r = results[i]
            if r.cacheable:
                cache.put("a", keys[i], _entry_of(r))
    seconds["total"] = time.perf_counter() - t_start
    outcome.report["seconds"] = {k: round(v, 4) for k, v in seconds.items()}
    outcome.report["cache"] = {"folder": os.path.relpath(opts.cache_dir, m.root).replace(os.sep, "/"),
                               "corrupt_entries": cache.corrupt, "jobs_from_cache": sum(from_cache),
                               "jobs_run": 0 if opts.dry_run else len(todo)}
    return outcome


def _assemble(plan: Plan, jobs, results, from_cache, cache: C.Cache, opts: Options, diags) -> Outcome:
    m = plan.manifest
    outputs, log, inputs = [], [], {m.path}
    skipped = list(plan.skipped)
    counts = {"requested": plan.counts["excluded"] + plan.counts["merged"], "excluded": plan.counts["excluded"],
              "merged": plan.counts["merged"], "unique": 0, "emitted": 0, "cache_hits": 0, "failed": 0}
    by_content: dict = {}
    written = 0
    for ji, (job, r) in enumerate(zip(jobs, results)):
        inputs.add(job.filename)
        if r is None:  # dry run, not in the cache
            for task in job.tasks:
                for t, p in task.scanned:
                    for target in task.targets:
                        rec = _record(m, job, task, t, p, target, None)
                        outputs.append(rec)
                        counts["requested"] += 1
                        log.append(("would build", rec))
            continue
        inputs.update(r.inputs)
        diags.extend(r.diagnostics)
        for s in r.skipped:
            if s not in skipped:
                skipped.append(s)
        if not r.loaded:
            n = sum(len(t.scanned) for t in job.tasks) * len(m.targets) or 1
            counts["requested"] += n
            counts["failed"] += n
            rec = {"effect": job.effect, "defines": job.tasks[0].shown, "failed": True,
                   "diagnostics": [d.code for d in r.diagnostics]}
            log.append(("failed", rec))
            continue
        for po in r.passes:
            task = job.tasks[po.task]
            counts["requested"] += 1
            rec = _record(m, job, task, po.technique, po.pass_, po.target, po)
            if po.diagnostics:
                diags.extend(po.diagnostics)
                counts["failed"] += 1
                rec["failed"] = True
                outputs.append(rec)
                log.append(("failed", rec))
                continue
            first = by_content.get(po.content)
            if first is not None:
                rec.update(same_as=first["key"], files=first["files"], cached=first["cached"])
                counts["merged"] += 1
                outputs.append(rec)
                log.append(("same", rec))
                continue
            by_content[po.content] = rec
            counts["unique"] += 1
            if from_cache[ji]:
                cached = True
            else:
                cached = cache.get("b", po.content) is not None
                if not cached and not opts.dry_run:
                    cache.put("b", po.content, {"target": po.target,
                                                "files": {k: v.decode("utf-8") for k, v in po.files.items()}})
            rec["cached"] = cached
            counts["cache_hits" if cached else "emitted"] += 1
            paths = [os.path.join(m.out, task.folder, name) for name in sorted(po.files)]
            rec["files"] = [m.rel(p) for p in paths]
            if not opts.dry_run:
                for p, name in zip(paths, sorted(po.files)):
                    try:
                        written += _write_bytes(p, po.files[name])
                    except OSError as e:
                        diags.append(Diagnostic(E_WRITE, f"cannot write output: {e.strerror or e}", Span(p, 1, 1)))
            outputs.append(rec)
            log.append(("cached" if cached else "built", rec))
    built_any = any(not o.get("failed") for o in outputs)
    failed = counts["failed"] or any(d.severity == "error" for d in diags)
    status = 0 if not failed else (1 if built_any else 2)
    report = {"schema": SCHEMA, "manifest": os.path.basename(m.path), "targets": list(m.targets),
              "out": m.rel(m.out), "counts": counts, "outputs": outputs, "skipped": skipped,
              "diagnostics": [_report_diag(m, d) for d in diags], "files_written": written}
    return Outcome(report, sorted(inputs), status, diags, log)


def _record(m, job: Job, task: Task, technique, pass_, target, po) -> dict:
    key = C.key("output", job.effect, task.folder, technique, pass_, target)[:16]
    return {"effect": job.effect, "defines": task.shown, "uniforms": task.uniforms, "variant": task.folder.rsplit("/", 1)[-1],
            "technique": technique, "pass": pass_, "target": target, "files": [], "key": key, "same_as": None,
            "cached": False, "ops_before": po.ops_before if po else None, "ops_after": po.ops_after if po else None,
            "content": po.content if po else None}


def _report_diag(m, d: Diagnostic) -> dict:
    out = d.to_dict()
    if os.path.isabs(out["file"]):
        out["file"] = m.rel(out["file"])
    return out

