"""Front-end speed: warm preprocess+parse+lower+typecheck against Lark's bare LALR parse of the same text (the lark
library's parser for grammars/fx.lark), and cold `fxtool reflect` / `fxtool glsl` (the console script of a fresh
venv) against glslangValidator compiling the same shaders, with the floor (interpreter start, imports, parser load).
Ratios are measured in one run.

    python benchmarks/bench_frontend.py [--lines 20000] [--runs 5] [--cold-only]
"""
from __future__ import annotations

import argparse
import gc
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))

import fxtool  # noqa: E402
from fxtool.front import parser, preprocess  # noqa: E402
from synth import effect_of_lines, macro_heavy_source  # noqa: E402


def median_time(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def lark_parser():
    """The baseline: the LALR parser the lark library builds from grammars/fx.lark (fxtool's own runtime, front/lalr.py,
    runs the same tables; lark is a test dependency, not a runtime one)."""
    return parser.build_lark_parser()


def bare_parse(p, text: str, gc_off: bool):
    if gc_off:
        gc.disable()
    try:
        p.parse(text)
    finally:
        gc.enable()


def warm(args) -> None:
    src = effect_of_lines(args.lines)
    n = src.count("\n")
    pre = preprocess.preprocess(src, "bench.fx", {}, [])
    fxtool.loads(src, "bench.fx")  # build/load the parser once
    lp = lark_parser()
    t_bare = median_time(lambda: bare_parse(lp, pre.text, False), args.runs)
    t_bare_nogc = median_time(lambda: bare_parse(lp, pre.text, True), args.runs)
    t_front = median_time(lambda: fxtool.loads(src, "bench.fx"), args.runs)
    print(f"warm front end on a generated {n}-line effect (median of {args.runs}):")
    print(f"  bare Lark LALR parse (GC on)   {t_bare * 1e3:8.0f} ms  {n / t_bare:8.0f} lines/s")
    print(f"  bare Lark LALR parse (GC off)  {t_bare_nogc * 1e3:8.0f} ms  {n / t_bare_nogc:8.0f} lines/s")
    print(f"  fxtool front end (all stages)  {t_front * 1e3:8.0f} ms  {n / t_front:8.0f} lines/s")
    print(f"  ratio front end / bare parse:  {t_front / t_bare:.2f}x (GC on baseline), "
          f"{t_front / t_bare_nogc:.2f}x (GC off baseline)   target <= 2x")
    # the preprocessor's cost per line stays flat with file size (a macro on many lines, as tests/front/test_preprocess)
    per_line = {k: median_time(lambda k=k, s=macro_heavy_source(k): preprocess.preprocess(s, "big.fx"), args.runs) / k
                for k in (2500, 20000)}
    print(f"  preprocess per line, 20000 against 2500 lines: {per_line[20000] / per_line[2500]:.2f}x   target ~1x")
    fronts = {k: median_time(lambda s=effect_of_lines(k): fxtool.loads(s, "bench.fx"), args.runs) / k
              for k in (1000, 8000)}
    print(f"  front end per line, 8000 against 1000 lines: {fronts[8000] / fronts[1000]:.2f}x   target ~1x")


def strip_effect(src: str) -> str:
    """The plain HLSL of an effect for glslang's HLSL front end: no annotations, no techniques."""
    src = re.sub(r"<(\s*(string|float|int|bool)\b[^;>]*;)+\s*>", "", src)
    return src[: src.find("technique")] if "technique" in src else src


_VENV = None


def installed_fxtool() -> Path:
    """The bin folder of a fresh virtual environment with fxtool installed from this tree (not editable), as a
    user has it after `pip install`; built once per run. Runtime dependencies found here are linked into it (the
    benchmark needs no network)."""
    global _VENV
    if _VENV is None:
        import atexit
        import importlib
        d = Path(tempfile.mkdtemp(prefix="fxtool-venv-"))
        atexit.register(shutil.rmtree, d, True)
        subprocess.run([sys.executable, "-m", "venv", str(d)], check=True, capture_output=True)
        py = str(d / "bin" / "python")
        # the wheel is built by this interpreter's pip (a bare venv lacks `wheel`), then installed as users do
        subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w",
                        str(d / "dist"), str(REPO)], check=True, capture_output=True, env=_clean_env(), cwd=d)
        subprocess.run([py, "-m", "pip", "install", "-q", "--no-deps", "--no-index",
                        *map(str, (d / "dist").glob("fxtool-*.whl"))], check=True, capture_output=True,
                       env=_clean_env(), cwd=d)
        site = Path(subprocess.run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                   check=True, capture_output=True, text=True).stdout.strip())
        for name in ("pcpp", "lark"):
            mod = importlib.import_module(name)
            os.symlink(Path(mod.__file__).parent, site / name)
        _VENV = d / "bin"
    return _VENV


def _clean_env() -> dict:
    """The environment of a user's shell: no PYTHONPATH, compiled modules cached (PYTHONDONTWRITEBYTECODE unset)."""
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}


