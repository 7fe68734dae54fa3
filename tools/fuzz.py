"""Mutation fuzzer: mutated samples and corpus effects through load, lint, GLSL, NumPy, render and stress, executed.

Every input is a seed (a sample, an effect of the three corpora, DX9 SDK, NVIDIA and MonoGame, with its defines, or
a DX9 SDK plain shader file) with 1-3 mutations (token deletion, swap, duplication, byte flip), chosen
deterministically from --seed and the input's number; for one input in two whose seed includes a header beside it,
that header is mutated instead (read through a file system that gives the mutated text for it). Each runs through
the language server's incremental runs (lint of the seed, then of the input from the same cache: the findings must
be a cold lint's), the front end, the lint rules, the GLSL backend on a few targets, NumPy compilation of every pass
entry (of a plain file: every stage entry, and its GLSL), and a run of every entry that compiles on a few lanes:
once with every input, uniform and texture it needs (fxtool.run.batch), once without one of them. What loads then
goes through `fxtool render` (NumPy, 8x8) of one pass and `fxtool stress` of one entry (both chosen at random),
written to a temporary folder with the mutated header beside it and `-I` the seed's folder. Anything but FxError
(and, for the run without something, a ValueError naming it; for a command, exit 0, 1 or 2 without E0999) is a
crash; an input that takes longer than --timeout is a hang. One reproducer per distinct crash goes to --out (the
mutated text, and a .txt with the traceback, the seed effect and its macros; a mutated header goes beside it as
crash-NNNN-NAME). Not run in CI.

    python3 tools/fuzz.py -n 20000 -j 2 --seed 1 --out out/fuzz     # prints counts; exit 1 on crashes/hangs
    python3 tools/fuzz.py -n 1000000 --minutes 10 --out out/fuzz     # as many as 10 minutes take
    python3 tools/fuzz.py --replay out/fuzz/crash-0001.fx            # one file through the same pipeline
"""
from __future__ import annotations

import argparse
import multiprocessing
import random
import re
import signal
import sys
import time
import traceback
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "tests"))

TARGETS = ("330", "110", "300es")
_COUNTS = {"inputs": 0, "loaded": 0, "incremental": 0, "compiled": 0, "run": 0, "render": 0, "stress": 0,
           "hangs": 0}
LANES = 4

# identifiers, numbers, comments, strings, whitespace, then any single character
_TOKEN = re.compile(r"//[^\n]*|/\*.*?\*/|\"(?:\\.|[^\"\\\n])*\"|\s+|[A-Za-z_]\w*"
                    r"|(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[fFhHlLuU]?|.", re.DOTALL)
_FLIP_CHARS = "(){}[];,.:=+-*/<>!&|?^~#\"' \n0123456789abcdefxyzw_"


class Hang(BaseException):
    """The per-input timer ran out (a BaseException, so no `except Exception` in the code under test stops it)."""


def seeds(paths):
    """(path, defines) of the seeds: the given files, or every sample, every effect of the three corpora and every
    plain file of the SDK's."""
    from helpers import all_corpus_effects, all_samples, corpus_plain
    if paths:
        return [(Path(p), {}) for p in paths]
    return [(p, {}) for p in all_samples()] + all_corpus_effects() + [(p, {}) for p in corpus_plain()]


_INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)


def own_headers(path: Path, text: str) -> list:
    """The headers `text` includes that resolve beside it."""
    found = (path.parent / name.replace("\\", "/") for name in _INCLUDE.findall(text))
    return sorted({h for h in found if h.is_file()})


def _kind(tok: str) -> str:
    return "name" if tok[0].isalpha() or tok[0] == "_" else "number" if tok[0].isdigit() or tok[:2] == ".0" \
        else "string" if tok[0] == '"' else "punct"


