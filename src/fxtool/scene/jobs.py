"""Job units of a scene build: self-contained, picklable (inputs by content, outputs as bytes), run anywhere.

A job is one effect file under one set of defines: it is preprocessed and parsed once, by one worker, then
every variant that shares that preprocessed form (different fixed uniforms, different pass selections) is
specialised and emitted from the same model. Jobs are queued by effect file. The job carries the effect's bytes; its includes are read from the include
folders named in the job (the front end reads them itself), and the files read come back with their hashes.

Canonical form of a specialised pass (merging, cache level b): the deterministic text the backend emits for
it, with the target. It is correct by construction (two passes merge exactly when their outputs are
identical, whatever the backend reads from the model, names and file names in comments included) and it
costs one emission, which a build of that pass needs anyway; a dump of the model would cost a walk of the
same size and would have to follow every field the backends read as they change.
"""
from __future__ import annotations

import fnmatch
import json
import os
import time

from ..diagnostics import Diagnostic, FxError, Span
from ..record import field, record
from . import cache as C


@record
class Task:
    """One variant of the job's preprocessed form: its output folder, fixed uniforms and pass selection."""
    folder: str  # output folder relative to OUT: <effect without extension>/<variant>
    shown: dict  # the defines that name the variant
    uniforms: dict
    uniform_spans: dict  # name -> Span (the manifest line)
    selections: list  # [(technique globs, pass globs)]
    targets: tuple
    target_in_name: bool  # several GLSL targets: <technique>.<pass>.<target>.vert
    scanned: list = field(default_factory=list)  # [(technique, pass)] the planner's text scan selects


@record
class Job:
    effect: str  # relative to the manifest
    filename: str  # absolute: diagnostics, and the folder includes are searched from first
    source: bytes
    defines: dict
    include_dirs: list
    tasks: list
    candidates: list = field(default_factory=list)  # files the text scan can include (cached load failures)
    verify: bool = False
    includes_found: bool = True  # every #include the text scan saw resolved (a load failure may be cached)

    def key(self) -> str:
        """Cache level a: fxtool, every option, the effect's bytes and its defines."""
        return C.key("a", C.tool_fingerprint(), self.filename, C.digest(self.source), self.defines,
                     self.include_dirs, [[t.folder, t.shown, t.uniforms, t.selections, t.targets, t.target_in_name]
                                         for t in self.tasks], self.verify)


@record
class PassOut:
    task: int
    technique: str
    pass_: str
    target: str
    files: dict  # file name relative to the task folder -> bytes
    content: str = ""  # cache level b key
    ops_before: int = 0
    ops_after: int = 0
    diagnostics: list = field(default_factory=list)  # errors: the output failed

    def record(self) -> dict:
        """What cache level a keeps of it (its files live under level b)."""
        return {"task": self.task, "technique": self.technique, "pass": self.pass_, "target": self.target,
                "names": sorted(self.files), "content": self.content, "ops_before": self.ops_before,
                "ops_after": self.ops_after, "diagnostics": [_diag_out(d) for d in self.diagnostics]}


@record
class JobResult:
    inputs: dict  # absolute path -> text hash: every file the front end read
    passes: list  # list[PassOut]
    diagnostics: list  # whole-job problems (the effect did not load) and warnings
    skipped: list
    seconds: dict
    loaded: bool = True
    cacheable: bool = True


def _diag_out(d: Diagnostic) -> dict:
    return d.to_dict()


def diag_in(d: dict) -> Diagnostic:
    return Diagnostic(d["code"], d["message"], Span(d["file"], d["line"], d["column"], d["end_line"],
                                                    d["end_column"]), d.get("severity", "error"))


def content_key(target: str, files: dict) -> str:
    return C.key("b", target, {k: C.digest(v) for k, v in sorted(files.items())})


def selects(selections, technique: str, pass_: str) -> bool:
    return any(any(fnmatch.fnmatchcase(technique, t) for t in ts) and any(fnmatch.fnmatchcase(pass_, p) for p in ps)
               for ts, ps in selections)


