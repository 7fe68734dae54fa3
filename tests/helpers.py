"""Paths and small helpers shared by the test modules (import as `from helpers import ...`)."""
import contextlib
import dataclasses
import difflib
import importlib.util
import os
import re
import signal
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SAMPLES = REPO / "samples"
SRC = REPO / "src"
CORPORA = REPO / "tests" / "corpus"
CORPUS = CORPORA / "dxsdk9" / "Direct3D"  # the DX9 SDK's effects (most tests mean this corpus)
# Each corpus by name: the folder its effects are under (file labels are "NAME/path below it").
CORPUS_ROOTS = {"dxsdk9": CORPUS, "nvidia": CORPORA / "nvidia", "monogame": CORPORA / "monogame"}
BROKEN_SAMPLES = {"part3_verbatim_broken.fx"}
# Snapshots (lint fixtures' .snap, the golden outputs of the backends) are rewritten instead of compared when set.
UPDATE_SNAPSHOTS = os.environ.get("FXTOOL_UPDATE_SNAPSHOTS") == "1"


def load_tool(name: str):
    """tools/NAME.py as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location(f"{name}_tool", REPO / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def all_samples():
    """Every sample effect that must load (the deliberately broken one excluded)."""
    return sorted(p for p in SAMPLES.rglob("*.fx") if p.name not in BROKEN_SAMPLES)


# Macros the SDK's host applications pass to D3DX for three corpus effects (tests/corpus/README.md); skin.vsh
# is the include of MultiAnimation.fx that reads its macro.
CORPUS_DEFINES = {"IrradianceVolume/PRT.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "PRTDemo/prt.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "MultiAnimation/MultiAnimation.fx": {"MATRIX_PALETTE_SIZE_DEFAULT": "35"},
                  "MultiAnimation/skin.vsh": {"MATRIX_PALETTE_SIZE_DEFAULT": "35"}}


# MonoGame's effect compiler builds every file for OpenGL with these (tests/corpus/README.md).
MONOGAME_DEFINES = {"MGFX": "1", "GLSL": "1", "OPENGL": "1"}
MONOGAME_EXTRA = {"Tests/Assets/Effects/DefinesTest.fx": {"MACRO_DEFINE_TEST": "3"}}


def corpus_label(path) -> str:
    """A file of any corpus as "NAME/path below the corpus's root" (dxsdk9/ConfigSystem/main.fx)."""
    p = Path(path).resolve()
    for name, root in CORPUS_ROOTS.items():
        if p.is_relative_to(root):
            return f"{name}/{p.relative_to(root).as_posix()}"
    raise ValueError(f"{path} is in no corpus")


def corpus_path(label: str) -> Path:
    """The file a corpus_label names."""
    name, _, rel = label.partition("/")
    return CORPUS_ROOTS[name] / rel


def corpus_defines(path) -> dict:
    """The host macros one corpus file needs ({} for most): an absolute path in any corpus, or a path relative to
    CORPUS (the SDK's)."""
    p = Path(path)
    if not p.is_absolute():
        return dict(CORPUS_DEFINES.get(p.as_posix(), {}))
    name, _, rel = corpus_label(p).partition("/")
    if name == "monogame":
        return {**MONOGAME_DEFINES, **MONOGAME_EXTRA.get(rel, {})}
    return dict(CORPUS_DEFINES.get(rel, {})) if name == "dxsdk9" else {}


def corpus_effects(name: str = "dxsdk9"):
    """Every effect (.fx) of one corpus as (path, defines), in path order (default: the DX9 SDK's)."""
    return [(p, corpus_defines(p)) for p in sorted(CORPUS_ROOTS[name].rglob("*.fx"))]


def all_corpus_effects():
    """Every effect of the three corpora as (path, defines): the SDK's, NVIDIA's, MonoGame's."""
    return [e for name in CORPUS_ROOTS for e in corpus_effects(name)]


def pass_effect_text(globals_: str, params: str, args: str, body: str) -> str:
    """A one-pass effect: `globals_`, a pass-through vertex shader and `float4 ps_main(params) : COLOR { body }`
    compiled with `args`, as technique t, pass p."""
    return (globals_ + "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
            f"float4 ps_main({params}) : COLOR {{ {body} }}\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            f"PixelShader = compile ps_3_0 ps_main({args}); }} }}\n")


