"""Corpus report: how much of the three corpora (tests/corpus: dxsdk9, nvidia, monogame) loads, becomes linked GLSL,
and runs through every command without a traceback.

For every effect: does it load; how many of its passes become GLSL 330 that glslangValidator accepts and that
links in Mesa (moderngl EGL) with gl_Position written; how many passes are written on 100es; and, per command of
tests/corpus/test_every_command.py (helpers.COMMANDS: lint, reflect, glsl on the five targets with every program
validated and linked, numpy, render, render gl, stress, scene build --verify), how many tracebacks it gave (a
Python exception other than FxError, E0999, or a run past helpers.COMMAND_SECONDS), here on every pass and entry,
unsampled. For every plain shader file of the SDK (.vsh/.psh): which stage entries transpile and validate, or the
diagnostic. Prints a per-file table; per corpus every construct still unsupported per target (330, 100es; also
effects that do not load and plain files), grouped by diagnostic code and construct from the diagnostics
themselves, with the number of files and passes that use it; then per corpus the summary line
`NAME: effects L/T load, passes P/Q link at 330 (E written on 100es), tracebacks ...`.

    python tools/corpus_report.py [--corpus NAME ...] [--no-commands] [--failures] [--json OUT]
    python tools/corpus_report.py --failing-passes OUT.md [--corpus NAME ...]   # that list alone

`--failing-passes OUT.md` writes every pass that fails at 330, 300es or 100es (not written: the diagnostic's code,
the construct and the message; written but rejected by glslangValidator or Mesa: why), and every effect that does
not load, per corpus and target, as Markdown.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "src"))
sys.path.insert(0, os.path.join(REPO, "tests"))

from helpers import (COMMANDS, CORPUS_ROOTS, CommandCrashed, CommandHung, command_problems,  # noqa: E402
                     corpus_defines, corpus_effects, corpus_label, corpus_path, corpus_plain, link_errors,
                     load_corpus_effect, scene_build)

# the command columns: the five GLSL targets summed in one
COLUMNS = ("lint", "reflect", "glsl", "numpy", "render", "render gl", "stress", "scene")


def glslang_errors(source: str, stage: str, workdir: str) -> str:
    """glslangValidator's complaint about one stage, '' when it accepts it."""
    path = os.path.join(workdir, f"shader.{stage}")
    with open(path, "w", encoding="utf-8") as f:
        f.write(source)
    r = subprocess.run(["glslangValidator", path], capture_output=True, text=True)
    return "" if r.returncode == 0 else (r.stdout + r.stderr).strip()


def check_program(ctx, program, workdir: str) -> str:
    """'' when the program validates and links, else the first reason it does not."""
    for stage, src in (("vert", program.vertex), ("frag", program.fragment)):
        err = glslang_errors(src, stage, workdir)
        if err:
            return f"glslang {stage}: {err[:300]}"
    return link_errors(ctx, program.vertex, program.fragment)


def _first(diags) -> str:
    d = diags[0]
    return f"{d.code} {os.path.basename(d.span.file)}:{d.span.line}: {d.message}"


def report_commands(row: dict, path: str, workdir: str, ctx) -> None:
    """Every command but scene on the effect, unsampled: row["commands"][command] = the problems' reasons,
    row["tracebacks"][column] = how many of them are tracebacks (or runs out of time)."""
    defines = corpus_defines(path)
    effect = load_corpus_effect(path, defines)
    row["commands"] = {}
    row["tracebacks"] = dict.fromkeys(COLUMNS, 0)
    for command in COMMANDS:
        if command == "scene":
            continue
        problems = command_problems(command, path, defines, effect, Path(workdir), ctx)
        add_problems(row, command, problems)


def add_problems(row: dict, command: str, problems: list) -> None:
    if problems:
        row["commands"].setdefault(command, []).extend(why for _, why in problems)
    column = "glsl" if command.startswith("glsl ") else command
    row["tracebacks"][column] += sum(kind in (CommandCrashed, CommandHung) for kind, _ in problems)