def mutate(text: str, rng: random.Random) -> tuple:
    """The text with 1-3 mutations, and their descriptions. Half the deletions and duplications take a whole
    line (a statement, often still valid) and most swaps exchange tokens of one kind, so that a good share of
    the inputs still load and reach the backends."""
    done = []
    for _ in range(rng.choices((1, 2, 3), (7, 2, 1))[0]):
        toks = _TOKEN.findall(text)
        real = [i for i, t in enumerate(toks) if not (t.isspace() or t.startswith(("//", "/*")))]
        if len(real) < 2:
            break
        op = rng.choice(("delete", "swap", "duplicate", "flip"))
        a = real[rng.randrange(len(real))]
        if op in ("delete", "duplicate") and rng.random() < 0.5:
            lines = text.split("\n")
            k = rng.randrange(len(lines))
            if op == "delete":
                done.append(f"delete line {k + 1}")
                del lines[k]
            else:
                j = min(len(lines), max(0, k + rng.randint(-5, 5)))
                done.append(f"duplicate line {k + 1} before line {j + 1}")
                lines.insert(j, lines[k])
            text = "\n".join(lines)
            continue
        if op == "flip":
            at = rng.randrange(len(toks[a]))
            old = toks[a][at]
            c = rng.choice(_FLIP_CHARS) if rng.random() < 0.7 else chr(ord(old) ^ (1 << rng.randrange(7)))
            done.append(f"flip {toks[a]!r} at {at} to {c!r}")
            toks[a] = toks[a][:at] + c + toks[a][at + 1:]
        elif op == "delete":
            done.append(f"delete {toks[a]!r}")
            del toks[a]
        elif op == "swap":
            same = [i for i in real if _kind(toks[i]) == _kind(toks[a])]
            b = rng.choice(same) if rng.random() < 0.7 else real[rng.randrange(len(real))]
            done.append(f"swap {toks[a]!r} and {toks[b]!r}")
            toks[a], toks[b] = toks[b], toks[a]
        else:
            k = real.index(a)
            b = real[min(len(real) - 1, max(0, k + rng.randint(-8, 8)))]
            done.append(f"duplicate {toks[a]!r}")
            toks.insert(b, toks[a] + " ")
        text = "".join(toks)
    return text, done


def _where(exc) -> str:
    """The innermost frame of a traceback: the crash signature for de-duplication."""
    tb = traceback.extract_tb(exc.__traceback__)
    last = tb[-1] if tb else None
    return f"{type(exc).__name__} at {Path(last.filename).name}:{last.lineno}" if last else type(exc).__name__


def run_one(text: str, filename: str, defines: dict, rng: random.Random, counts: dict, crashes: list,
            headers=None, before=None):
    """The whole pipeline on one input (`headers`: real path -> text read instead of that file; `before`: the
    seed's text, the buffer before the edit for the language server's incremental runs); counts go to `counts`,
    (phase, signature, detail) to `crashes`."""
    from fxtool import lint
    from fxtool.front.includefs import OsFS
    from fxtool.front.pipeline import compile_effect
    from fxtool.back.glsl import emit_effect
    from fxtool.diagnostics import FxError
    from fxtool.codes import E_INTERNAL
    from fxtool.run.batch import pass_entries

    def crash(phase, exc=None, message=None, context=""):
        sig = f"{phase}: {_where(exc) if exc is not None else ' '.join(message.split()[:3])}"
        detail = "".join(traceback.format_exception(exc)) if exc is not None else ""
        crashes.append((phase, sig, f"{context}{message or ''}\n{detail}"))

    if before is not None:
        run_incremental(before, text, filename, defines, headers, counts, crash)
    try:
        effect = compile_effect(text, filename, defines, fs=_Overlay(headers) if headers else OsFS())
    except FxError:
        return
    except Exception as e:  # noqa: BLE001 - a crash is what we look for
        return crash("load", e)
    counts["loaded"] += 1
    try:
        for d in lint.check(effect):
            if d.code == E_INTERNAL:  # a rule raised; the engine turned it into this diagnostic
                crash("lint", message=f"{d.code}: {d.message}")
    except Exception as e:  # noqa: BLE001
        crash("lint", e)
    if not effect.techniques:
        return run_plain(effect, text, filename, defines, headers, rng, counts, crash)
    for target in TARGETS:
        try:
            emit_effect(effect, target, errors=[])
        except FxError:
            pass
        except Exception as e:  # noqa: BLE001
            crash("glsl", e, context=f"target {target}\n")
    for binding, stage in pass_entries(effect):
        run_entry(effect, binding.function, stage, binding, rng, counts, crash)
    run_commands(effect, text, filename, defines, headers, rng, counts, crash)


