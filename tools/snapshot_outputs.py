"""Snapshot of what every command prints and writes for every sample and corpus effect, to compare two trees.

A refactoring must not change behaviour: run this before and after, then `diff -r BEFORE AFTER`. For each effect
(samples/ and the three corpora in tests/corpus/, with their host defines) it records, in-process through
`fxtool.cli.main`: `lint --output-format json`, `reflect --output-format json`, `glsl -o` on every target (the
files written and what was printed) and `numpy --entry E` for every shader entry the passes compile. Exit codes
and stderr are kept; a Python exception is written as CRASH with its type.

    python tools/snapshot_outputs.py OUT_DIR [--only SUBSTRING] [--sdk-only]
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import shutil
import sys
import tempfile
import traceback

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "src"))
CORPORA = os.path.join(REPO, "tests", "corpus")
TARGETS = ("110", "120", "330", "100es", "300es")
DXSDK_DEFINES = {"IrradianceVolume/PRT.fx": ["NUM_CLUSTERS=1", "NUM_PCA=24"],
                 "PRTDemo/prt.fx": ["NUM_CLUSTERS=1", "NUM_PCA=24"],
                 "MultiAnimation/MultiAnimation.fx": ["MATRIX_PALETTE_SIZE_DEFAULT=35"]}
MONOGAME_DEFINES = ["MGFX=1", "GLSL=1", "OPENGL=1"]


def effects(sdk_only: bool):
    """(label, path, defines) for every effect file to snapshot."""
    out = []
    for root, _, files in os.walk(os.path.join(REPO, "samples")):
        out += [("samples/" + os.path.relpath(os.path.join(root, f), os.path.join(REPO, "samples")),
                 os.path.join(root, f), []) for f in files if f.endswith(".fx")]
    sdk = os.path.join(CORPORA, "dxsdk9", "Direct3D")
    for root, _, files in os.walk(sdk):
        for f in files:
            if f.endswith(".fx"):
                rel = os.path.relpath(os.path.join(root, f), sdk).replace(os.sep, "/")
                out.append(("dxsdk9/" + rel, os.path.join(root, f), DXSDK_DEFINES.get(rel, [])))
    if not sdk_only:
        for lib, defines in (("nvidia", []), ("monogame", MONOGAME_DEFINES)):
            base = os.path.join(CORPORA, lib)
            for root, _, files in os.walk(base):
                for f in files:
                    if f.endswith(".fx"):
                        rel = os.path.relpath(os.path.join(root, f), base).replace(os.sep, "/")
                        extra = ["MACRO_DEFINE_TEST=3"] if f == "DefinesTest.fx" else []
                        out.append((f"{lib}/{rel}", os.path.join(root, f), defines + extra))
    return sorted(out)


def run_cli(argv) -> str:
    """What `fxtool ARGV` prints, its exit code, or the exception it raised."""
    from fxtool.cli import main
    out, err = io.StringIO(), io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(list(argv))
    except SystemExit as e:
        rc = e.code
    except BaseException as e:  # noqa: BLE001 - a crash is what this tool is for
        rc = f"CRASH {type(e).__name__}: {e}\n" + traceback.format_exc(limit=-3)
    return f"rc: {rc}\n--- stdout\n{out.getvalue()}--- stderr\n{err.getvalue()}"


def entries(path, defines):
    import fxtool
    try:
        effect = fxtool.load(path, defines=dict(d.split("=", 1) for d in defines))
    except Exception:  # noqa: BLE001 - the load failure is already in the snapshot's reflect/lint output
        return []
    names = []
    for t in effect.techniques:
        for p in t.passes:
            for b in (p.vertex_shader, p.pixel_shader):
                fn = getattr(b, "function", None)
                name = getattr(fn, "name", None)
                if name and name not in names:
                    names.append(name)
    return names


def snapshot(label, path, defines, out_dir):
    d = os.path.join(out_dir, label.replace("/", "__"))
    os.makedirs(d, exist_ok=True)
    dflags = [x for v in defines for x in ("-D", v)]
    # paths relative to the snapshot's own tree so that two checkouts give the same text
    rel = os.path.relpath(path, os.getcwd())
    with open(os.path.join(d, "lint.txt"), "w") as f:
        f.write(run_cli(["lint", rel, "-j", "1", "--output-format", "json", *dflags]))
    with open(os.path.join(d, "reflect.txt"), "w") as f:
        f.write(run_cli(["reflect", rel, "--output-format", "json", *dflags]))
    for target in TARGETS:
        tmp = tempfile.mkdtemp()
        try:
            text = run_cli(["glsl", rel, "--target", target, "-o", tmp, *dflags])
            for name in sorted(os.listdir(tmp)):
                with open(os.path.join(tmp, name), encoding="utf-8", errors="replace") as g:
                    text += f"=== {name}\n{g.read()}"
        finally:
            shutil.rmtree(tmp)
        with open(os.path.join(d, f"glsl-{target}.txt"), "w") as f:
            f.write(text)
    for entry in entries(path, defines):
        with open(os.path.join(d, f"numpy-{entry}.txt"), "w") as f:
            f.write(run_cli(["numpy", rel, "--entry", entry, *dflags]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--only", default="", help="only effects whose label contains this")
    ap.add_argument("--sdk-only", action="store_true", help="samples and the DX9 SDK corpus only")
    args = ap.parse_args()
    os.chdir(REPO)
    todo = [e for e in effects(args.sdk_only) if args.only in e[0]]
    for i, (label, path, defines) in enumerate(todo):
        print(f"[{i + 1}/{len(todo)}] {label}", file=sys.stderr, flush=True)
        snapshot(label, path, defines, args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