def report_effect(ctx, path: str, workdir: str) -> dict:
    import fxtool
    from fxtool.diagnostics import FxError
    rel = corpus_label(path)
    row = {"file": rel, "corpus": rel.split("/")[0], "loads": False, "passes": 0, "linked": 0, "es100": 0,
           "failures": [], "unsupported": []}
    try:
        effect = fxtool.load(path, defines=corpus_defines(path))
    except FxError as e:
        row["failures"].append(("load", _first(e.diagnostics)))
        row["unsupported"].append(("load", e.diagnostics[0].code, reason(e.diagnostics[0].message), None))
        return row
    except Exception as e:  # a crash is a defect to fix, reported as such
        row["failures"].append(("load", f"CRASH {type(e).__name__}: {e}"))
        row["unsupported"].append(("load", "CRASH", type(e).__name__, None))
        return row
    row["loads"] = True
    row["passes"] = sum(len(t.passes) for t in effect.techniques)
    for target, where, prog, diagnostics, crash in _programs(effect, ("330", "100es")):
        if diagnostics:
            for d in diagnostics:
                row["failures"].append((target, _first([d])))
                row["unsupported"].append((target, d.code, reason(d.message), where))
            continue
        if crash is not None:
            row["failures"].append((target, f"{where}: CRASH {type(crash).__name__}: {crash}"))
            row["unsupported"].append((target, "CRASH", type(crash).__name__, where))
            continue
        if target == "100es":
            row["es100"] += 1
            continue
        why = check_program(ctx, prog, workdir)
        if why:
            row["failures"].append((target, f"{where}: {why}"))
            row["unsupported"].append((target, "REJECTED", why.split(":")[0], where))
        else:
            row["linked"] += 1
    return row


def _programs(effect, targets):
    """(target, "technique.pass", program, None, None) for each pass on each target, or (..., None,
    diagnostics, None) where the backend reports an FxError, (..., None, None, exception) where it crashes."""
    from fxtool.back.glsl import emit_pass
    from fxtool.diagnostics import FxError
    for target in targets:
        for tech in effect.techniques:
            for p in tech.passes:
                where = f"{tech.name}.{p.name}"
                try:
                    prog = emit_pass(effect, tech.name, p.name, target)
                except FxError as e:
                    yield target, where, None, e.diagnostics, None
                    continue
                except Exception as e:  # noqa: BLE001 - a crash is reported, not raised
                    yield target, where, None, None, e
                    continue
                yield target, where, prog, None, None


FAILING_TARGETS = ("330", "300es", "100es")  # what the suite's GL context links


def failing_passes(ctx, path: str, workdir: str) -> list:
    """(target, pass or None, code, construct, message) for every pass of one effect that fails on a target of
    FAILING_TARGETS (not written, or written and rejected: code REJECTED), or ("load", None, ...) when it does
    not load."""
    import fxtool
    from fxtool.diagnostics import FxError
    try:
        effect = fxtool.load(path, defines=corpus_defines(path))
    except FxError as e:
        d = e.diagnostics[0]
        return [("load", None, d.code, reason(d.message), _first([d]))]
    out = []
    for target, where, prog, diagnostics, crash in _programs(effect, FAILING_TARGETS):
        if diagnostics:
            out += [(target, where, d.code, reason(d.message), _first([d])) for d in diagnostics]
        elif crash is not None:
            out.append((target, where, "CRASH", type(crash).__name__, f"CRASH {type(crash).__name__}: {crash}"))
        else:
            why = check_program(ctx, prog, workdir)
            if why:
                out.append((target, where, "REJECTED", why.split(":")[0], why))
    return out