def run_times(jobs: list, runs: int, cwd=REPO) -> list:
    """Median wall and CPU (user + system, of the child processes) seconds of each job, a (commands run one after
    another, environment) pair. The jobs take turns, one run of each per round, so that a change in the machine's
    load during the benchmark reaches the baseline and the commands alike (measured one after the other, a busy
    minute on a shared machine moved a ratio by 0.3). CPU time is less disturbed than wall time; both are printed."""
    import resource

    def once(cmds, env):
        r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        for c in cmds:
            subprocess.run(c, capture_output=True, env=env, cwd=cwd)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.perf_counter() - t0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    for cmds, env in jobs:
        once(cmds, env)  # compiled modules and the OS file cache warm, as for a user's second run
    times = [[] for _ in jobs]
    for _ in range(runs):
        for i, (cmds, env) in enumerate(jobs):
            times[i].append(once(cmds, env))
    return [(statistics.median(w for w, _ in t), statistics.median(c for _, c in t)) for t in times]


def glslang_cmds(sample: Path, folder: str):
    """glslangValidator compiling the sample's VS and PS to SPIR-V (two processes), or None when not installed."""
    glslang = shutil.which("glslangValidator")
    if not glslang:
        return None
    hlsl = Path(folder) / "oren_nayar.hlsl"
    hlsl.write_text(strip_effect(sample.read_text()))
    return [[glslang, "-D", "-V", "-S", stage, "-e", entry, "-o", str(Path(folder) / f"{stage}.spv"), str(hlsl)]
            for stage, entry in (("vert", "vs_main"), ("frag", "ps_main"))]


def _shim():
    """`fxtool` as a version manager's shim on PATH (pyenv puts its own bin first for the processes it starts)."""
    for d in os.environ.get("PATH", "").split(os.pathsep):
        if Path(d).name == "shims" and (Path(d) / "fxtool").is_file():
            return str(Path(d) / "fxtool")
    return None


def cold_against_glslang(subcommands: list, runs: int, target: str = "target <= 1.5x") -> None:
    """Cold `fxtool <subcommand> oren_nayar.fx` against glslangValidator compiling the same VS and PS: the console
    script of a fresh venv (how users run it), `python -m fxtool` from the source tree, and the `fxtool` on PATH
    when that is a version manager's shim (reported apart: the shim's own time is not fxtool's). Everything runs
    in an empty temporary folder holding a copy of samples/oren_nayar.fx, as a user's effect with no
    configuration file above it (inside this repository, lint would read fxtool's own pyproject.toml)."""
    bin_ = installed_fxtool()
    env = _clean_env()
    py = str(bin_ / "python")
    print(f"cold start on samples/oren_nayar.fx (medians of {runs}, interleaved; load average "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs; wall ms / CPU ms):")
    d = tempfile.mkdtemp(prefix="fxtool-cold-")
    try:
        _cold_in(Path(d), subcommands, runs, target, bin_, env, py)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def _cold_in(d: Path, subcommands: list, runs: int, target: str, bin_: Path, env: dict, py: str) -> None:
    sample = d / "oren_nayar.fx"
    shutil.copy(REPO / "samples" / "oren_nayar.fx", sample)
    gl = glslang_cmds(sample, str(d))
    # the floor as fxtool's start-up runs it (cli._start_up: collection off, then what it made frozen); the rest of
    # a command's time is its work on the effect (preprocess, parse, lower, check, output)
    mods = ("import gc; gc.disable(); import fxtool.cli.reflect, fxtool.cli.common, fxtool.front.pipeline, "
            "fxtool.front.lower, fxtool.proc.reflect")
    rows = [("floor: python -c pass (venv interpreter)", [py, "-c", "pass"], env),
            ("floor: + import reflect's modules", [py, "-c", mods + "; gc.freeze(); gc.enable()"], env),
            ("floor: + build the parser", [py, "-c", mods + "; from fxtool.front.parser import get_parser; "
                                           "get_parser(); gc.freeze(); gc.enable()"], env)]
    shim = _shim()
    for sub in subcommands:
        rows.append((f"fxtool {' '.join(sub)}:", None, None))
        rows.append(("venv console script", [str(bin_ / "fxtool"), *sub, str(sample)], env))
        rows.append(("python -m fxtool, source tree", [sys.executable, "-m", "fxtool", *sub, str(sample)],
                     dict(env, PYTHONPATH=str(REPO / "src"))))
        if shim:
            # the shim starts the fxtool installed for its interpreter, which may be another checkout
            rows.append((f"{shim} (version manager's shim)", [shim, *sub, str(sample)], env))
    jobs = ([(gl, None)] if gl else []) + [([cmd], e) for _, cmd, e in rows if cmd is not None]
    times = iter(run_times(jobs, runs, cwd=d))
    base = next(times) if gl else None
    if base:
        print(f"  {'glslangValidator, HLSL front end, VS + PS':46s} {base[0] * 1e3:6.0f} / {base[1] * 1e3:4.0f}")
    for label, cmd, _ in rows:
        if cmd is None:
            print(f"  {label}")
            continue
        w, c = next(times)
        if label.startswith("floor"):
            print(f"  {label:46s} {w * 1e3:6.0f} / {c * 1e3:4.0f}")
            continue
        ratio = f"{w / base[0]:5.2f}x wall, {c / base[1]:5.2f}x CPU" if base else ""
        mark = f"   {target}" if label.startswith("venv") else ""
        print(f"    {label:44s} {w * 1e3:6.0f} / {c * 1e3:4.0f}   {ratio}{mark}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", type=int, default=20000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--cold-only", action="store_true", help="only the cold start against glslangValidator")
    args = ap.parse_args()
    if not args.cold_only:
        warm(args)
    cold_against_glslang([["reflect"], ["glsl"]], args.runs)


if __name__ == "__main__":
    main()
