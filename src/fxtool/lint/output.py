"""Lint output formats: text (with source line and caret), concise, json, sarif (2.1.0), github, statistics."""
from __future__ import annotations

import os
from collections import Counter

from ..diagnostics import SourceCache
from ..textcodec import printable
from . import registry

FORMATS = ("text", "concise", "json", "sarif", "github")
DOCS_URL = "https://github.com/fxtool/fxtool/blob/main/docs/rules/{code}.md"


def _name(code: str) -> str:
    r = registry.get(code)
    return r.name if r else ("input-error" if code.startswith("E") else code)


# Fix markers: `[*]` --fix applies the fix; `[~]` only --fix --unsafe-fixes does (it renames a name the host
# application looks up: a uniform, texture or sampler).
SAFE_MARK, UNSAFE_MARK = "[*]", "[~]"


def fix_mark(d, unsafe_fixes: bool = False) -> str:
    if d.fix is None:
        return ""
    return SAFE_MARK if d.fix.safe or unsafe_fixes else UNSAFE_MARK


def _head(d, color: bool, unsafe_fixes: bool = False) -> str:
    """`path:line:col: warning[CODE]: [*] message`, as the front end writes its errors (diagnostics.format_short)."""
    sp = d.span
    loc = f"{sp.file}:{sp.line}:{sp.col}:"
    mark = fix_mark(d, unsafe_fixes)
    mark = mark + " " if mark else ""
    if color:
        c = "31" if d.severity == "error" else "33"
        return f"\x1b[1m{loc}\x1b[0m \x1b[1;{c}m{d.severity}[{d.code}]\x1b[0m: {mark}{d.message}"
    return f"{loc} {d.severity}[{d.code}]: {mark}{d.message}"


def render_text(results, color: bool = False, show_source: bool = True, unsafe_fixes: bool = False) -> str:
    cache = SourceCache()
    for r in results:
        if r.text is not None:
            cache.add(r.path, r.text)
    out = []
    for r in results:
        for d in r.diagnostics:
            out.append(_head(d, color, unsafe_fixes))
            text = cache.line(d.span.file, d.span.line) if show_source else None
            if text is None:
                out.extend(_note_lines(d))
                continue
            text = text.replace("\t", " ")
            sp = d.span
            width = (sp.end_col - sp.col) if sp.end_line == sp.line else len(text) - sp.col + 1
            width = max(1, min(width, len(text) - sp.col + 1))
            gutter = f"{sp.line:>5} | "
            out.append(gutter + text)
            caret = "^" * width
            if color:
                caret = f"\x1b[1;31m{caret}\x1b[0m"
            out.append(" " * (len(gutter) + sp.col - 1) + caret)
            out.extend(_note_lines(d))
            out.append("")
    return "\n".join(out) + ("\n" if out and not out[-1] == "" else "")


def _note_lines(d) -> list:
    """`  note: path:line:col: message` per note, as the front end prints them (diagnostics.format_diagnostic)."""
    return [printable(f"  note: {sp.file}:{sp.line}:{sp.col}: {msg}") for sp, msg in d.notes]


def _plural(n: int, word: str) -> str:
    return f"{n} {word}{'s' if n != 1 else ''}"


def fix_counts(results, unsafe_fixes: bool = False) -> tuple:
    """(findings --fix fixes, findings only --fix --unsafe-fixes fixes)."""
    marks = Counter(fix_mark(d, unsafe_fixes) for r in results for d in r.diagnostics)
    return marks[SAFE_MARK], marks[UNSAFE_MARK]


def summary(results, fixed: int = 0, unsafe_fixes: bool = False) -> str:
    """What was found, errors and warnings counted apart, and what --fix (and --unsafe-fixes) would fix."""
    by = Counter(d.severity for r in results for d in r.diagnostics)
    n = sum(by.values())
    lines = []
    if fixed:
        lines.append(f"Fixed {_plural(fixed, 'finding')}.")
    if n:
        parts = [_plural(by[s], s) for s in ("error", "warning", "note") if by[s]]
        lines.append(f"Found {' and '.join(parts) if len(parts) < 3 else ', '.join(parts)}.")
        safe, unsafe = fix_counts(results, unsafe_fixes)
        if safe:
            lines.append(f"{SAFE_MARK} {safe} fixable with the `--fix` option.")
        if unsafe:
            lines.append(f"{UNSAFE_MARK} {unsafe} fixable with `--fix --unsafe-fixes` (they rename names the "
                         "application looks up: uniforms, textures, samplers).")
    elif not fixed:
        lines.append("All checks passed!")
    return "\n".join(lines) + "\n"


def render_concise(results, unsafe_fixes: bool = False) -> str:
    return "".join(_head(d, False, unsafe_fixes) + "\n" for r in results for d in r.diagnostics)


def _fix_json(d):
    if d.fix is None:
        return None
    return {"message": d.fix.message, "applicability": "safe" if d.fix.safe else "unsafe",
            "edits": [{"content": new, "location": {"row": sp.line, "column": sp.col},
                       "end_location": {"row": sp.end_line, "column": sp.end_col}} for sp, new in d.fix.edits]}


def _notes_json(d) -> list:
    """A diagnostic's notes (the include chain, the call a finding was reached through), where the text output
    prints `note:` lines."""
    return [{"message": msg, "filename": sp.file, "location": {"row": sp.line, "column": sp.col},
             "end_location": {"row": sp.end_line, "column": sp.end_col}} for sp, msg in d.notes]