def write_failing_passes(out_path: str, names: list, ctx, workdir: str) -> None:
    """The --failing-passes Markdown file: per corpus, per target, one line per failing pass."""
    lines = ["# Passes that fail at 330, 300es and 100es (tools/corpus_report.py --failing-passes)", ""]
    for name in names:
        found = []
        for path, _ in corpus_effects(name):
            found += [(corpus_label(path), *f) for f in failing_passes(ctx, str(path), workdir)]
            print(f"[{name}] {corpus_label(path)}", file=sys.stderr, flush=True)
        for target in ("load", *FAILING_TARGETS):
            rows = [f for f in found if f[1] == target]
            lines += [f"## {name}, {target}: {len(rows)} {'effects' if target == 'load' else 'passes'}", ""]
            lines += [f"- `{file}` {f'`{where}` ' if where else ''}{code}: {construct} — {message}"
                      for file, _, where, code, construct, message in rows] or ["- none"]
            lines.append("")
    with open(out_path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def reason(message: str) -> str:
    """A diagnostic message as the construct it names: without the target (`... cannot be expressed in GLSL
    100es`), the explanation after a colon, and the names of passes, techniques and entries ('…'); the types
    a G0102 names stay (`the non-square matrix type 'float4x3'`)."""
    import re
    m = re.match(r"(.*) cannot be expressed in GLSL \S+$", message)
    if m:
        return m.group(1)
    parts = message.split(": ")
    head = parts[1] if re.fullmatch(r"'[^']*'", parts[0]) and len(parts) > 1 else parts[0]  # `'vs.1.1': this is`
    return re.sub(r"'[^']*'", "'…'", head)


def unsupported_table(rows, plain) -> list:
    """(target, code, construct, files, passes) for every diagnostic kind the corpus gives, most passes first:
    per GLSL target the passes not written (or rejected by glslangValidator/Mesa), `load` for effects that do
    not load, `plain` for plain shader files."""
    groups: dict = {}
    for r in rows + plain:
        for target, code, why, where in r["unsupported"]:
            g = groups.setdefault((target, code, why), [set(), set()])
            g[0].add(r["file"])
            if where is not None:
                g[1].add((r["file"], where))
    order = {"330": 0, "100es": 1, "load": 2, "plain": 3}
    return sorted(((t, c, w, len(f), len(p)) for (t, c, w), (f, p) in groups.items()),
                  key=lambda x: (order.get(x[0], 9), -x[4], -x[3], x[1], x[2]))


def report_plain(path: str, workdir: str) -> dict:
    """A plain shader file: every stage entry to GLSL 330 and glslangValidator, or its diagnostic."""
    import fxtool
    from fxtool.diagnostics import FxError
    rel = corpus_label(path)
    row = {"file": rel, "corpus": rel.split("/")[0], "entries": 0, "ok": 0, "failures": [], "unsupported": []}
    from fxtool.back.glsl import emit_stages
    from fxtool.proc.entries import stage_entries
    try:
        effect = fxtool.load(path, defines=corpus_defines(path))
        entries = stage_entries(effect)
    except FxError as e:
        row["failures"].append(("plain", _first(e.diagnostics)))
        row["unsupported"].append(("plain", e.diagnostics[0].code, reason(e.diagnostics[0].message), None))
        return row
    except Exception as e:
        row["failures"].append(("plain", f"CRASH {type(e).__name__}: {e}"))
        row["unsupported"].append(("plain", "CRASH", type(e).__name__, None))
        return row
    if not entries:
        row["note"] = "no stage entry (an include)"
    for fn, stage in entries:
        row["entries"] += 1
        try:
            prog = emit_stages(effect, **{"vs" if stage == "vertex" else "ps": fn.name})
        except FxError as e:
            row["failures"].append(("plain", _first(e.diagnostics)))
            row["unsupported"].append(("plain", e.diagnostics[0].code, reason(e.diagnostics[0].message), fn.name))
            continue
        src = prog.vertex if stage == "vertex" else prog.fragment
        err = glslang_errors(src, "vert" if stage == "vertex" else "frag", workdir)
        if err:
            row["failures"].append(("plain", f"{fn.name}: glslang {err[:200]}"))
            row["unsupported"].append(("plain", "REJECTED", err.split(":")[0], fn.name))
        else:
            row["ok"] += 1
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", action="append", choices=list(CORPUS_ROOTS), help="only this corpus (repeatable)")
    ap.add_argument("--no-commands", action="store_true", help="leave out the command columns (much faster)")
    ap.add_argument("--failures", action="store_true", help="list every failure under the table")
    ap.add_argument("--json", metavar="OUT", help="write the rows as JSON")
    ap.add_argument("--failing-passes", metavar="OUT", help="write only the list of failing passes (Markdown)")
    args = ap.parse_args(argv)
    from fxtool.run import mesa
    ctx = mesa.context()
    names = args.corpus or list(CORPUS_ROOTS)
    if args.failing_passes:
        with tempfile.TemporaryDirectory() as workdir:
            write_failing_passes(args.failing_passes, names, ctx, workdir)
        return 0
    rows, plain, scenes = [], [], {}
    with tempfile.TemporaryDirectory() as workdir:
        for name in names:
            for path, _ in corpus_effects(name):
                rows.append(report_effect(ctx, str(path), workdir))
                if not args.no_commands:
                    report_commands(rows[-1], str(path), workdir, ctx)
                print(f"[{len(rows)}] {rows[-1]['file']}", file=sys.stderr, flush=True)
            if not args.no_commands:
                whole, per_file = scene_build(name, Path(workdir) / "scene")
                scenes[name] = [why for _, why in whole]
                for r in rows:
                    if r["corpus"] == name:
                        add_problems(r, "scene", whole + per_file.get(r["file"], []))
        for path in corpus_plain() if "dxsdk9" in names else []:
            plain.append(report_plain(str(path), workdir))
    print_table(rows, plain, not args.no_commands)
    if args.failures:
        kinds = Counter()
        for r in rows + plain:
            for where, why in r["failures"]:
                print(f"  {r['file']} [{where}] {why}")
                kinds[why.split(" ")[0] if not why.startswith("CRASH") else why[:60]] += 1
            for command, whys in r.get("commands", {}).items():
                for why in whys:
                    print(f"  {r['file']} [{command}] {why[:2000]}")
        print("by kind:", ", ".join(f"{k} x{n}" for k, n in kinds.most_common()))
    tables = {}
    for name in names:
        table = tables[name] = unsupported_table([r for r in rows if r["corpus"] == name],
                                                 [r for r in plain if r["corpus"] == name])
        print(f"\n{name}: unsupported constructs (grouped from the diagnostics; corpus files and passes using each):")
        cw = max([len(w) for _, _, w, _, _ in table] + [9])
        print(f"  {'target':<6}  {'code':<8}  {'construct':<{cw}}  files  passes")
        for target, code, why, files, passes in table:
            print(f"  {target:<6}  {code:<8}  {why:<{cw}}  {files:>5}  "
                  f"{passes if target in ('330', '100es') else '':>6}")
        if not table:
            print("  none")
    print()
    for name in names:
        print(summary([r for r in rows if r["corpus"] == name], [r for r in plain if r["corpus"] == name], name,
                      not args.no_commands))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"effects": rows, "plain": plain, "scene": scenes, "unsupported": {
                name: [{"target": t, "code": c, "construct": w, "files": nf, "passes": np_}
                       for t, c, w, nf, np_ in table] for name, table in tables.items()}}, f, indent=1)
    return 0


