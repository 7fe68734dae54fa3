"""Snapshot of `fxtool lint --output-format json` on every sample, corpus file and synthetic effect, to compare trees.

A change to the lint rules' analyses that must not change any result: write a snapshot before it, one after, and
compare them (byte for byte). For each file (samples/, the lint fixtures, the LSP probe and the three corpora in
tests/corpus/, effects and headers, with each corpus's host defines; the benchmarks' synthetic effects through
standard input) it records, in-process through `fxtool.cli.main`, the exit code, stdout and stderr of
`lint --output-format json` and of the same with `--unsafe-fixes --diff` (every fix's text). A Python exception
is recorded as CRASH with its type.

    python tools/lint_snapshot.py OUT_DIR [--only SUBSTRING]
    python tools/lint_snapshot.py --compare BEFORE_DIR AFTER_DIR
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import traceback

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "benchmarks"))
sys.path.insert(0, os.path.join(REPO, "tests"))
SYNTH_LINES = (200, 2000)  # benchmarks/synth.py effect_of_lines sizes (2,000 is bench_lsp.py's effect)
SUFFIXES = (".fx", ".fxh")


def files():
    """(label, path relative to REPO, defines) for every sample and corpus file to snapshot."""
    from helpers import CORPUS_ROOTS, REPO as REPO_PATH, SAMPLES, corpus_defines
    out = []
    for p in sorted(SAMPLES.rglob("*")):
        if p.suffix.lower() in SUFFIXES:
            out.append(("samples/" + p.relative_to(SAMPLES).as_posix(), p, {}))
    for folder in ("tests/lint/fixtures", "tests/lsp/probe"):  # every rule's own cases
        base = REPO_PATH / folder
        for p in sorted(base.rglob("*")):
            if p.suffix.lower() in SUFFIXES:
                out.append((f"{folder}/{p.relative_to(base).as_posix()}", p, {}))
    for name, root in CORPUS_ROOTS.items():
        for p in sorted(root.rglob("*")):
            if p.suffix.lower() in SUFFIXES:
                out.append((f"{name}/{p.relative_to(root).as_posix()}", p, corpus_defines(p)))
    return [(label, os.path.relpath(p, REPO), d) for label, p, d in out]


def run_cli(argv, stdin_text=None) -> str:
    """What `fxtool ARGV` prints and its exit code, or the exception it raised."""
    from fxtool.cli import main
    out, err = io.StringIO(), io.StringIO()
    old_stdin = sys.stdin
    if stdin_text is not None:
        sys.stdin = io.TextIOWrapper(io.BytesIO(stdin_text.encode("utf-8")), encoding="utf-8")
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(list(argv))
    except SystemExit as e:
        rc = e.code
    except BaseException as e:  # noqa: BLE001 - a crash must show in the snapshot, not stop it
        rc = f"CRASH {type(e).__name__}: {e}\n" + traceback.format_exc(limit=-3)
    finally:
        sys.stdin = old_stdin
    return f"rc: {rc}\n--- stdout\n{out.getvalue()}--- stderr\n{err.getvalue()}"


def snapshot_one(args, out_path, stdin_text=None) -> None:
    text = run_cli(["lint", *args, "-j", "1", "--output-format", "json"], stdin_text)
    text += "=== --unsafe-fixes --diff\n"
    text += run_cli(["lint", *args, "-j", "1", "--unsafe-fixes", "--diff"], stdin_text)
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)


def write(out_dir: str, only: str) -> int:
    from synth import effect_of_lines
    os.makedirs(out_dir, exist_ok=True)
    todo = [(label, ["-", "--stdin-filename", f"synth_{n}.fx"], effect_of_lines(n))
            for n in SYNTH_LINES for label in [f"synth/effect_of_lines_{n}.fx"]]
    todo += [(label, [rel, *[x for k, v in d.items() for x in ("-D", f"{k}={v}")]], None)
             for label, rel, d in files()]
    todo = [t for t in todo if only in t[0]]
    for i, (label, args, stdin_text) in enumerate(todo):
        print(f"[{i + 1}/{len(todo)}] {label}", file=sys.stderr, flush=True)
        snapshot_one(args, os.path.join(out_dir, label.replace("/", "__") + ".txt"), stdin_text)
    return 0


def compare(before: str, after: str) -> int:
    """0 when both folders hold the same files with the same bytes; else each difference is printed."""
    names_b, names_a = set(os.listdir(before)), set(os.listdir(after))
    bad = sorted(names_b ^ names_a)
    for name in sorted(names_b & names_a):
        with open(os.path.join(before, name), "rb") as f, open(os.path.join(after, name), "rb") as g:
            if f.read() != g.read():
                bad.append(name)
    for name in bad:
        print(f"differs: {name}")
    print(f"{len(names_b & names_a) - len([b for b in bad if b in names_a and b in names_b])} identical, "
          f"{len(bad)} different or missing")
    return 1 if bad else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir", nargs="?")
    ap.add_argument("--only", default="", help="only files whose label contains this")
    ap.add_argument("--compare", nargs=2, metavar=("BEFORE", "AFTER"))
    args = ap.parse_args()
    if args.compare:
        return compare(*args.compare)
    if not args.out_dir:
        ap.error("OUT_DIR or --compare BEFORE AFTER")
    out_dir = os.path.abspath(args.out_dir)
    os.chdir(REPO)
    return write(out_dir, args.only)


if __name__ == "__main__":
    sys.exit(main())
