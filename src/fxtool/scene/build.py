"""`scene build`: plan, look up the cache, run the missing jobs in a process pool, write outputs and the report."""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field, replace

from ..diagnostics import Diagnostic, FxError, Span
from ..outfile import atomic_path, uninterrupted
from . import cache as C
from .jobs import Form, Job, JobResult, PassOut, Task, form_key, infer, run_job
from .uptodate import diag_in
from .plan import Plan, canonical, glsl_targets
from ..codes import E_INTERNAL, E_JOB_FAILED, E_UNREADABLE, E_WRITE

SCHEMA = "fxtool.scene/1"


@dataclass
class Options:
    jobs: int = 0  # 0: the CPU count
    cache_dir: str = ""
    verify: bool = False
    dry_run: bool = False
    progress: object = None  # callable(done, total, label) or None
    executor: object = "local"  # "local" (a process pool of `jobs`), "dask://HOST:PORT", a concurrent.futures.Executor
    job_timeout: float = 300.0  # seconds a job may run (0: no limit); past it, sent once more, then failed


@dataclass
class Outcome:
    report: dict
    inputs: list  # every file read, absolute, sorted (the depfile's prerequisites)
    status: int
    diagnostics: list = field(default_factory=list)
    log: list = field(default_factory=list)  # (status word, record) in build order
    hashes: dict = field(default_factory=dict)  # input (absolute) -> the hash of what the build read
    complete: bool = False  # every input known and every result cacheable: a no-op may be answered from metadata


@dataclass
class Unit:
    """One form of one effect file in build order: the job that holds its inputs, and its result."""
    job: Job
    form: Form
    result: JobResult = None
    from_cache: bool = False
    revalidated: bool = False  # from cache although an include changed: the change reaches none of its passes


def _pack(f: str, source: bytes, scanned: list, include_dirs: list, forms: list, scan_missing: bool) -> tuple:
    """(files, aliases, shown): the bytes of every file the effect (`source`, read from `f`) can include, by real
    path.

    The text scan's files suffice when every #include it saw resolved; otherwise (a computed `#include MACRO`,
    an include found only ignoring case) each form is preprocessed here once, recording what it reads. That
    costs a second preprocess per form (here in the parent, then again in the worker that builds it)."""
    files, shown, aliases = {}, {}, {}
    roots = [os.path.dirname(f)] + list(include_dirs)
    for p in scanned:
        real = os.path.realpath(p)
        try:
            with open(real, "rb") as fh:
                files[real] = fh.read()
        except OSError:
            continue
        shown.setdefault(real, p)
        for r in roots:  # where a symlink sits between an include folder and the file
            if p.startswith(r.rstrip(os.sep) + os.sep):
                formed = os.path.normpath(os.path.join(os.path.realpath(r), os.path.relpath(p, r)))
                if formed != real:
                    aliases[formed] = real
    for p in [f] + list(include_dirs):
        if os.path.normpath(p) != os.path.realpath(p):
            aliases[os.path.normpath(p)] = os.path.realpath(p)
    if scan_missing:
        from ..front.includefs import RecordingFS
        from ..front.preprocess import preprocess
        from ..source import decode_source
        for form in forms:
            rec = RecordingFS()
            try:  # an undecodable or broken effect fails its own job later, not the build
                preprocess(decode_source(source, f), f, dict(form.defines), list(include_dirs), fs=rec)
            except FxError:
                pass
            for real, data in rec.read.items():
                files.setdefault(real, data)
                shown.setdefault(real, real)
    return files, aliases, shown


