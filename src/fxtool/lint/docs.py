"""Writes docs/rules/ (a page per rule and an index) from the rule modules' docstrings: `python -m fxtool.lint.docs`."""
from __future__ import annotations

import os
import sys


def pages() -> dict:
    """file name -> markdown text for every rule page and the index."""
    from . import registry
    from .command_rule import _cap, render_doc
    rules = registry.all_rules()
    out = {f"{code}.md": render_doc(r) for code, r in rules.items()}
    lines = ["# fxtool lint rules", "",
             "Codes: `N` naming (the seed's convention), `S` space data flow, `C` correctness, `H` numerical "
             "hazards (value-range analysis). `[*]`: a safe fix is available (`fxtool lint --fix`).", "",
             "Generated from the rule modules (`python -m fxtool.lint.docs docs/rules`); "
             "`fxtool rule CODE` prints the same page.", "",
             "| Code | Name | Fix | Summary |", "|---|---|---|---|"]
    for code, r in rules.items():
        lines.append(f"| [{code}]({code}.md) | {r.name} | {'[*]' if r.fixable else ''} | "
                     f"{r.summary.replace('|', '/')} |")
    out["README.md"] = "\n".join(lines) + "\n"
    return out


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    folder = argv[0] if argv else os.path.join("docs", "rules")
    os.makedirs(folder, exist_ok=True)
    for name, text in pages().items():
        with open(os.path.join(folder, name), "w", encoding="utf-8") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