def render_json(results) -> str:
    items = []
    for r in results:
        for d in r.diagnostics:
            sp = d.span
            items.append({
                "code": d.code, "name": _name(d.code), "message": d.message, "severity": d.severity,
                "filename": sp.file, "location": {"row": sp.line, "column": sp.col},
                "end_location": {"row": sp.end_line, "column": sp.end_col},
                "fix": _fix_json(d), "url": DOCS_URL.format(code=d.code) if registry.get(d.code) else None,
                "notes": _notes_json(d),
            })
    import json  # only the json and sarif formats need it (cold start)
    return json.dumps(items, indent=2) + "\n"


def _uri(path: str) -> str:
    p = path.replace(os.sep, "/")
    if os.path.isabs(path):
        return "file://" + p if p.startswith("/") else "file:///" + p
    return p


def sarif(results, version: str) -> dict:
    rules = registry.all_rules()
    used = sorted({d.code for r in results for d in r.diagnostics})
    rule_ids = [c for c in used if c in rules] + [c for c in used if c not in rules]
    index = {c: i for i, c in enumerate(rule_ids)}
    descriptors = []
    for c in rule_ids:
        rule = rules.get(c)
        if rule is not None:
            descriptors.append({"id": c, "name": rule.name, "shortDescription": {"text": rule.summary},
                                "fullDescription": {"text": rule.doc}, "helpUri": DOCS_URL.format(code=c),
                                "defaultConfiguration": {"level": "warning"},
                                "properties": {"category": rule.category}})
        else:
            descriptors.append({"id": c, "name": _name(c), "shortDescription": {"text": "input error"},
                                "defaultConfiguration": {"level": "error"}})
    out = []
    for r in results:
        for d in r.diagnostics:
            sp = d.span
            region = {"startLine": sp.line, "startColumn": sp.col}
            if sp.end_line >= sp.line:
                region["endLine"] = sp.end_line
                region["endColumn"] = max(sp.end_col, 1)
            res = {"ruleId": d.code, "ruleIndex": index[d.code],
                   "level": "error" if d.severity == "error" else "warning",
                   "message": {"text": d.message},
                   "locations": [{"physicalLocation": {"artifactLocation": {"uri": _uri(sp.file)},
                                                       "region": region}}]}
            if d.notes:
                res["relatedLocations"] = [
                    {"id": i, "message": {"text": msg}, "physicalLocation": {
                        "artifactLocation": {"uri": _uri(nsp.file)},
                        "region": {"startLine": max(nsp.line, 1), "startColumn": max(nsp.col, 1)}}}
                    for i, (nsp, msg) in enumerate(d.notes)]
            if d.fix is not None:
                res["fixes"] = [{"description": {"text": d.fix.message}, "artifactChanges": [
                    {"artifactLocation": {"uri": _uri(sp.file)}, "replacements": [
                        {"deletedRegion": {"startLine": e.line, "startColumn": e.col, "endLine": e.end_line,
                                           "endColumn": e.end_col}, "insertedContent": {"text": new}}
                        for e, new in d.fix.edits]}]}]
            out.append(res)
    return {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{"tool": {"driver": {"name": "fxtool", "version": version,
                                      "informationUri": "https://github.com/fxtool/fxtool", "rules": descriptors}},
                  "results": out}],
    }


def render_sarif(results, version: str) -> str:
    import json
    return json.dumps(sarif(results, version), indent=2) + "\n"


def _gh_escape(s: str, prop: bool = False) -> str:
    s = s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    if prop:
        s = s.replace(":", "%3A").replace(",", "%2C")
    return s


def render_github(results) -> str:
    out = []
    for r in results:
        for d in r.diagnostics:
            sp = d.span
            level = "error" if d.severity == "error" else "warning"
            props = (f"title={_gh_escape(f'fxtool ({d.code})', True)},file={_gh_escape(sp.file, True)},"
                     f"line={sp.line},col={sp.col},endLine={sp.end_line},endColumn={sp.end_col}")
            out.append(f"::{level} {props}::{_gh_escape(f'{sp.file}:{sp.line}:{sp.col}: {d.code} {d.message}')}")
    return "".join(x + "\n" for x in out)


def render_statistics(results, unsafe_fixes: bool = False) -> str:
    """Findings per code, most first: a header, the number --fix fixes (and --unsafe-fixes adds), a total."""
    counts = Counter(d.code for r in results for d in r.diagnostics)
    safe = Counter(d.code for r in results for d in r.diagnostics if fix_mark(d, unsafe_fixes) == SAFE_MARK)
    unsafe = Counter(d.code for r in results for d in r.diagnostics if fix_mark(d, unsafe_fixes) == UNSAFE_MARK)
    rows = [("count", "code", "fixable", "unsafe", "rule")]
    for code, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])):
        rows.append((str(n), code, str(safe[code] or ""), str(unsafe[code] or ""), _name(code)))
    rows.append((str(sum(counts.values())), "total", str(sum(safe.values())), str(sum(unsafe.values())), ""))
    widths = [max(len(r[i]) for r in rows) for i in range(4)]

    def line(r):
        return "  ".join([r[0].rjust(widths[0]), r[1].ljust(widths[1]), r[2].rjust(widths[2]),
                          r[3].rjust(widths[3]), r[4]]).rstrip()
    out = [line(rows[0])] + [line(r) for r in rows[1:-1]] + ["-" * len(line(rows[0])), line(rows[-1])]
    out.append(f"fixable: {SAFE_MARK} with --fix; unsafe: {UNSAFE_MARK} only with --fix --unsafe-fixes "
               "(renames of names the application looks up)")
    return "".join(x + "\n" for x in out)
