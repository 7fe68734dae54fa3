"""Job units of a scene build: self-contained, picklable (inputs by content, outputs as bytes), run anywhere.

A job is one effect file and some of its define sets (forms), with the bytes of the effect and of every file
it can include, read before dispatch: a worker preprocesses from them and never opens a file, so a job can
run in any process or on any machine. Each form is preprocessed and parsed once; every variant that shares it
(different fixed uniforms, different pass selections) is specialised and emitted from the same model. A form
whose passes depend only on names an earlier form gives the same values (scene.influence) is not loaded at
all: its outputs are that form's.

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

from ..diagnostics import Diagnostic, FxError
from dataclasses import dataclass, field
from . import cache as C


@dataclass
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


@dataclass
class Form:
    """One define set of the job's effect, with the variants (tasks) built from it."""
    defines: dict
    tasks: list
    key: str = ""  # cache level a (set by the planner of the build)


@dataclass
class Job:
    """One effect file and some of its define sets: everything a worker needs, by content.

    `files` holds the effect's includes (real path -> bytes, read before dispatch), so a worker preprocesses
    from them (front.includefs.PackedFS) and never opens a file; `aliases` maps a path as the preprocessor
    forms it to the real path where a symlink sits in between; `shown` names each packed file as the build
    reports it (the inputs of a failed load)."""
    effect: str  # relative to the manifest
    filename: str  # absolute: diagnostics, and the folder includes are searched from first
    source: bytes
    include_dirs: list
    forms: list  # list[Form]
    files: dict = field(default_factory=dict)
    aliases: dict = field(default_factory=dict)
    shown: dict = field(default_factory=dict)
    verify: bool = False
    includes_found: bool = True  # every #include the text scan saw resolved (a load failure may be cached)


def form_key(effect_file: str, source: bytes, include_dirs: list, form: Form, verify: bool,
             resolved: list = ()) -> str:
    """Cache level a: fxtool, every option, the effect's bytes and its defines, and the files its includes resolve
    to by the text scan (a new include that shadows one changes where an #include goes, not the old file)."""
    return C.key("a", C.tool_fingerprint(), effect_file, C.digest(source), form.defines, include_dirs,
                 [[t.folder, t.shown, t.uniforms, t.selections, t.targets, t.target_in_name] for t in form.tasks],
                 verify, sorted(resolved))


@dataclass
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
    influence: list = None  # the names whose values can change this pass (scene.influence), sorted

    def record(self) -> dict:
        """What cache level a keeps of it (its files live under level b)."""
        return {"task": self.task, "technique": self.technique, "pass": self.pass_, "target": self.target,
                "names": sorted(self.files), "content": self.content, "ops_before": self.ops_before,
                "ops_after": self.ops_after, "diagnostics": [_diag_out(d) for d in self.diagnostics],
                "influence": self.influence}


@dataclass
class JobResult:
    inputs: dict  # absolute path -> text hash: every file the front end read
    passes: list  # list[PassOut]
    diagnostics: list  # whole-job problems (the effect did not load) and warnings
    skipped: list
    seconds: dict
    loaded: bool = True
    cacheable: bool = True
    parsed: bool = True  # False: taken from another define set that agrees on every name its passes depend on
    names: list = None  # every name the passes depend on (their influence, together), sorted
    fingerprints: dict = None  # include (absolute) -> scene.influence.fingerprint of its text for `names`


def _diag_out(d: Diagnostic) -> dict:
    return d.to_dict()




def content_key(target: str, files: dict) -> str:
    return C.key("b", target, {k: C.digest(v) for k, v in sorted(files.items())})


def selects(selections, technique: str, pass_: str) -> bool:
    return any(any(fnmatch.fnmatchcase(technique, t) for t in ts) and any(fnmatch.fnmatchcase(pass_, p) for p in ps)
               for ts, ps in selections)


def run_job(job: Job) -> list:
    """A JobResult per form: each form is loaded once, unless an earlier one already answers it (infer)."""
    from ..front.includefs import PackedFS
    fs = PackedFS(job.files, job.aliases)
    results: list = []
    for form in job.forms:
        r = infer(form, list(zip(job.forms, results)))
        results.append(r if r is not None else run_form(job, form, fs))
    return results


def _task_sig(t: Task) -> str:
    return C.key(t.uniforms, t.selections, list(t.targets), t.target_in_name)


def infer(form: Form, known: list):
    """The result of `form` taken from a known (form, result) of the same effect and inputs whose every pass
    depends only on names both define sets agree on, or None (the form must be loaded)."""
    from .influence import agrees
    sigs = [_task_sig(t) for t in form.tasks]
    for other, r in known:
        if not r.loaded or not r.passes:
            continue
        index = {}
        for i, t in enumerate(other.tasks):
            index.setdefault(_task_sig(t), i)
        if any(s not in index for s in sigs):
            continue
        ok, memo = True, {}
        for po in r.passes:
            if po.influence is None:
                ok = False
                break
            k = id(po.influence)
            if k not in memo:
                memo[k] = agrees(frozenset(po.influence), other.defines, form.defines)
            if not memo[k]:
                ok = False
                break
        if not ok:
            continue
        by_task: dict = {}
        for po in r.passes:
            by_task.setdefault(po.task, []).append(po)
        passes = []
        for ti, s in enumerate(sigs):
            for po in by_task.get(index[s], ()):
                passes.append(PassOut(ti, po.technique, po.pass_, po.target, po.files, po.content, po.ops_before,
                                      po.ops_after, list(po.diagnostics), po.influence))
        return JobResult(r.inputs, passes, list(r.diagnostics), list(r.skipped), {}, loaded=True,
                         cacheable=r.cacheable, parsed=False, names=r.names, fingerprints=r.fingerprints)
    return None