def make_units(plan: Plan, verify: bool) -> tuple:
    """(units, diagnostics): a form per effect file and preprocessed form, in plan order by file; the forms of a
    file share one Job (the same packed inputs)."""
    m = plan.manifest
    groups: dict = {}
    target_in_name = len(glsl_targets(m)) > 1
    for v in plan.variants:
        groups.setdefault(v.file, {}).setdefault(canonical(v.defines), []).append(v)
    units, diags = [], []
    for f in sorted(groups):
        try:
            with open(f, "rb") as fh:
                source = fh.read()
        except OSError as e:
            diags.append(Diagnostic(E_UNREADABLE, f"cannot read file: {e.strerror or e}", Span(f, 1, 1)))
            continue
        forms = []
        s = plan.scans[f]
        for variants in groups[f].values():
            v0 = variants[0]
            stem = os.path.splitext(v0.effect)[0]
            tasks = [Task(f"{stem}/{v.name}", v.shown, v.uniforms, v.uniform_spans, v.selections, m.targets,
                          target_in_name, list(v.scanned)) for v in variants]
            form = Form(dict(v0.defines), tasks)
            form.key = form_key(f, source, list(m.include_dirs), form, verify, s.files)
            forms.append(form)
        files, aliases, shown = _pack(f, source, s.files, m.include_dirs, forms, s.missing)
        job = Job(v0.effect, f, source, list(m.include_dirs),
                  forms, files, aliases, shown, verify, not s.missing)
        units.extend(Unit(job, form) for form in forms)
    return units, diags


def failed_results(job: Job, message: str, code: str = E_INTERNAL) -> list:
    """A diagnosed failure of every form of `job` alone (E0999: it raised, a bug; E0911: its worker was lost or
    it ran past its time): the rest of the build goes on."""
    d = Diagnostic(code, message, Span(job.filename, 1, 1))
    return [JobResult({job.filename: C.bytes_hash(job.source)}, [], [d], [], {}, loaded=False, cacheable=False)
            for _ in job.forms]


def safe_run(job: Job) -> list:
    """run_job, with an unexpected exception turned into a diagnosed failure of this job alone."""
    try:
        return run_job(job)
    except (Exception, RecursionError) as e:  # one broken effect must not cost the build
        return failed_results(job, f"internal error while building {job.effect}: {type(e).__name__}: {e}")


