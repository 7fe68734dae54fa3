"""Crash survey of the corpora: `render`, `stress` and `scene build --verify` of every corpus effect, in-process.

Prints each Python traceback (CRASH), internal error a command caught and reported (INTERNAL: scene build turns
a job's exception into one), run past the time limit (HANG) and verify finding (E0909), with where it was raised,
then the counts per command and exit status. `render FILE --size 32x32`; `stress FILE --entry <first pass's
pixel shader> --budget 200`; `scene build --verify -j 1` of a manifest per effect that fixes every scalar float
uniform to 0.25 (so that the pass is specialised and verified), with the NumPy target written too.

    python tools/survey_crashes.py [--only SUBSTRING] [--commands render,stress,scene] [--limit SECONDS]
"""
from __future__ import annotations

import argparse
import collections
import contextlib
import io
import os
import shutil
import signal
import sys
import tempfile
import traceback

TOOLS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, TOOLS)
sys.path.insert(0, os.path.join(os.path.dirname(TOOLS), "src"))

import snapshot_outputs  # noqa: E402 - after the path set-up above

import fxtool  # noqa: E402
from fxtool.cli import main  # noqa: E402
from fxtool.ir.types import NumericType  # noqa: E402


class Hang(BaseException):
    """Raised by the alarm: the command ran past the limit."""


def _alarm(signum, frame):
    raise Hang()


def run(argv, limit: int) -> str:
    """The exit status of `fxtool ARGV`, or HANG, or CRASH with the exception and the line that raised it."""
    out, err = io.StringIO(), io.StringIO()
    signal.alarm(limit)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(list(argv))
    except Hang:
        rc = "HANG"
    except SystemExit as e:
        rc = e.code
    except BaseException as e:  # noqa: BLE001 - a traceback is what this survey counts
        where = traceback.extract_tb(e.__traceback__)[-1]
        rc = (f"CRASH {type(e).__name__}: {str(e)[:150]} @ {os.path.basename(where.filename)}:{where.lineno} "
              f"{where.line}")
    finally:
        signal.alarm(0)
    internal = [ln for ln in err.getvalue().splitlines() if "internal error" in ln]
    if internal and not str(rc).startswith(("CRASH", "HANG")):  # a traceback the command caught and reported
        rc = f"INTERNAL {internal[0].strip()[:300]}"
    elif "error[E0909]" in err.getvalue():  # scene build --verify: the specialised pass computes otherwise
        rc = "E0909 " + next(ln for ln in err.getvalue().splitlines() if "error[E0909]" in ln)[:300]
    return str(rc)


def first_pixel_shader(effect) -> str | None:
    for t in effect.techniques:
        for p in t.passes:
            fn = getattr(p.pixel_shader, "function", None)
            if fn is not None:
                return fn.name
    return None


def scene_manifest(path: str, defines: list, effect, folder: str) -> str:
    """A manifest in `folder` building `path` (relative to it), every scalar float uniform fixed to 0.25; its file
    name."""
    fixed = [g.name for g in effect.globals if g.is_uniform and isinstance(g.type, NumericType)
             and g.type.base in ("float", "half") and not g.type.is_vector and not g.type.is_matrix]
    lines = ["[scene]", 'targets = ["330", "numpy"]', 'out = "build"', "[[effect]]", f"path = {path!r}"]
    if defines:
        lines.append("defines = { " + ", ".join(f'{k} = "{v}"' for k, v in (d.split("=", 1) for d in defines))
                     + " }")
    if fixed:
        lines.append("uniforms = { " + ", ".join(f"{name} = 0.25" for name in fixed) + " }")
    manifest = os.path.join(folder, "scene.toml")
    with open(manifest, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    return manifest


def main_(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="")
    ap.add_argument("--commands", default="render,stress,scene")
    ap.add_argument("--limit", type=int, default=60, help="seconds per command before it counts as HANG")
    args = ap.parse_args(argv)
    commands = set(args.commands.split(","))
    signal.signal(signal.SIGALRM, _alarm)
    counts = collections.Counter()

    def record(command, label, rc):
        counts[command, rc.split(" ", 1)[0]] += 1
        if rc.startswith(("CRASH", "HANG", "INTERNAL", "E0909")):
            print(f"{command} {label}: {rc}", flush=True)

    for label, path, defines in snapshot_outputs.effects(False):
        if label.startswith("samples/") or args.only not in label:
            continue
        dflags = [x for v in defines for x in ("-D", v)]
        if "render" in commands:
            record("render", label, run(["render", path, "--size", "32x32", "-o",
                                         os.path.join(tempfile.gettempdir(), "survey_crashes.png"), *dflags],
                                        args.limit))
        try:
            effect = fxtool.load(path, defines=dict(d.split("=", 1) for d in defines))
        except Exception:  # noqa: BLE001 - an effect that does not load has nothing to stress or build
            continue
        entry = first_pixel_shader(effect)
        if "stress" in commands and entry is not None:
            record("stress", f"{label} {entry}",
                   run(["stress", path, "--entry", entry, "--budget", "200", *dflags], args.limit))
        if "scene" in commands:  # a manifest lies above its effects: one in a copy of the effect's corpus
            corpus = os.path.join(snapshot_outputs.CORPORA, label.split("/", 1)[0])
            with tempfile.TemporaryDirectory() as folder:
                copy = os.path.join(folder, "corpus")
                shutil.copytree(corpus, copy)
                manifest = scene_manifest(os.path.relpath(path, corpus).replace(os.sep, "/"), defines, effect, copy)
                record("scene", label, run(["scene", "build", manifest, "--verify", "-j", "1"], args.limit))
    for (command, rc), n in sorted(counts.items()):
        print(f"{command} {rc}: {n}")
    return 0


if __name__ == "__main__":
    sys.exit(main_())