def assert_snapshot(path: Path, text: str, test: str) -> None:
    """Compare `text` with the checked-in snapshot `path`: a unified diff on failure, rewritten when
    FXTOOL_UPDATE_SNAPSHOTS=1. `test` is the test file to name in the regeneration command."""
    name = os.path.relpath(path, REPO)
    if UPDATE_SNAPSHOTS:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return
    again = (f"If the change is intended, regenerate and review the diff:\n"
             f"    FXTOOL_UPDATE_SNAPSHOTS=1 python3 -m pytest -q {test} && git diff -- {os.path.dirname(name)}")
    if not path.is_file():
        pytest.fail(f"{name} is missing.\n{again}", pytrace=False)
    old = path.read_text()
    if old != text:
        diff = "".join(difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                            f"{name} (checked in)", f"{name} (emitted now)"))
        if len(diff) > 20000:
            diff = diff[:20000] + "\n... (diff cut at 20000 characters)\n"
        pytest.fail(f"{name} differs from what is emitted now:\n{diff}\n{again}", pytrace=False)


def corpus_plain():
    """Every plain vertex/pixel shader file of the corpus."""
    return sorted(p for p in CORPUS.rglob("*") if p.suffix.lower() in (".vsh", ".psh"))


# --------------------------------------------------------------------------- every command on a corpus effect
# (tests/corpus/test_every_command.py samples these, tools/corpus_report.py runs them all)
GLSL_TARGETS = ("110", "120", "330", "100es", "300es")
LINKED_TARGETS = ("330", "300es", "100es")  # what the suite's EGL context (a core 3.3 context) links
COMMANDS = ("lint", "reflect", *(f"glsl {t}" for t in GLSL_TARGETS), "numpy", "render", "render gl", "stress",
            "scene")


class CommandCrashed(AssertionError):
    """A Python exception other than the tool's own FxError escaped a command, or it reported E0999."""


class GlslRejected(AssertionError):
    """GLSL that `fxtool glsl` wrote (exit 0 for that pass) does not validate in glslangValidator or link in Mesa."""


class CommandHung(AssertionError):
    """A command ran past COMMAND_SECONDS."""


_DIAGNOSTIC = re.compile(r"\b[A-Z]{1,2}\d{3,4}\b")  # E0102, G0107, N001, ...
COMMAND_SECONDS = 20.0  # one command on one effect takes a few seconds on CI; past this it counts as hung
SCENE_SECONDS = 300.0  # a scene build of a whole corpus


class _OutOfTime(BaseException):
    """time_limit's timer ran out (a BaseException: no `except Exception` of the tool stops it)."""


@contextlib.contextmanager
def time_limit(seconds: float = COMMAND_SECONDS):
    """Raise _OutOfTime in the block after `seconds` (SIGALRM: the main thread only)."""
    def out_of_time(signum, frame):
        raise _OutOfTime()
    previous = signal.signal(signal.SIGALRM, out_of_time)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def run_cli(argv: list, seconds: float = COMMAND_SECONDS) -> tuple:
    """`fxtool ARGV` in this process: (exit status, stdout + stderr, the traceback or ''); the status is None
    after an exception, "hung" past `seconds`."""
    import io
    import traceback

    from fxtool.cli import main
    out = io.StringIO()
    try:
        with time_limit(seconds), contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            status = main(argv)
    except SystemExit as e:  # argparse's usage errors
        status = e.code if isinstance(e.code, int) else 2
    except _OutOfTime:
        return "hung", out.getvalue(), traceback.format_exc()
    except Exception:  # noqa: BLE001 - what this looks for
        return None, out.getvalue(), traceback.format_exc()
    return status, out.getvalue(), ""


def define_flags(defines: dict) -> list:
    return [f"-D{k}={v}" for k, v in defines.items()]


def _problem(kind, command: str, message: str) -> tuple:
    return kind, f"{command}: {message.strip()}"


def cli_problems(command: str, argv: list, seconds: float = COMMAND_SECONDS, internal: bool = True) -> list:
    """Run one command line: [(CommandCrashed, why)] when it raised, reported E0999 (unless not `internal`), or
    exited other than 0, 1 or 2 or non-zero without a diagnostic; [(CommandHung, why)] past `seconds`; else []."""
    status, text, crashed = run_cli(argv, seconds)
    if internal and not crashed and "E0999" in text:  # an internal error the tool caught (a lint rule, a scene job)
        return [_problem(CommandCrashed, command, f"`fxtool {' '.join(argv)}` reported:\n"
                         + "\n".join(line for line in text.splitlines() if "E0999" in line)[:3000])]
    if status == "hung":
        return [_problem(CommandHung, command, f"`fxtool {' '.join(argv)}` ran past {seconds:.0f} s, "
                                               f"in:\n{crashed[-1500:]}")]
    if crashed:
        return [_problem(CommandCrashed, command, f"`fxtool {' '.join(argv)}` raised:\n{crashed[-3000:]}")]
    if status not in (0, 1, 2):
        return [_problem(CommandCrashed, command, f"`fxtool {' '.join(argv)}` exited {status}:\n{text[-2000:]}")]
    if status and not _DIAGNOSTIC.search(text):  # a failure says why, with a code
        return [_problem(CommandCrashed, command, f"`fxtool {' '.join(argv)}` exited {status} without a "
                                                  f"diagnostic:\n{text[-2000:]}")]
    return []


