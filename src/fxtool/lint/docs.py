"""Writes docs/rules/ (a page per rule and an index) from the rule modules' docstrings: `python -m fxtool.lint.docs`."""
from __future__ import annotations

import os
import sys


def pages() -> dict:
    """file name -> markdown text for every rule page and the index."""
    from . import registry
    rules = registry.all_rules()
    out = {f"{code}.md": render_doc(r) for code, r in rules.items()}
    lines = ["# fxtool lint rules", "",
             "Codes: `N` naming (the seed's convention), `S` space data flow, `C` correctness, `H` numerical "
             "hazards (value-range analysis). `[*]`: the rule has a fix (`fxtool lint --fix`); its page says when "
             "the fix is unsafe (marked `[~]` in the output, applied only with `--unsafe-fixes`).", "",
             "Generated from the rule modules (`python -m fxtool.lint.docs docs/rules`); "
             "`fxtool rule CODE` prints the same page.", "",
             "| Code | Name | Fix | Summary |", "|---|---|---|---|"]
    for code, r in rules.items():
        lines.append(f"| [{code}]({code}.md) | {r.name} | {'[*]' if r.fixable else ''} | "
                     f"{r.summary.replace('|', '/')} |")
    lines += ["", USAGE.strip()]
    out["README.md"] = "\n".join(lines) + "\n"
    return out


USAGE = """
## Usage

    fxtool lint [PATH ...] [--output-format text|concise|json|sarif|github] [--statistics] [-q/--quiet]
                [--select CODES] [--ignore CODES] [--extend-select CODES] [--fix | --diff] [--unsafe-fixes]
                [--add-noqa] [--watch] [--exclude PATTERNS] [--extend-exclude PATTERNS] [--config FILE]

Each finding reads `path:line:col: warning[CODE]: message` (errors in the source: `error[E...]`), as the front
end writes its errors, followed by its notes (`note: path:line:col: included from ...`); `json` (ruff's layout)
gives them as `notes`, `sarif` as `relatedLocations`. `[*]` before the message: `--fix` fixes it; `[~]`: only
`--fix --unsafe-fixes` does, as the fix renames a name the host application looks up (a uniform, texture or
sampler; see each rule's page).
`--statistics` counts the findings per rule, with those fixable and a total. `--add-noqa` writes
`// noqa: CODES` on every line with a finding, so that a team adopting the rules on existing code fails only
on new findings (errors cannot be suppressed and keep theirs). Both write a file back in the encoding it was
read in (a Windows-1252 file stays Windows-1252, a BOM and CRLF line endings stay), atomically, and leave a file
that changed since it was read alone. `--watch` lints again whenever a linted file
or one of its includes changes (polling twice a second; Ctrl-C stops, exit 130); linting a file in its own
process (one file, or `-j 1`) it keeps the last runs' parse and lowering, as the language server does, so that
after an edit inside a function only that body is parsed and lowered again (the findings are those of a fresh
run). On a terminal a progress
line (files done, rate, time left; a single long file's phase after a second) goes to standard error;
`--quiet` prints the findings only. A folder with no effect files gives a warning.

Folders are walked for `*.fx`, `*.fxh`, `*.hlsl`. Exit status, as ruff's: 0 clean, 1 any finding (errors in the
source included), 2 only for an unreadable file (missing, a directory, invalid UTF-8, NUL bytes), a bad
configuration or a usage error. Selectors are `ALL`, a category letter, a prefix (`C0`) or a code; the most
specific one wins, and the command line applies over the configuration.

## Files with errors

A file being edited usually has an error; the linter reports it and lints the rest. Errors in the source are
findings with their `E` code (see [diagnostics](../diagnostics.md)), listed with the rules' findings, never
suppressed by `noqa`, and counted for exit status 1; `fxtool lint -` (editor mode) gives all of them.

- A semantic error (an undeclared name, a type mismatch) gives its expression an error type: nothing that
  depends on it is reported again, and the rules that need types skip only that expression. What the
  expression reads still counts as read (no unused-variable findings from it).
- A syntax error costs the top-level declaration it is in: that declaration's text is blanked and the rest
  parsed again (up to 50 errors). A declaration ends at a `;` or a closing `}` at brace depth 0; a line that
  starts in column 1 with a declaration's first words (`technique`, `struct`, `float4 f(`) starts the next
  one, and the indented lines after a stray `}` stay with the declaration they came from. Uses of what the
  lost declaration declared are not reported as undeclared, and the usage rules (C001, C002, C004) stay quiet
  about the names it mentions.
- A preprocessor error (a missing `#include`) stops the file: it is the only finding.

`--fix` applies fixes to a file with errors too, as long as the fixed text has the same errors. The library
(`fxtool.load`, `fxtool.loads`) still raises `FxError` on any error; `fxtool.loads(..., recover=True)` is the
lint mode, with the errors in `effect.errors`.

## Hazards through calls

The `H` rules follow value ranges into user functions: at every call whose arguments have known ranges (unit
vectors from `normalize`, `saturate`d factors, constants), the callee is analysed again with its parameters
bound to them, up to 4 nested calls. A hazard that only such a call makes reachable is reported at the
helper's line and names the call (`..., reachable through the call 'plane_dir(normal_world, light_world)' at
line 35`, with a note per call of the chain; `(and N other calls)` when several reach it). A caller's guard
travels with the arguments when it is a condition on `dot(a, b)` of two locals or parameters, directly or
through a local initialised with it (`float c = dot(n, l); if (c < 0.99) ...`), and holds until either
vector is written.

## Configuration

The nearest `fxtool.toml` (keys at the top level or under `[lint]`) or `pyproject.toml` with
`[tool.fxtool.lint]`, searched upward from each linted file:

```toml
[tool.fxtool.lint]
select = ["ALL"]                 # default
ignore = ["N004"]
extend-select = []
per-file-ignores = { "legacy/*.fx" = ["N"] }
exclude = ["vendor/", "*.gen.fx"]          # gitignore-style, relative to the config file
spaces = ["object", "world", "view", "clip", "tangent", "screen", "texture"]
extend-vector-stems = ["ray"]              # or vector-stems = [...] to replace the default stems
encoding = "auto"                          # or "utf-8", "cp1252" (--encoding wins)
```

## Suppression

`// noqa: CODE, CODE` (or a bare `// noqa`) at the end of the line a finding starts on; `// fxtool: noqa`
(optionally `: CODES`) anywhere in a file for the whole file. Suppressions that match nothing are reported
as C100.

## pre-commit

```yaml
- repo: <this repository>
  rev: <tag>
  hooks:
    - id: fxtool-lint        # or fxtool-lint-fix to apply the safe fixes
```
"""


def render_doc(r) -> str:
    """The rule's markdown page: title, fix availability, then the module docstring's sections."""
    body = r.doc.split("\n", 1)[1].strip() if "\n" in r.doc else ""
    fix = "Fix is always available." if r.fixable else "Fix is not available."
    if r.fixable and r.fix_safety:
        fix = "Fix is sometimes available. " + r.fix_safety
    return f"# {r.name} ({r.code})\n\n{r.summary}\n\nCategory: {r.category}. {fix}\n\n{body}\n"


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
