"""Lint output formats: text (with source line and caret), concise, json, sarif (2.1.0), github, statistics."""
from __future__ import annotations

import os
from collections import Counter

from ..diagnostics import SourceCache
from . import registry

FORMATS = ("text", "concise", "json", "sarif", "github")
DOCS_URL = "https://github.com/fxtool/fxtool/blob/main/docs/rules/{code}.md"


def _name(code: str) -> str:
    r = registry.get(code)
    return r.name if r else ("input-error" if code.startswith("E") else code)


def _head(d, color: bool) -> str:
    sp = d.span
    loc = f"{sp.file}:{sp.line}:{sp.col}:"
    code = d.code
    fix = " [*]" if d.fix is not None else ""
    if color:
        c = "31" if d.severity == "error" else "33"
        return f"\x1b[1m{loc}\x1b[0m \x1b[1;{c}m{code}\x1b[0m{fix} {d.message}"
    return f"{loc} {code}{fix} {d.message}"


def render_text(results, color: bool = False, show_source: bool = True) -> str:
    cache = SourceCache()
    for r in results:
        if r.text is not None:
            cache.add(r.path, r.text)
    out = []
    for r in results:
        for d in r.diagnostics:
            out.append(_head(d, color))
            if not show_source:
                continue
            text = cache.line(d.span.file, d.span.line)
            if text is None:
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
            out.append("")
    return "\n".join(out) + ("\n" if out and not out[-1] == "" else "")


def summary(results, fixed: int = 0) -> str:
    n = sum(len(r.diagnostics) for r in results)
    fixable = sum(1 for r in results for d in r.diagnostics if d.fix is not None)
    lines = []
    if fixed:
        lines.append(f"Fixed {fixed} error{'s' if fixed != 1 else ''}.")
    if n:
        lines.append(f"Found {n} error{'s' if n != 1 else ''}.")
        if fixable:
            lines.append(f"[*] {fixable} fixable with the `--fix` option.")
    elif not fixed:
        lines.append("All checks passed!")
    return "\n".join(lines) + "\n"


def render_concise(results) -> str:
    return "".join(_head(d, False) + "\n" for r in results for d in r.diagnostics)


def _fix_json(d):
    if d.fix is None:
        return None
    return {"message": d.fix.message, "applicability": "safe" if d.fix.safe else "unsafe",
            "edits": [{"content": new, "location": {"row": sp.line, "column": sp.col},
                       "end_location": {"row": sp.end_line, "column": sp.end_col}} for sp, new in d.fix.edits]}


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


def render_statistics(results) -> str:
    counts = Counter(d.code for r in results for d in r.diagnostics)
    fixable = {d.code for r in results for d in r.diagnostics if d.fix is not None}
    lines = []
    width = max((len(str(n)) for n in counts.values()), default=1)
    for code, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])):
        lines.append(f"{n:>{width}}\t{code}\t{'[*] ' if code in fixable else '    '}{_name(code)}")
    return "".join(x + "\n" for x in lines)