def link_errors(ctx, vertex: str, fragment: str) -> str:
    """'' when the pair links in Mesa (`ctx`, a moderngl context) and the vertex shader writes gl_Position, else
    why not."""
    if "gl_Position =" not in vertex:
        return "the vertex shader does not write gl_Position"
    try:
        ctx.program(vertex_shader=vertex, fragment_shader=fragment).release()
    except Exception as e:  # noqa: BLE001 - moderngl raises its own Error with the driver's log
        return f"Mesa: {' '.join(str(e).split())[:300]}"
    return ""


def glsl_problems(path, defines: dict, target: str, workdir: Path, ctx=None) -> list:
    """`fxtool glsl --target TARGET -o DIR`, then every program written validated by glslangValidator (one run)
    and, on LINKED_TARGETS with `ctx` (a moderngl context), linked with gl_Position written."""
    import shutil
    import subprocess
    out = workdir / f"glsl-{target}"
    shutil.rmtree(out, ignore_errors=True)
    argv = ["glsl", str(path), "--target", target, "-o", str(out), *define_flags(defines)]
    problems = cli_problems(f"glsl {target}", argv)
    stages = sorted(out.glob("*.vert")) + sorted(out.glob("*.frag")) if out.is_dir() else []
    if problems or not stages:
        return problems
    r = subprocess.run(["glslangValidator", *map(str, stages)], capture_output=True, text=True)
    if r.returncode != 0:
        bad = [line for line in r.stdout.splitlines() if line.startswith("ERROR")]
        problems.append(_problem(GlslRejected, f"glsl {target}", "glslangValidator: " + "\n".join(bad[:6])))
    if ctx is None or target not in LINKED_TARGETS:
        return problems
    for vert in sorted(out.glob("*.vert")):
        frag = vert.with_suffix(".frag")
        why = link_errors(ctx, vert.read_text(), frag.read_text()) if frag.is_file() else ""
        if why:
            problems.append(_problem(GlslRejected, f"glsl {target}", f"{vert.stem}: {why}"))
    return problems


def convention_batch(effect, shader, binding, stage):
    """A random batch for `shader` (an entry compiled on its own, `effect.compile_numpy`) in the calling convention
    of docs/numpy.md, everything by name: inputs by parameter/field path, the globals `binding` reads by name, the
    entry's uniform parameters by their own names (the pass's constant compile arguments, random values for the
    others) and each texture by the sampler parameter it is bound to, else by sampler name."""
    from fxtool.proc.constfold import const_value
    from fxtool.proc.interface import interface
    from fxtool.run.batch import random_batch
    from fxtool.run.batch import _value as random_value
    import numpy as np
    fn = binding.function
    b = random_batch(effect, fn, stage, 4, binding)
    ambiguous = shader.namespace.get("AMBIGUOUS_INPUTS", {})
    face = interface(fn, stage, binding.args)
    for slot in face.inputs:
        # a matrix or array input is fed as its D3D9 registers, SEMn, SEMn+1, ... (random_batch): by semantic
        if getattr(slot.type, "is_matrix", False) or not hasattr(slot.type, "is_matrix"):
            continue
        if slot.semantic in b.inputs and slot.path not in ambiguous and slot.path not in b.inputs:
            b.inputs[slot.path] = b.inputs.pop(slot.semantic)
            if slot.semantic in b.optional:
                b.optional.add(slot.path)
    rng = np.random.default_rng(1)
    for p, arg in face.uniforms:
        if arg is None:
            continue
        var = getattr(arg, "var", None)
        if var is not None and var.name in b.textures:  # a sampler parameter: its texture by its own name
            b.textures[p.name] = b.textures.pop(var.name)
            continue
        value = const_value(arg)
        b.uniforms[p.name] = value if value is not None else random_value(p.type, rng)
    return b


