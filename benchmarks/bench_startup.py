"""Cold start: `fxtool reflect`, `glsl` and `lint` of real effects with includes, against glslangValidator.

    python benchmarks/bench_startup.py [--fxtool .venv/bin/fxtool] [--runs 15] [--effect FILE.fx ...] [-D NAME=VALUE]

Each command is what a user runs: the console script of a virtual environment (`--fxtool`, by default this
tree's `.venv/bin/fxtool`), a fresh process with compiled modules cached, in an empty folder holding a copy of the
effect's folder (no configuration file above it). The baseline is glslangValidator compiling the vertex and
fragment shaders fxtool emits for the effect's first pass (one process, both files); `fxtool glsl` emits that
pass. Each round runs every command once, in turn, so a change of the machine's load reaches the baseline and
fxtool alike; the tables give medians of wall time and of CPU time (user + system of the child, from os.wait4),
which a shared machine disturbs less. The load average is printed at the start and the end (quiet: below 1.0).
The budget: every command within 1.2x glslangValidator. Then where the time goes: `-X importtime` (median self
time per module, wall, by who needed it and the largest), and the phases of one cold run (imports, preprocess,
parse, lower, emit) in CPU time inside the process.

Default effect: the DX9 SDK's MultiAnimation.fx (`#include "skin.vsh"`, with the macro its host defines).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DEFAULT_EFFECT = REPO / "tests" / "corpus" / "dxsdk9" / "Direct3D" / "MultiAnimation" / "MultiAnimation.fx"
DEFAULT_DEFINES = ["MATRIX_PALETTE_SIZE_DEFAULT=35"]  # what the SDK sample's host passes (tests/corpus/README.md)
BUDGET = 1.2
QUIET_LOAD = 1.0

# Run in a fresh interpreter: the phases of one cold `glsl` of the first pass, each timed in CPU time (process_time:
# a loaded machine stretches wall time by what other processes take).
PHASES = r"""
import sys, time
t = [time.process_time()]
path, technique, pass_name, defines = sys.argv[1], sys.argv[2], sys.argv[3], dict(d.split("=", 1) for d in sys.argv[4:])
from fxtool.source import read_source
from fxtool.front import lower, parser, preprocess
t.append(time.process_time())
from fxtool.front import pcpp_preprocessor  # noqa: F401  (preprocess imports it on first use)
t.append(time.process_time())
pre = preprocess.preprocess(read_source(path), path, defines, [])
t.append(time.process_time())
tree = parser.parse(pre)
t.append(time.process_time())
effect = lower.lower(tree, pre, path)
t.append(time.process_time())
from fxtool.back.glsl import emit_pass
t.append(time.process_time())
emit_pass(effect, technique, pass_name)
t.append(time.process_time())
print(" ".join(f"{b - a:.6f}" for a, b in zip(t, t[1:])))
"""
PHASE_NAMES = ("import the front end", "import pcpp (fxtool.front.pcpp_preprocessor)", "preprocess",
               "parse (building the parser included)", "lower", "import the GLSL backend", "emit the pass's GLSL")


def child_env() -> dict:
    """A user's shell: no PYTHONPATH, compiled modules cached (PYTHONDONTWRITEBYTECODE unset)."""
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}


def run_once(cmd: list, cwd: Path, env: dict) -> tuple:
    """(wall s, CPU s of the child, exit status, stderr) of one run of `cmd`."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    proc.stderr.close()
    return wall, usage.ru_utime + usage.ru_stime, proc.returncode, err.decode(errors="replace")


def interleaved(jobs: dict, runs: int, cwd: Path, env: dict) -> dict:
    """Median (wall, CPU) seconds per job: a warm-up round (compiled modules, the file cache), then `runs` rounds,
    each running every job once in turn. A job's exit status must be the same in every round."""
    status = {}
    for name, cmd in jobs.items():
        _, _, rc, err = run_once(cmd, cwd, env)
        if rc not in (0, 1):  # lint exits 1 when it reports findings
            raise SystemExit(f"bench_startup: {name} failed (exit {rc}): {' '.join(map(str, cmd))}\n{err}")
        status[name] = rc
    times = {name: [] for name in jobs}
    for _ in range(runs):
        for name, cmd in jobs.items():
            wall, cpu, rc, err = run_once(cmd, cwd, env)
            if rc != status[name]:
                raise SystemExit(f"bench_startup: {name} exited {rc}, {status[name]} before\n{err}")
            times[name].append((wall, cpu))
    return {name: (statistics.median(w for w, _ in t), statistics.median(c for _, c in t))
            for name, t in times.items()}


