"""Snapshot of `fxtool lint --output-format json` on every sample, corpus file and synthetic effect, to compare trees.

A change to the lint rules' analyses that must not change any result: write a snapshot before it, one after, and
compare them (byte for byte). For each file (samples/, the lint fixtures, the LSP probe and the three corpora in
tests/corpus/, effects and headers, with each corpus's host defines; the benchmarks' synthetic effects through
standard input) it records, in-process through `fxtool.cli.main`, the exit code, stdout and stderr of
`lint --output-format json` and of the same with `--unsafe-fixes --diff` (every fix's text); and, on the model lint
loads, what the rules' Context computes that the language server also shows (hover): every node's range and space,
the inferred spaces, the hazards with their call chains, and each variable's reads and writes. A Python exception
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


def _span(n) -> str:
    sp = getattr(n, "span", None)
    return f"{os.path.basename(str(sp.file))}:{sp.line}:{sp.col}-{sp.end_line}:{sp.end_col}" if sp is not None else "-"


def _range(r) -> str:
    return "None" if r is None else f"{r.lo!r},{r.hi!r},{r.top},{r.len_lo!r},{r.len_hi!r},{r.zero_if_unknown}"


def analyses(path: str, text: str, defines: dict) -> str:
    """The Context's analyses of the model lint loads, as text in the model's order (no ids)."""
    import fxtool
    from fxtool.diagnostics import FxError
    from fxtool.ir import nodes as N
    from fxtool.lint.config import Config
    from fxtool.lint.context import Context
    try:
        effect = fxtool.loads(text, path, defines, recover=True)
    except FxError:
        return "no model\n"
    ctx = Context(effect, path, Config())
    ranges, spaces = ctx.ranges, ctx.spaces
    roots = [g.init for g in effect.globals if g.init is not None]
    for f in effect.functions:
        roots += [p.init for p in f.params if p.init is not None] + ([f.body] if f.body is not None else [])
    out, names = [], {}
    for root in roots:
        for n in N.walk(root):
            names[id(n)] = f"{type(n).__name__}@{_span(n)}"
            if isinstance(n, N.Expr):
                out.append(f"{names[id(n)]} {_range(ranges.ranges.get(id(n)))} {spaces.space_of.get(id(n))}")
    out.append(f"ranges {len(ranges.ranges)} space_of {len(spaces.space_of)} column_vectors {spaces.column_vectors}")
    for h in ranges.hazards:
        out.append(f"hazard {h.kind} {names.get(id(h.node))} {names.get(id(h.operand))} {_range(h.range)} "
                   f"via {[names.get(id(c)) for c in h.via]} others {h.others}")
    for f in spaces.findings:
        out.append(f"space finding {f.kind} {names.get(id(f.node))} {f.message}")
    for what in ("stores", "call_args"):
        for key, values in getattr(spaces, what).values():
            out.append(f"{what} {getattr(key, 'name', key)}@{_span(key)} {sorted(values, key=str)}")
    for key, sp in spaces.inferred.values():
        out.append(f"inferred {getattr(key, 'name', key)}@{_span(key)} {sp}")
    for fn in effect.functions:
        if id(fn) in spaces.returns:
            out.append(f"returns {fn.name}@{_span(fn)} {spaces.returns[id(fn)]}")
    variables = list(effect.globals) + [v for f in effect.functions for v in list(f.params) + list(f.locals)]
    for v in variables:
        out.append(f"usage {v.name}@{_span(v)} reads {[names.get(id(r), _span(r)) for r in ctx.reads(v)]} "
                   f"writes {[names.get(id(w), _span(w)) for w in ctx.writes(v)]}")
    out.append(f"entries {sorted(f.name for f in effect.functions if id(f) in ctx.entries)} "
               f"called {sorted(f.name for f in effect.functions if id(f) in ctx.called)} "
               f"reachable {sorted(f.name for f in effect.functions if id(f) in ctx.reachable)}")
    return "\n".join(out) + "\n"


def snapshot_one(args, out_path, stdin_text=None, path=None, defines=None) -> None:
    text = run_cli(["lint", *args, "-j", "1", "--output-format", "json"], stdin_text)
    text += "=== --unsafe-fixes --diff\n"
    text += run_cli(["lint", *args, "-j", "1", "--unsafe-fixes", "--diff"], stdin_text)
    text += "=== analyses\n"
    try:
        from fxtool.source import read_source
        text += analyses(path or args[2], stdin_text if stdin_text is not None else read_source(path), defines or {})
    except BaseException as e:  # noqa: BLE001 - as run_cli
        text += f"CRASH {type(e).__name__}: {e}\n" + traceback.format_exc(limit=-3)
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)


def write(out_dir: str, only: str) -> int:
    from synth import effect_of_lines
    os.makedirs(out_dir, exist_ok=True)
    todo = [(label, ["-", "--stdin-filename", f"synth_{n}.fx"], effect_of_lines(n), f"synth_{n}.fx", {})
            for n in SYNTH_LINES for label in [f"synth/effect_of_lines_{n}.fx"]]
    todo += [(label, [rel, *[x for k, v in d.items() for x in ("-D", f"{k}={v}")]], None, rel, d)
             for label, rel, d in files()]
    todo = [t for t in todo if only in t[0]]
    for i, (label, args, stdin_text, path, defines) in enumerate(todo):
        print(f"[{i + 1}/{len(todo)}] {label}", file=sys.stderr, flush=True)
        snapshot_one(args, os.path.join(out_dir, label.replace("/", "__") + ".txt"), stdin_text, path, defines)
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