def run_incremental(before, text, filename, defines, headers, counts, crash):
    """The language server's runs: lint of the seed (`before`, its headers unmutated), then of the input from the
    same cache of parses and lowerings (front/incremental.py, front/lower/reuse.py); its findings must be those of
    a cold lint of the input (a difference is a crash too)."""
    from fxtool.front.includefs import OsFS
    from fxtool.front.incremental import Pieces
    from fxtool.front.pipeline import compile_effect
    from fxtool.lint import engine
    from fxtool.lint.config import Config

    pieces = Pieces()

    def load(source, name, defs, include_dirs, recover, encoding, fs):
        return compile_effect(source, name, defs, include_dirs, recover, fs=fs, encoding=encoding, pieces=pieces)

    def findings(res):
        return [(d.code, d.message, str(d.span)) for d in res.diagnostics]

    opts = engine.Options(defines=dict(defines))
    fs = _Overlay(headers) if headers else OsFS()
    try:
        engine.lint_text(before, filename, Config(), opts, OsFS(), load=load)
        got = findings(engine.lint_text(text, filename, Config(), opts, fs, load=load))
    except Exception as e:  # noqa: BLE001 - lint_text turns what it can diagnose into findings
        return crash("incremental", e)
    want = findings(engine.lint_text(text, filename, Config(), opts, fs))
    counts["incremental"] += 1
    if got != want:
        extra = [x for x in got if x not in want][:3]
        missing = [x for x in want if x not in got][:3]
        crash("incremental", message=f"findings differ from a cold lint: extra {extra}, missing {missing}")


def run_commands(effect, text, filename, defines, headers, rng, counts, crash):
    """`fxtool render` (NumPy, 8x8) of a random pass and `fxtool stress` of a random pass entry (of a plain file:
    stage entry), in this process on a copy of the input in a temporary folder: the mutated header beside it
    under its own name, the seed's folder as -I for the other includes."""
    import contextlib
    import io
    import os
    import tempfile

    from fxtool.cli import main
    from fxtool.proc.entries import stage_entries
    from fxtool.run.batch import pass_entries
    passes = [(t.name, i) for t in effect.techniques for i in range(len(t.passes))]
    entries = [b.function.name for b, _ in pass_entries(effect)] or [fn.name for fn, _ in stage_entries(effect)]
    seed_dir = os.path.dirname(os.path.abspath(filename))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, os.path.basename(filename))
        Path(path).write_text(text, encoding="utf-8")
        for real, header in (headers or {}).items():
            rel = os.path.relpath(real, os.path.realpath(seed_dir))
            if not rel.startswith(".."):
                os.makedirs(os.path.dirname(os.path.join(tmp, rel)), exist_ok=True)
                Path(tmp, rel).write_text(header, encoding="utf-8")
        flags = ["-I", seed_dir, *(f"-D{k}={v}" for k, v in defines.items())]
        commands = []
        if passes:
            tech, i = rng.choice(passes)
            commands.append(("render", ["render", path, "--technique", tech, "--pass", str(i), "--size", "8x8",
                                        "-o", os.path.join(tmp, "out.npy"), *flags]))
        if entries:
            commands.append(("stress", ["stress", path, "--entry", rng.choice(entries), "--budget", "32",
                                        "--seed", str(rng.randrange(1 << 16)), *flags]))
        for phase, argv in commands:
            out = io.StringIO()
            where = f"fxtool {' '.join(argv)}\n"
            try:
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
                    status = main(argv)
            except SystemExit as e:  # argparse
                status = e.code
            except Exception as e:  # noqa: BLE001
                crash(phase, e, context=where)
                continue
            counts[phase] += 1
            if status not in (0, 1, 2) or "E0999" in out.getvalue():
                crash(phase, message=f"exit {status}: {out.getvalue()[-1500:]}", context=where)


def run_plain(effect, text, filename, defines, headers, rng, counts, crash):
    """A plain shader file: each stage entry through GLSL 330 (alone) and NumPy, one through `fxtool stress`."""
    from fxtool.back.glsl import emit_stages
    from fxtool.diagnostics import FxError
    from fxtool.proc.entries import stage_entries

    for fn, stage in stage_entries(effect):
        try:
            emit_stages(effect, **{"vs" if stage == "vertex" else "ps": fn.name})
        except FxError:
            pass
        except Exception as e:  # noqa: BLE001
            crash("glsl", e, context=f"entry {fn.name} ({stage})\n")
        run_entry(effect, fn, stage, None, rng, counts, crash)
    run_commands(effect, text, filename, defines, headers, rng, counts, crash)