def load_line(when: str) -> str:
    one = os.getloadavg()[0]
    return f"load average at {when}: {one:.2f} ({'quiet' if one < QUIET_LOAD else 'busy'}; quiet is below " \
           f"{QUIET_LOAD}) on {os.cpu_count()} CPUs"


def first_pass(fxtool: str, effect: str, defines: list, cwd: Path, env: dict) -> tuple:
    """(technique, pass) of the effect's first pass, from `fxtool reflect --output-format json`."""
    out = subprocess.run([fxtool, "reflect", "--output-format", "json", effect, *defines], cwd=cwd, env=env,
                         capture_output=True, text=True, check=True).stdout
    technique = json.loads(out)["techniques"][0]
    return technique["name"], technique["passes"][0]["name"]


def import_times(python: str, cmd: list, cwd: Path, env: dict, runs: int) -> tuple:
    """({module: median self time s}, {module: group}) of `python -X importtime CMD...` over `runs` runs. A module's
    group is who needed it: fxtool's own modules, pcpp (with PLY and the standard modules it imports first), the
    standard modules fxtool imports first, or the interpreter's start-up and the console script (site, re, ...)."""
    per_module: dict = {}
    groups: dict = {}
    for _ in range(runs):
        err = subprocess.run([python, "-X", "importtime", *cmd], cwd=cwd, env=env, capture_output=True,
                             text=True).stderr
        rows = []
        for line in err.splitlines():
            if line.startswith("import time:") and "self [us]" not in line:
                self_us, _cumulative, name = line[len("import time:"):].split("|")
                rows.append((int(self_us) / 1e6, len(name) - len(name.lstrip()), name.strip()))
        ancestors: list = []  # (depth, group) of the modules whose import is under way, outermost first
        for self_s, depth, name in reversed(rows):  # importtime prints a module after what it imported
            while ancestors and ancestors[-1][0] >= depth:
                ancestors.pop()
            inherited = ancestors[-1][1] if ancestors else "interpreter start-up and console script"
            top = name.split(".")[0]
            group = ("fxtool" if top == "fxtool" else "pcpp, PLY and what they import" if top in ("pcpp", "ply")
                     else "standard library for fxtool" if inherited == "fxtool" else inherited)
            ancestors.append((depth, group))
            groups[name] = group
            per_module.setdefault(name, []).append(self_s)
    return {name: statistics.median(t + [0.0] * (runs - len(t))) for name, t in per_module.items()}, groups


def print_imports(label: str, times: dict, groups: dict, top: int = 8) -> None:
    sums: dict = {}
    for name, t in times.items():
        sums[groups[name]] = sums.get(groups[name], 0.0) + t
    print(f"  {label}: {sum(times.values()) * 1e3:.1f} ms importing ("
          + ", ".join(f"{g} {t * 1e3:.1f}" for g, t in sorted(sums.items(), key=lambda kv: -kv[1])) + ")")
    largest = sorted(times.items(), key=lambda kv: -kv[1])[:top]
    print("    largest (self ms): " + ", ".join(f"{name} {t * 1e3:.1f}" for name, t in largest))