def print_table(rows: list, plain: list, commands: bool) -> None:
    """The per-file table: load, linked/passes at 330, written on 100es, tracebacks per command column."""
    width = max(len(r["file"]) for r in rows + plain)
    heads = "".join(f"  {c:>{max(len(c), 3)}}" for c in COLUMNS) if commands else ""
    print(f"{'file':<{width}}  load  linked/passes  100es{heads}")
    for r in rows:
        cols = "".join(f"  {r['tracebacks'][c]:>{max(len(c), 3)}}" for c in COLUMNS) if commands else ""
        print(f"{r['file']:<{width}}  {'yes' if r['loads'] else 'NO':<4}  {r['linked']:>6}/{r['passes']:<6}  "
              f"{r['es100']:>5}{cols}")
    for r in plain:
        state = r.get("note") or (r["failures"][0][1][:60] if r["failures"] and not r["entries"] else "")
        print(f"{r['file']:<{width}}  plain {r['ok']:>5}/{r['entries']:<6} entries  {state}")


def summary(rows: list, plain: list, name: str, commands: bool) -> str:
    """`NAME: effects L/T load, passes P/Q link at 330 (E written on 100es[; plain ...]), tracebacks ...`."""
    loaded = sum(r["loads"] for r in rows)
    # a file that does not load still has its passes: count them from the source so Q stays the corpus's total
    total = sum(r["passes"] if r["loads"] else _count_passes(corpus_path(r["file"])) for r in rows)
    linked = sum(r["linked"] for r in rows)
    es = sum(r["es100"] for r in rows)
    pe = sum(r["entries"] for r in plain)
    po = sum(r["ok"] for r in plain)
    line = (f"{name}: effects {loaded}/{len(rows)} load, passes {linked}/{total} link at 330 ({es} written on 100es"
            + (f"; plain shader entries {po}/{pe} validate" if plain else "") + ")")
    if commands:
        tb = {c: sum(r["tracebacks"][c] for r in rows) for c in COLUMNS}
        line += f", tracebacks {sum(tb.values())} (" + ", ".join(f"{c} {n}" for c, n in tb.items()) + ")"
    return line


def _count_passes(path: str) -> int:
    """Passes of an effect that does not load, by counting `pass` blocks in its (unpreprocessed) text."""
    import re
    with open(path, encoding="utf-8", errors="replace") as f:
        text = re.sub(r"//[^\n]*|/\*.*?\*/", "", f.read(), flags=re.S)
    return len(re.findall(r"\bpass\b\s*\w*\s*(<[^>]*>)?\s*\{", text))


if __name__ == "__main__":
    sys.exit(main())
