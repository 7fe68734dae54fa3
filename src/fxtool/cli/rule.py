"""`fxtool rule CODE` prints a lint rule's documentation; `fxtool rule --all` lists every rule."""
from __future__ import annotations

import sys


def add_arguments(p) -> None:
    from .common import add_output_format
    p.add_argument("code", nargs="?", metavar="CODE", help="rule code, e.g. N002")
    p.add_argument("--all", action="store_true", help="list every rule with its summary")
    add_output_format(p, ("text", "json"))


def run(args) -> int:
    import json
    from ..lint import registry
    from ..lint.docs import render_doc
    rules = registry.all_rules()
    if args.all:
        if args.output_format == "json":
            sys.stdout.write(json.dumps([{"code": r.code, "name": r.name, "category": r.category,
                                          "fixable": r.fixable, "summary": r.summary} for r in rules.values()],
                                        indent=2) + "\n")
        else:
            for r in rules.values():
                sys.stdout.write(f"{r.code}  {r.name:<26} {'[*]' if r.fixable else '   '} "
                                 f"{r.summary}\n")
        return 0
    if not args.code:
        sys.stderr.write("fxtool rule: error: give a rule CODE or --all\n")
        return 2
    r = rules.get(args.code.upper())
    if r is None:
        sys.stderr.write(f"fxtool rule: error: unknown rule '{args.code}' (see `fxtool rule --all`)\n")
        return 2
    if args.output_format == "json":
        sys.stdout.write(json.dumps({"code": r.code, "name": r.name, "category": r.category,
                                     "fixable": r.fixable, "fix_safety": r.fix_safety or None,
                                     "summary": r.summary, "doc": r.doc}, indent=2) + "\n")
    else:
        sys.stdout.write(render_doc(r))
    return 0