def bench_effect(args, effect_path: Path, work: Path, env: dict, glslang: str | None) -> None:
    folder = work / effect_path.parent.name
    shutil.copytree(effect_path.parent, folder)
    effect = str(folder.relative_to(work) / effect_path.name)
    defines = [f"-D{d}" for d in args.define]
    technique, pass_name = first_pass(args.fxtool, effect, defines, work, env)
    print(f"\n{effect_path.relative_to(REPO) if effect_path.is_relative_to(REPO) else effect_path} "
          f"({' '.join(defines) or 'no -D'}); first pass {technique}.{pass_name}")
    out = "glsl_out"
    commands = {
        "fxtool reflect": [args.fxtool, "reflect", effect, *defines],
        "fxtool glsl": [args.fxtool, "glsl", "--technique", technique, "--pass", pass_name, "-o", out, effect,
                        *defines],
        "fxtool lint": [args.fxtool, "lint", "--output-format", "concise", effect, *defines],
    }
    subprocess.run(commands["fxtool glsl"], cwd=work, env=env, check=True, capture_output=True)
    jobs = {"python -c pass (the venv's interpreter)": [args.python, "-c", "pass"]}
    if glslang:
        stem = f"{out}/{technique}.{pass_name}"
        jobs["glslangValidator VS + PS"] = [glslang, f"{stem}.vert", f"{stem}.frag"]
    jobs.update(commands)
    print(load_line("start"))
    medians = interleaved(jobs, args.runs, work, env)
    print(load_line("end"))
    base = medians.get("glslangValidator VS + PS")
    print(f"medians of {args.runs} interleaved rounds     wall ms    CPU ms   ratio to glslangValidator "
          f"(wall, CPU)   budget <= {BUDGET}x")
    for name, (wall, cpu) in medians.items():
        row = f"  {name:40s} {wall * 1e3:7.1f}  {cpu * 1e3:7.1f}"
        if base and name in commands:
            rw, rc = wall / base[0], cpu / base[1]
            verdict = "within" if max(rw, rc) <= BUDGET else "over"
            row += f"   {rw:5.2f}x  {rc:5.2f}x   {verdict}"
        print(row)
    if not base:
        print("  (glslangValidator is not on PATH: no ratios)")
    print(f"where the time goes (medians of {args.breakdown_runs} runs):")
    for name, cmd in commands.items():
        print_imports(name, *import_times(args.python, cmd, work, env, args.breakdown_runs))
    phases = []
    for _ in range(args.breakdown_runs):
        r = subprocess.run([args.python, "-c", PHASES, effect, technique, pass_name, *args.define], cwd=work,
                           env=env, capture_output=True, text=True, check=True)
        phases.append([float(x) for x in r.stdout.split()])
    print("  phases of one cold glsl of the pass, in-process CPU ms: " + ", ".join(
        f"{label} {statistics.median(p[i] for p in phases) * 1e3:.1f}" for i, label in enumerate(PHASE_NAMES)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fxtool", default=str(REPO / ".venv" / "bin" / "fxtool"),
                    help="the console script to run (default: this tree's .venv/bin/fxtool)")
    ap.add_argument("--runs", type=int, default=15, help="interleaved rounds (default 15)")
    ap.add_argument("--breakdown-runs", type=int, default=5, help="runs of each breakdown (default 5)")
    ap.add_argument("--effect", action="append", type=Path, help="an effect to start on (repeatable; default: "
                    "MultiAnimation.fx with its host's macro)")
    ap.add_argument("-D", "--define", action="append", metavar="NAME=VALUE", help="a macro for every command")
    args = ap.parse_args()
    if not os.access(args.fxtool, os.X_OK):
        raise SystemExit(f"bench_startup: no console script at {args.fxtool} (make the venv or pass --fxtool)")
    args.fxtool = os.path.abspath(args.fxtool)
    args.python = str(Path(args.fxtool).parent / "python")
    if args.effect is None:
        args.effect, args.define = [DEFAULT_EFFECT], args.define or list(DEFAULT_DEFINES)
    args.define = args.define or []
    glslang = shutil.which("glslangValidator")
    env = child_env()
    print(f"cold start of {args.fxtool} against {glslang or 'no glslangValidator'}")
    for effect in args.effect:
        with tempfile.TemporaryDirectory(prefix="fxtool-startup-") as d:
            bench_effect(args, effect.resolve(), Path(d), env, glslang)


if __name__ == "__main__":
    main()