def numpy_problems(path, defines: dict, effect, first_cli_only: bool = False) -> list:
    """Every entry compiled on its own by the NumPy backend (`effect.compile_numpy`, once per entry and stage)
    and run, for each pass that binds it, on a random batch given by name (convention_batch), and
    `fxtool numpy --entry` once per entry name (`first_cli_only`: for the first one only)."""
    import traceback

    import numpy as np

    from fxtool.diagnostics import FxError
    from fxtool.run.batch import check_run, pass_entries
    problems, names = [], {}
    for binding, stage in pass_entries(effect):
        fn = binding.function
        names.setdefault(fn.name, stage)
        try:
            with time_limit():
                shader = effect.compile_numpy(fn.name, stage=stage)
                with np.errstate(all="ignore"):
                    bad = check_run(shader, convention_batch(effect, shader, binding, stage))
        except FxError:
            continue
        except _OutOfTime:
            problems.append(_problem(CommandHung, "numpy", f"{fn.name} ({stage}) ran past {COMMAND_SECONDS:.0f} s"))
            continue
        except Exception:  # noqa: BLE001
            tb = traceback.format_exc()[-3000:]
            problems.append(_problem(CommandCrashed, "numpy", f"{fn.name} ({stage}):\n{tb}"))
            continue
        if bad:
            problems.append(_problem(CommandCrashed, "numpy", f"{fn.name} ({stage}) run: {bad[0]}"))
    for name, stage in list(names.items())[:1 if first_cli_only else None]:
        problems += cli_problems("numpy", ["numpy", str(path), "--entry", name, "--stage", stage,
                                           *define_flags(defines)])
    return problems


def render_problems(path, defines: dict, passes: list, workdir: Path, backend: str = "numpy") -> list:
    """`fxtool render` of each (technique, pass index) in `passes` at 16x16, or with the defaults when `passes`
    is None (an effect that does not load)."""
    command = "render" if backend == "numpy" else "render gl"
    base = ["render", str(path), "--size", "16x16", "--backend", backend, "-o", str(workdir / "render.npy"),
            *define_flags(defines)]
    if passes is None:
        return cli_problems(command, base)
    return [p for tech, i in passes for p in cli_problems(command, base + ["--technique", tech, "--pass", str(i)])]


def stress_entry(effect):
    """The entry `stress` drives in an effect: the first pass entry that takes a uniform parameter or reads a
    texture, else the first pixel shader, else the first pass entry; None when no pass has a shader."""
    from fxtool.ir.types import SamplerType
    from fxtool.proc.reach import reach
    from fxtool.run.batch import pass_entries
    entries = pass_entries(effect)
    for binding, stage in entries:
        fn = binding.function
        if any("uniform" in p.storage for p in fn.params) or any(
                isinstance(g.type, SamplerType) for g in reach(effect, [fn], binding.args).globals):
            return fn.name
    pixel = [b.function.name for b, stage in entries if stage == "pixel"]
    return pixel[0] if pixel else entries[0][0].function.name if entries else None


def stress_problems(path, defines: dict, entry: str, workdir: Path) -> list:
    return cli_problems("stress", ["stress", str(path), "--entry", entry, "--budget", "64", "--seed", "1",
                                   "--report", str(workdir / "stress.json"), *define_flags(defines)])


def scene_build(name: str, workdir: Path, jobs: int = 2) -> tuple:
    """`fxtool scene build --verify` for GLSL 330 and NumPy of a manifest listing every effect of corpus `name`
    with its defines (over a copy of the corpus: a manifest builds what lies below its folder): (problems of
    the whole build, {corpus_label: problems}) from what escaped and the report's E0999s."""
    import json
    import shutil
    root = workdir / name
    shutil.rmtree(root, ignore_errors=True)
    shutil.copytree(CORPUS_ROOTS[name], root)
    lines = ['[scene]\ntargets = ["330", "numpy"]\nout = "build"\n']
    for path, defines in corpus_effects(name):
        lines.append(f"[[effect]]\npath = {json.dumps(path.relative_to(CORPUS_ROOTS[name]).as_posix())}\n")
        if defines:
            lines.append("defines = { " + ", ".join(f'{k} = "{v}"' for k, v in defines.items()) + " }\n")
    (root / "scene.toml").write_text("".join(lines))
    whole = cli_problems("scene", ["scene", "build", str(root / "scene.toml"), "-j", str(jobs), "--verify",
                                   "--cache", str(workdir / f"{name}-cache")], SCENE_SECONDS, internal=False)
    report = root / "build" / "scene-report.json"
    if not whole and not report.is_file():
        whole = [_problem(CommandCrashed, "scene", f"no report: {report}")]
    per_file: dict = {}
    for d in json.loads(report.read_text())["diagnostics"] if report.is_file() else []:
        if d.get("code") == "E0999":
            label = corpus_label(CORPUS_ROOTS[name] / (root / d["file"]).relative_to(root))
            per_file.setdefault(label, []).append(_problem(CommandCrashed, "scene", d["message"]))
    return whole, per_file