def run_entry(effect, fn, stage, binding, rng, counts, crash):
    """One entry compiled to NumPy (a quarter of them checked) and run: with a complete random batch, then without
    one of its inputs, uniforms or textures."""
    import numpy as np

    from fxtool.back.numpy import compile_entry
    from fxtool.diagnostics import FxError
    from fxtool.run.batch import check_run, random_batch

    nan_checks = rng.random() < 0.25
    where = f"entry {fn.name} ({stage})\n"
    try:
        shader = compile_entry(effect, fn, stage=stage, binding=binding, nan_checks=nan_checks)
    except FxError:
        return
    except Exception as e:  # noqa: BLE001
        return crash("numpy compile", e, context=where)
    counts["compiled"] += 1
    try:
        batch = random_batch(effect, fn, stage, LANES, binding, seed=rng.randrange(1 << 30))
    except Exception as e:  # noqa: BLE001
        return crash("batch", e, context=where)
    counts["run"] += 1
    with np.errstate(all="ignore"):
        where = f"entry {fn.name} ({stage}{', checked, quads' if nan_checks else ''})\n"
        problem = check_run(shader, batch, quads=nan_checks and stage == "pixel")
        if problem:
            crash("numpy run", problem[1], problem[0], where)
        names = list(batch.inputs) + list(batch.uniforms) + list(batch.textures)
        if names:
            missing = rng.choice(names)
            problem = check_run(shader, batch, missing=missing)
            if problem:
                crash("numpy run, one missing", problem[1], problem[0], f"{where}without {missing!r}\n")


def _input(i, seed, seed_list):
    """(rng, seed path, defines, root text, {header path: mutated text}, mutations) of input i."""
    rng = random.Random(f"{seed}:{i}")
    path, defines = seed_list[rng.randrange(len(seed_list))]
    text = _read(path)
    headers = own_headers(Path(path), text) if rng.random() < 0.5 else []
    if headers:
        h = rng.choice(headers)
        mutated, how = mutate(_read(h), rng)
        return rng, path, defines, text, {str(h.resolve()): mutated}, [f"in {h.name}: {m}" for m in how]
    mutated, how = mutate(text, rng)
    return rng, path, defines, mutated, {}, how


class _Overlay:
    """The real file system, with the mutated text of some files (real path -> text) read instead of theirs."""

    def __init__(self, texts: dict):
        from fxtool.front.includefs import OsFS
        self.os, self.texts = OsFS(), texts

    def __getattr__(self, name):
        return getattr(self.os, name)

    def read_bytes(self, path: str) -> bytes:
        real = self.os.realpath(path)
        return self.texts[real].encode("utf-8", "surrogatepass") if real in self.texts else self.os.read_bytes(path)


_TEXTS = {}


def _read(path):
    if path not in _TEXTS:
        _TEXTS[path] = Path(path).read_text(encoding="utf-8", errors="replace")
    return _TEXTS[path]


def _on_alarm(signum, frame):
    raise Hang()


def work(job):
    """Worker: inputs [start, stop) of the run; returns counts and crash reports."""
    start, stop, seed, seed_list, timeout = job
    signal.signal(signal.SIGALRM, _on_alarm)
    counts = dict(_COUNTS)
    reports = []
    for i in range(start, stop):
        rng, path, defines, text, headers, how = _input(i, seed, seed_list)
        crashes = []
        counts["inputs"] += 1
        signal.setitimer(signal.ITIMER_REAL, timeout)
        try:
            run_one(text, str(path), defines, rng, counts, crashes, headers, _read(path))
        except Hang:
            counts["hangs"] += 1
            crashes.append(("hang", f"hang: over {timeout} s", traceback.format_exc()))
        except RecursionError as e:
            crashes.append(("recursion", f"recursion: {_where(e)}", traceback.format_exc()))
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
        for phase, sig, detail in crashes:
            reports.append({"index": i, "phase": phase, "signature": sig, "detail": detail, "path": str(path),
                            "defines": defines, "mutations": how, "text": text, "headers": headers})
    return counts, reports