def split_jobs(units: list, n: int) -> list:
    """The forms to run as Jobs: one per effect file, cut into pieces where a pool of `n` would otherwise
    idle (about 2n jobs in all, a file's forms kept together as far as that allows: a worker then loads
    a file's first form and can answer the others from it). Biggest first."""
    by_job: dict = {}
    for u in units:
        by_job.setdefault(id(u.job), (u.job, []))[1].append(u)
    total = len(units)
    want = 2 * n if n > 1 else 1
    out = []
    for job, us in by_job.values():
        pieces = min(len(us), max(1, -(-len(us) * want // total))) if n > 1 else 1
        size = -(-len(us) // pieces)
        for k in range(0, len(us), size):
            part = us[k:k + size]
            out.append((replace(job, forms=[u.form for u in part]), part))
    out.sort(key=lambda jp: -len(jp[0].source) * len(jp[1]))
    return out


def _run_all(todo: list, opts: Options) -> dict:
    """Run the forms the cache does not have on the executor, storing each form's result on its unit; the
    executor's counts for the report."""
    from . import dispatch
    n = opts.jobs or os.cpu_count() or 1
    if not todo:
        return {"executor": _executor_name(opts.executor), "slots": 0, "sent": 0, "retried": 0, "failed": 0}
    remote = not isinstance(opts.executor, str) or opts.executor != "local"
    if remote:
        be = dispatch.backend(opts.executor, n, len(todo))
        pieces = split_jobs(todo, be.slots())
    else:
        pieces = split_jobs(todo, n)
        be = dispatch.backend("local", n, len(pieces))

    def store(i, results):
        for u, r in zip(pieces[i][1], results):
            u.result = r

    def fail(i, why):
        job = pieces[i][0]
        # an exception is fxtool's bug (E0999, exit 2 as every internal error); a lost worker or a timeout is the
        # build's failure (E0911, exit 1)
        code = E_INTERNAL if any(w.startswith("raised ") for w in why) else E_JOB_FAILED
        store(i, failed_results(job, f"the job building {job.effect} failed twice ({'; then '.join(why)}): "
                                     "not built", code))
    return dispatch.run(pieces, be, opts.job_timeout, opts.progress, store, fail)


def _executor_name(executor) -> str:
    return executor if isinstance(executor, str) else type(executor).__name__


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
                              rec["ops_before"], rec["ops_after"], [diag_in(d) for d in rec["diagnostics"]],
                              rec.get("influence")))
    return JobResult(entry["inputs"], passes, [diag_in(d) for d in entry["diagnostics"]], entry["skipped"], {},
                     loaded=entry["loaded"], names=entry.get("names"),
                     fingerprints=entry.get("fingerprints"))


def _entry_of(r: JobResult) -> dict:
    return {"inputs": r.inputs, "passes": [p.record() for p in r.passes],
            "diagnostics": [d.to_dict() for d in r.diagnostics], "skipped": r.skipped, "loaded": r.loaded,
            "names": r.names, "fingerprints": r.fingerprints}


def _still_valid(entry: dict):
    """(hashes, changed): the current input hashes of a level-a entry and whether any differs from the recorded
    ones, in one pass that reads each input once; None when an input changed that is not an include whose
    change reaches none of its passes (the same scene.influence.fingerprint for the names they depend on)."""
    from ..front.includefs import read_text
    fps, names = entry.get("fingerprints") or {}, entry.get("names")
    names = set(names) if names is not None else None
    fresh, changed = {}, False
    for p, h in entry["inputs"].items():
        text = None
        if h[:1] == "t":
            try:
                text = read_text(p)
            except OSError:
                return None
            cur = C.text_hash(text)
        else:
            cur = C.file_hash(p, h[:1])
        if cur != h:
            if text is None or p not in fps or names is None:
                return None
            from .influence import FileText, fingerprint
            if fingerprint(FileText(text), names) != fps[p]:
                return None
            changed = True
        fresh[p] = cur
    return fresh, changed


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
    units, diags = make_units(plan, opts.verify)
    # ---- cache lookups, then forms answered by a cached form of the same effect (scene.influence)
    t0 = time.perf_counter()
    for u in units:
        entry = cache.get("a", u.form.key)
        if entry is None:
            continue
        valid = _still_valid(entry)
        if valid is None:
            continue
        r = _replay(cache, entry)
        if r is not None:
            u.result, u.from_cache = r, True
            if valid[1]:
                r.inputs, u.revalidated = valid[0], True
    known: dict = {}
    for u in units:
        if u.from_cache:
            known.setdefault(id(u.job), []).append((u.form, u.result))
    for u in units:
        if u.result is None and id(u.job) in known:
            u.result = infer(u.form, known[id(u.job)])
    seconds["cache"] = time.perf_counter() - t0
    todo = [u for u in units if u.result is None]
    # ---- run what the cache does not have
    t0 = time.perf_counter()
    jobs = _run_all(todo, opts) if not opts.dry_run else None
    seconds["build"] = time.perf_counter() - t0
    # ---- outputs
    t0 = time.perf_counter()
    outcome = _assemble(plan, units, cache, opts, diags)
    seconds["write"] = time.perf_counter() - t0
    if not opts.dry_run:
        for u in units:
            if (not u.from_cache or u.revalidated) and u.result is not None and u.result.cacheable:
                cache.put("a", u.form.key, _entry_of(u.result))
    seconds["total"] = time.perf_counter() - t_start
    outcome.report["seconds"] = {k: round(v, 4) for k, v in seconds.items()}
    ran = [u for u in todo if u.result is not None]
    outcome.report["cache"] = {"folder": os.path.relpath(opts.cache_dir, m.root).replace(os.sep, "/"),
                               "corrupt_entries": cache.corrupt, "jobs_from_cache": sum(u.from_cache for u in units),
                               "jobs_run": len(ran)}
    # forms: define sets built; from_cache: replayed (edits_not_reaching: of those, with an edited include
    # whose change reaches none of their passes); parsed: loaded by the front end in this run; answered: taken
    # from a form that agrees on every name their passes depend on, without a parse
    outcome.report["work"] = {"forms": len(units), "from_cache": sum(u.from_cache for u in units),
                              "edits_not_reaching": sum(u.revalidated for u in units),
                              "parsed": sum(1 for u in units if not u.from_cache and u.result is not None
                                            and u.result.parsed),
                              "answered": sum(1 for u in units if not u.from_cache and u.result is not None
                                              and not u.result.parsed)}
    # where the misses ran: executor, slots, jobs sent (retries included), retried, failed after a retry
    outcome.report["jobs"] = jobs or {"executor": _executor_name(opts.executor), "slots": 0, "sent": 0,
                                      "retried": 0, "failed": 0}
    outcome.complete = all(u.result is not None and u.result.cacheable for u in units) and \
        not any(s.missing for s in plan.scans.values())
    return outcome


def _assemble(plan: Plan, units, cache: C.Cache, opts: Options, diags) -> Outcome:
    m = plan.manifest
    outputs, log, inputs, hashes = [], [], {m.path}, {}
    skipped = list(plan.skipped)
    counts = {"requested": plan.counts["excluded"] + plan.counts["merged"], "excluded": plan.counts["excluded"],
              "merged": plan.counts["merged"], "unique": 0, "emitted": 0, "cache_hits": 0, "failed": 0}
    by_content: dict = {}
    written = 0
    for u in units:
        job, form, r = u.job, u.form, u.result
        inputs.add(job.filename)
        if r is None:  # dry run, not in the cache
            for task in form.tasks:
                for t, p in task.scanned:
                    for target in task.targets:
                        rec = _record(m, job, task, t, p, target, None)
                        outputs.append(rec)
                        counts["requested"] += 1
                        log.append(("would build", rec))
            continue
        inputs.update(r.inputs)
        hashes.update(r.inputs)
        diags.extend(r.diagnostics)
        for s in r.skipped:
            if s not in skipped:
                skipped.append(s)
        if not r.loaded:
            n = sum(len(t.scanned) for t in form.tasks) * len(m.targets) or 1
            counts["requested"] += n
            counts["failed"] += n
            rec = {"effect": job.effect, "defines": form.tasks[0].shown, "failed": True,
                   "diagnostics": [d.code for d in r.diagnostics]}
            log.append(("failed", rec))
            continue
        for po in r.passes:
            task = form.tasks[po.task]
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
            if u.from_cache:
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
    return Outcome(report, sorted(inputs), status, diags, log, hashes)


def _record(m, job: Job, task: Task, technique, pass_, target, po) -> dict:
    key = C.key("output", job.effect, task.folder, technique, pass_, target)[:16]
    return {"effect": job.effect, "defines": task.shown, "uniforms": task.uniforms,
            "variant": task.folder.rsplit("/", 1)[-1],
            "technique": technique, "pass": pass_, "target": target, "files": [], "key": key, "same_as": None,
            "cached": False, "ops_before": po.ops_before if po else None, "ops_after": po.ops_after if po else None,
            "content": po.content if po else None}


def _report_diag(m, d: Diagnostic) -> dict:
    out = d.to_dict()
    if os.path.isabs(out["file"]):
        out["file"] = m.rel(out["file"])
    return out


def stale_outputs(m, previous: dict, outcome: Outcome) -> list:
    """Files the previous report listed that this build no longer produces, as absolute paths: only files
    inside OUT, never one an output of this build lists, and never the old files of a pass or effect that
    failed this time (it is still wanted; its old output is all there is)."""
    if not isinstance(previous, dict) or previous.get("schema") != SCHEMA:
        return []
    outputs = outcome.report["outputs"]
    now = {f for o in outputs for f in o.get("files", ())}
    failed_passes = {(o["effect"], o.get("variant"), o.get("technique"), o.get("pass"), o.get("target"))
                     for o in outputs if o.get("failed")}
    failed_effects = {rec["effect"] for word, rec in outcome.log if word == "failed" and "technique" not in rec}
    out_root = os.path.realpath(m.out)
    stale = []
    for o in previous.get("outputs", ()):
        if not isinstance(o, dict):
            continue
        ident = (o.get("effect"), o.get("variant"), o.get("technique"), o.get("pass"), o.get("target"))
        if ident in failed_passes or o.get("effect") in failed_effects:
            continue
        for f in o.get("files") or ():
            if not isinstance(f, str) or f in now:
                continue
            p = os.path.realpath(os.path.join(m.root, f))
            if p.startswith(out_root + os.sep) and os.path.isfile(p) and p not in stale:
                stale.append(p)
    return sorted(stale)


def remove_outputs(m, paths: list) -> list:
    """Delete `paths` and the folders under OUT they leave empty; the paths removed, relative to the manifest."""
    out_root = os.path.realpath(m.out)
    removed = []
    for p in paths:
        try:
            os.unlink(p)
        except OSError:
            continue
        removed.append(m.rel(p))
        d = os.path.dirname(p)
        while d.startswith(out_root + os.sep):
            try:
                os.rmdir(d)  # only when empty
            except OSError:
                break
            d = os.path.dirname(d)
    return removed