def load_corpus_effect(path, defines: dict):
    """The effect, or the FxError it gives, or the traceback text of anything else it raises."""
    import traceback

    import fxtool
    try:
        return fxtool.load(str(path), defines=defines)
    except fxtool.FxError as e:
        return e
    except Exception:  # noqa: BLE001
        return traceback.format_exc()


def effect_passes(effect) -> list:
    """(technique name, pass index) of every pass: what `render --technique T --pass I` takes."""
    return [(t.name, i) for t in effect.techniques for i in range(len(t.passes))]


def command_problems(command: str, path, defines: dict, effect, workdir: Path, ctx=None, passes=None,
                     sample: bool = False) -> list:
    """[(CommandCrashed, CommandHung or GlslRejected, why)] of one command of COMMANDS but "scene" on one corpus
    effect (`effect`: load_corpus_effect's answer). `passes` (render, render gl): the (technique, pass index) to
    draw, default all; `sample`: `fxtool numpy` on the first entry only."""
    loaded = not isinstance(effect, (str, Exception))
    if command == "lint":
        return cli_problems(command, ["lint", str(path), "-j", "1", "--output-format", "concise",
                                      *define_flags(defines)])
    if command == "reflect":
        return cli_problems(command, ["reflect", str(path), "--output-format", "json", *define_flags(defines)])
    if command.startswith("glsl "):
        return glsl_problems(path, defines, command.split()[1], workdir, ctx)
    if command == "numpy":
        if not loaded:  # the command still has to diagnose it
            return cli_problems(command, ["numpy", str(path), "--entry", "main", *define_flags(defines)])
        return numpy_problems(path, defines, effect, sample)
    if command in ("render", "render gl"):
        chosen = (effect_passes(effect) if passes is None else passes) if loaded else None
        return render_problems(path, defines, chosen, workdir, "gl" if command == "render gl" else "numpy")
    if command == "stress":
        entry = stress_entry(effect) if loaded else "main"
        return stress_problems(path, defines, entry, workdir) if entry else []
    raise ValueError(f"unknown command {command!r}")


def main_in_process(*argv, cwd=None) -> tuple:
    """(exit code, stdout, stderr) of `fxtool ARGV` run in this process by cli.main (argparse's usage errors
    included), in `cwd` when given."""
    import io
    from contextlib import redirect_stderr, redirect_stdout

    from fxtool.cli import main
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    try:
        if cwd:
            os.chdir(cwd)
        with redirect_stdout(out), redirect_stderr(err):
            try:
                rc = main([str(a) for a in argv])
            except SystemExit as e:  # argparse usage errors
                rc = e.code
    finally:
        os.chdir(old)
    return rc, out.getvalue(), err.getvalue()


def model_as_data(root):
    """A model as plain data, every field of every node (shared nodes as references to their first dump; values
    such as types and spans by value), spans included; the preprocessor's result (`source`) left out."""
    from fxtool.front import lalr
    seen: dict = {}

    def d(x):
        if x is None or type(x) in (int, float, bool, str, complex):
            return x
        assert not isinstance(x, (lalr.Tree, lalr.Token, lalr.Meta)), "the model holds a parse tree"
        if isinstance(x, (list, tuple)):
            return (type(x).__name__, tuple(d(v) for v in x))
        if isinstance(x, (set, frozenset)):
            return ("set", tuple(sorted(map(repr, x))))
        if isinstance(x, dict):
            return ("dict", tuple((d(k), d(v)) for k, v in x.items()))
        frozen = dataclasses.is_dataclass(x) and x.__dataclass_params__.frozen
        if not frozen:  # a value (type, span) may be shared or copied; a node's identity is part of the model
            if id(x) in seen:
                return ("ref", seen[id(x)])
            seen[id(x)] = len(seen)
        fields = dict(getattr(x, "__dict__", {}))
        for cls in type(x).__mro__:
            for s in getattr(cls, "__slots__", ()):
                if hasattr(x, s):
                    fields[s] = getattr(x, s)
        fields.pop("source", None)
        return (type(x).__name__, tuple((k, d(v)) for k, v in sorted(fields.items())))
    return d(root)