def run_job(job: Job) -> JobResult:
    """Load the effect once, then specialise and emit every selected pass of every task."""
    from ..front.pipeline import compile_effect
    from ..source import decode_source
    secs = {"parse": 0.0, "specialise": 0.0, "emit": 0.0, "verify": 0.0}
    t0 = time.perf_counter()
    try:
        text = decode_source(job.source, job.filename)
        effect = compile_effect(text, job.filename, job.defines, job.include_dirs)
    except FxError as e:
        secs["parse"] = time.perf_counter() - t0
        inputs = {job.filename: C.bytes_hash(job.source)}
        for p in job.candidates:
            inputs.setdefault(p, C.file_hash(p))
        # Where an include is missing the inputs are not known: such a failure is never replayed from cache.
        return JobResult(inputs, [], list(e.diagnostics), [], secs, loaded=False, cacheable=job.includes_found)
    secs["parse"] = time.perf_counter() - t0
    files = effect.source.files if effect.source is not None else effect.files
    inputs = {os.path.abspath(p): C.text_hash(t) for p, t in files.items() if not p.startswith("<")}
    inputs[job.filename] = C.bytes_hash(job.source)
    out = JobResult(inputs, [], [], [], secs)
    for ti, task in enumerate(job.tasks):
        _run_task(job, effect, ti, task, out)
    return out


def _run_task(job: Job, effect, ti: int, task: Task, out: JobResult):
    from ..proc.specialize import E_FIXED, fixed_read_by, operation_count, specialize
    secs = out.seconds
    for name, span in task.uniform_spans.items():
        g = effect.global_(name)
        if g is None or not g.is_uniform:
            out.diagnostics.append(Diagnostic(E_FIXED, f"{job.effect} has no uniform '{name}' to fix (ignored)",
                                              span, "warning"))
    t0 = time.perf_counter()
    try:
        spec = specialize(effect, task.uniforms, task.uniform_spans)
        error = None
    except FxError as e:
        spec, error = None, list(e.diagnostics)
    secs["specialise"] += time.perf_counter() - t0
    fixed = {k: v for k, v in task.uniforms.items() if effect.global_(k) is not None}
    numpy_names: dict = {}  # file name -> content: two passes binding one entry differently need two files
    for tech_i, tech in enumerate(effect.techniques):
        for pass_i, p in enumerate(tech.passes):
            if not selects(task.selections, tech.name, p.name):
                out.skipped.append({"what": f"{job.effect}: {tech.name}.{p.name}",
                                    "reason": "not selected by the manifest"})
                continue
            sp = spec.techniques[tech_i].passes[pass_i] if spec is not None else None
            problems = error
            if problems is None and job.verify and spec is not effect:
                from .verify import verify_pass
                t2 = time.perf_counter()
                try:
                    problems = verify_pass(effect, spec, p, sp, fixed, seed=tech_i * 1009 + pass_i) or None
                except FxError as e:
                    problems = list(e.diagnostics)
                secs["verify"] += time.perf_counter() - t2
            ops = None
            if fixed:  # the fixed uniforms this pass reads (the reflection says they are not uploaded)
                pass_fixed = fixed_read_by(effect, p, fixed)
            for target in task.targets:
                po = PassOut(ti, tech.name, p.name, target, {})
                out.passes.append(po)
                if problems:
                    po.diagnostics = problems
                    continue
                t1 = time.perf_counter()
                try:
                    po.files = _emit(spec, tech.name, sp, target, task, pass_fixed if fixed else {}, numpy_names)
                    if ops is None:
                        ops = (operation_count(effect, p), operation_count(spec, sp))
                    po.ops_before, po.ops_after = ops
                except FxError as e:
                    po.diagnostics = list(e.diagnostics)
                    continue
                finally:
                    secs["emit"] += time.perf_counter() - t1
                po.content = content_key(target, po.files)


def _emit(spec, technique: str, p, target: str, task: Task, fixed: dict, numpy_names: dict) -> dict:
    """The files of one pass for one target, names relative to the task folder."""
    if target == "numpy":
        from ..back.numpy import E_ENTRY, generate_source
        files = {}
        for b in (p.vertex_shader, p.pixel_shader):
            if b is None:
                continue
            data = generate_source(spec, b.function, stage=b.stage, binding=b).encode("utf-8")
            name = f"{b.function.name}.py"
            if numpy_names.setdefault(name, data) != data:
                name = f"{b.function.name}.{technique}.{p.name}.py"
            files[name] = data
        if not files:
            from ..diagnostics import error
            raise error(E_ENTRY, f"pass '{p.name}' of technique '{technique}' has no shaders", p.span)
        return files
    from ..back.glsl import emit_pass
    prog = emit_pass(spec, technique, p.name, target)
    refl = prog.reflection
    if fixed:  # what the application no longer uploads, and why
        refl = dict(refl, fixed_uniforms=fixed)
    stem = f"{technique}.{p.name}" + (f".{target}" if task.target_in_name else "")
    return {stem + ".vert": prog.vertex.encode("utf-8"), stem + ".frag": prog.fragment.encode("utf-8"),
            stem + ".json": (json.dumps(refl, indent=2) + "\n").encode("utf-8")}