def write_reproducer(out: Path, k: int, rep: dict, seed: int) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    stem = out / f"{'hang' if rep['phase'] == 'hang' else 'crash'}-{k:04d}"
    # beside the seed effect's folder its includes would not resolve: the .txt names it
    stem.with_suffix(".fx").write_text(rep["text"], encoding="utf-8")
    for real, t in rep["headers"].items():  # a mutated header: beside the reproducer, under its own name
        (out / f"{stem.name}-{Path(real).name}").write_text(t, encoding="utf-8")
    defs = " ".join(f"-D{k}={v}" for k, v in rep["defines"].items())
    stem.with_suffix(".txt").write_text(
        f"{rep['signature']}\nseed effect: {rep['path']} {defs}\nfuzz seed {seed}, input {rep['index']}: "
        f"{'; '.join(rep['mutations'])}\nexactly again: python3 tools/fuzz.py --seed {seed} --start {rep['index']} -n 1"
        f"\nthe file (edited, say): python3 tools/fuzz.py --replay {stem.with_suffix('.fx')} --like {rep['path']} "
        f"{defs}\n\n{rep['detail']}", encoding="utf-8")
    return stem.with_suffix(".fx")


def replay(path, like, defines):
    """Run one file through the pipeline and print what crashed."""
    counts = dict(_COUNTS, inputs=1)
    crashes = []
    run_one(Path(path).read_text(encoding="utf-8"), like or path, defines, random.Random(0), counts, crashes)
    for phase, sig, detail in crashes:
        print(f"--- {sig}\n{detail}")
    print(_summary(counts, len(crashes), len({c[1] for c in crashes})))
    return 1 if crashes else 0


def _summary(c, crashes, distinct):
    return (f"inputs {c['inputs']}, incremental runs {c['incremental']}, loaded {c['loaded']}, "
            f"entries compiled {c['compiled']}, entries run {c['run']}, "
            f"renders {c['render']}, stress runs {c['stress']}, crashes {crashes} ({distinct} distinct), "
            f"hangs {c['hangs']}")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="tools/fuzz.py", description=__doc__.split("\n")[0])
    ap.add_argument("paths", nargs="*", help="seed effects (default: every sample and corpus effect)")
    ap.add_argument("-n", "--inputs", type=int, default=1000)
    ap.add_argument("-j", "--jobs", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--start", type=int, default=0, help="first input number (to resume or shard a run)")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds per input before it counts as a hang")
    ap.add_argument("--minutes", type=float, help="stop after this long (the inputs of chunks still running are "
                    "not counted) instead of after -n inputs")
    ap.add_argument("--out", default="out/fuzz", help="folder for crash reproducers")
    ap.add_argument("--replay", help="run this one file instead of fuzzing")
    ap.add_argument("--like", help="with --replay: the seed effect's path (for includes and messages)")
    ap.add_argument("-D", dest="defines", action="append", default=[], help="with --replay: NAME=VALUE")
    a = ap.parse_args(argv)
    if a.replay:
        return replay(a.replay, a.like, dict((d.split("=", 1) + ["1"])[:2] for d in a.defines))
    seed_list = seeds(a.paths)
    chunk = 25
    jobs = [(s, min(s + chunk, a.start + a.inputs), a.seed, seed_list, a.timeout)
            for s in range(a.start, a.start + a.inputs, chunk)]
    total = dict(_COUNTS)
    seen, crashes, shown = {}, 0, 0
    t0 = time.time()
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(a.jobs, maxtasksperchild=20) as pool:
        for counts, reports in pool.imap_unordered(work, jobs):
            for k in total:
                total[k] += counts[k]
            for rep in reports:
                crashes += rep["phase"] != "hang"
                if rep["signature"] not in seen:
                    seen[rep["signature"]] = write_reproducer(Path(a.out), len(seen) + 1, rep, a.seed)
                    print(f"new: {rep['signature']} -> {seen[rep['signature']]}", flush=True)
            if total["inputs"] // 1000 > shown:
                shown = total["inputs"] // 1000
                print(f"[{time.time() - t0:.0f} s] {_summary(total, crashes, len(seen))}", flush=True)
            if a.minutes is not None and time.time() - t0 > 60 * a.minutes:
                pool.terminate()
                break
    print(_summary(total, crashes, len(seen)))
    return 1 if seen else 0


if __name__ == "__main__":
    sys.exit(main())