def run_form(job: Job, form: Form, fs=None) -> JobResult:
    """Load the effect once under the form's defines, then specialise and emit every selected pass of every task."""
    from ..front.includefs import include_text
    from ..front.pipeline import compile_effect
    from ..source import decode_source
    secs = {"parse": 0.0, "specialise": 0.0, "emit": 0.0, "verify": 0.0}
    t0 = time.perf_counter()
    try:
        text = decode_source(job.source, job.filename)
        effect = compile_effect(text, job.filename, form.defines, job.include_dirs, fs=fs)
    except FxError as e:
        secs["parse"] = time.perf_counter() - t0
        inputs = {job.filename: C.bytes_hash(job.source)}
        for real, data in job.files.items():
            inputs.setdefault(job.shown.get(real, real), C.text_hash(include_text(data)))
        # Where an include is missing the inputs are not known: such a failure is never replayed from cache.
        return JobResult(inputs, [], list(e.diagnostics), [], secs, loaded=False, cacheable=job.includes_found)
    secs["parse"] = time.perf_counter() - t0
    files = effect.source.files if effect.source is not None else effect.files
    inputs = {os.path.abspath(p): C.text_hash(t) for p, t in files.items() if not p.startswith("<")}
    inputs[job.filename] = C.bytes_hash(job.source)
    out = JobResult(inputs, [], [], [], secs)
    influence: dict = {}  # id(pass) -> its influence (None: the analysis failed)
    texts: dict = {}  # file -> scene.influence.FileText, shared by the passes' analyses
    for ti, task in enumerate(form.tasks):
        _run_task(job, form, effect, ti, task, out, influence, texts)
    sets = list(influence.values())
    if sets and all(v is not None for v in sets):
        from .influence import fingerprint
        names = set().union(*sets)
        out.names = sorted(names)
        # every file has its FileText in `texts`: each (successful) pass_influence builds them all
        out.fingerprints = {os.path.abspath(p): fingerprint(texts[p], names) for p in files
                            if not p.startswith("<") and os.path.abspath(p) != job.filename}
    return out


def _influence(effect, form: Form, tech, p, memo: dict, texts: dict) -> list:
    """The pass's influence (computed once per form and pass, in `memo` by id(pass)), or None where the analysis
    fails; `texts` caches the FileText of each file."""
    k = id(p)
    if k not in memo:
        from .influence import pass_influence
        try:
            memo[k] = sorted(pass_influence(effect, tech, p, form.defines, texts))
        except Exception:  # pragma: no cover - the analysis is an optimisation: without it the form is parsed
            memo[k] = None
    return memo[k]


def _run_task(job: Job, form: Form, effect, ti: int, task: Task, out: JobResult, influence: dict, texts: dict):
    from ..codes import E_FIXED
    from ..proc.specialize import operation_count, specialize
    secs = out.seconds
    for name, span in task.uniform_spans.items():
        g = effect.global_(name)
        if g is None or not g.is_uniform:
            out.diagnostics.append(Diagnostic(E_FIXED, f"{job.effect} has no uniform '{name}' to fix (ignored)",
                                              span, "warning"))
    from ..proc.select import select_shaders
    select_shaders(effect, task.uniforms)  # a fixed shader-array index builds the element it selects, as --set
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
            names = _influence(effect, form, tech, p, influence, texts)
            for target in task.targets:
                po = PassOut(ti, tech.name, p.name, target, {}, influence=names)
                out.passes.append(po)
                if problems:
                    po.diagnostics = problems
                    continue
                t1 = time.perf_counter()
                try:
                    po.files = _emit(spec, tech.name, sp, target, task, fixed, effect, numpy_names)
                    if ops is None:
                        ops = (operation_count(effect, p), operation_count(spec, sp))
                    po.ops_before, po.ops_after = ops
                except FxError as e:
                    po.diagnostics = list(e.diagnostics)
                    continue
                finally:
                    secs["emit"] += time.perf_counter() - t1
                po.content = content_key(target, po.files)


def _emit(spec, technique: str, p, target: str, task: Task, fixed: dict, effect, numpy_names: dict) -> dict:
    """The files of one pass for one target, names relative to the task folder (`fixed`: the values folded into
    `spec`, the specialised copy of `effect`)."""
    if target == "numpy":
        from ..back.numpy import generate_source
        from ..codes import E_ENTRY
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
    prog = emit_pass(spec, technique, p.name, target, fixed=fixed, unspecialised=effect)
    stem = f"{technique}.{p.name}" + (f".{target}" if task.target_in_name else "")
    return {stem + ".vert": prog.vertex.encode("utf-8"), stem + ".frag": prog.fragment.encode("utf-8"),
            stem + ".json": (json.dumps(prog.reflection, indent=2) + "\n").encode("utf-8")}
