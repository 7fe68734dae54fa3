"""Runs the selected rules on a file: loading, per-file ignores, `// noqa` suppression, fixes and atomic writes."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, FxError, Span
from . import registry
from .context import Context
from ..codes import E_INTERNAL, E_NESTING

_NOQA = re.compile(r"//\s*noqa(?::\s*(?P<codes>[A-Za-z]+[0-9]+(?:[\s,]+[A-Za-z]+[0-9]+)*))?", re.IGNORECASE)
_FILE_NOQA = re.compile(r"//\s*fxtool:\s*noqa(?::\s*(?P<codes>[A-Za-z]+[0-9]+(?:[\s,]+[A-Za-z]+[0-9]+)*))?",
                        re.IGNORECASE)
UNUSED_NOQA = "C100"


@dataclass
class Options:
    select: list = field(default_factory=list)  # from the command line; empty = from config
    ignore: list = field(default_factory=list)
    extend_select: list = field(default_factory=list)
    defines: dict = field(default_factory=dict)
    include_dirs: list = field(default_factory=list)
    encoding: str | None = None  # --encoding; None: the configuration's `encoding`
    unsafe_fixes: bool = False  # --unsafe-fixes: --fix and --diff apply unsafe fixes too


def encoding_for(cfg, opts: Options) -> str:
    """How a file is decoded: the command line's --encoding, else the configuration's (source.decode_source)."""
    return opts.encoding or getattr(cfg, "encoding", None) or "auto"


@dataclass
class FileResult:
    path: str
    diagnostics: list  # list[Diagnostic], sorted
    failed: bool = False  # unreadable, or a rule failed internally (errors in the source are findings)
    text: str | None = None  # source text (for fixes)
    fixed: int = 0
    sources: list = field(default_factory=list)  # every file read: the file and its includes (--watch)


@dataclass
class Noqa:
    line: int
    col: int
    codes: list | None  # None = every code
    used: set = field(default_factory=set)
    file_wide: bool = False


def parse_noqa(text: str) -> list:
    """`// noqa`, `// noqa: C003, N001` per line and `// fxtool: noqa[: CODES]` for the whole file."""
    out = []
    for i, line in enumerate(text.splitlines(), 1):
        if "noqa" not in line.lower():
            continue
        m = _FILE_NOQA.search(line)
        if m:
            codes = re.split(r"[\s,]+", m.group("codes").upper()) if m.group("codes") else None
            out.append(Noqa(i, m.start() + 1, codes, file_wide=True))
            continue
        m = _NOQA.search(line)
        if m:
            codes = re.split(r"[\s,]+", m.group("codes").upper()) if m.group("codes") else None
            out.append(Noqa(i, m.start() + 1, codes))
    return out


def enabled_codes(cfg, opts: Options, path: str) -> set:
    """Configuration first, then the command line over it (its --select replaces the configured one),
    then the per-file ignores."""
    codes = list(registry.all_rules())
    if opts.select:
        base = registry.select(codes, opts.select, opts.ignore, opts.extend_select)
    else:
        base = registry.select(codes, cfg.select, cfg.ignore, cfg.extend_select)
        add = registry.select(codes, [], opts.ignore, opts.extend_select)
        drop = {c for c in codes if any(registry.matches(c, s) for s in opts.ignore)} - add
        base = (base | add) - drop
    per_file = cfg.ignored_for(path)
    return {c for c in base if not any(registry.matches(c, s) for s in per_file)}


def run_rules(effect, path: str, cfg, codes: set, ctx: Context | None = None) -> list:
    ctx = ctx or Context(effect, path, cfg)
    out = []
    for code, rule in registry.all_rules().items():
        if code not in codes or code == UNUSED_NOQA:
            continue
        try:
            found = [d for d in rule.check(ctx) if ctx.in_file(d.span)]
        except RecursionError:
            raise
        except Exception as e:  # a rule bug must not become a traceback; report it as an input-level error
            found = [Diagnostic(E_INTERNAL, f"internal error in rule {code} ({type(e).__name__}: {e}); "
                                          "please report it", Span(path, 1, 1), "error")]
        out.extend(found)
    return out


def read_text(path: str, encoding: str = "auto") -> str:
    from ..source import read_source
    return read_source(path, encoding)


def lint_text(text: str, path: str, cfg, opts: Options, fs=None, loaded: list | None = None,
              load=None) -> FileResult:
    """Lint source text that belongs to `path`. Errors in it are findings (ruff's way): the front end lowers
    past them (`recover=True`) and every rule runs on what could be lowered; only an internal error marks
    the result failed. `fs`: where includes are read from (front.includefs; the language server's open buffers);
    `loaded`: a list the model is appended to, then the rules' Context of it with the analyses they ran (the
    language server keeps both); `load`: what loads the model, called as `fxtool.loads` is in lint mode (the
    language server's loads from its cached parses)."""
    codes = enabled_codes(cfg, opts, path)
    try:
        effect = _load(text, path, _with_sources(cfg, opts), encoding_for(cfg, opts), fs, load)
        ctx = Context(effect, path, cfg)
        if loaded is not None:
            loaded += [effect, ctx]
    except FxError as e:  # the preprocessor failed, or no declaration parsed: nothing to run the rules on
        return FileResult(path, list(e.diagnostics), text=text)
    except RecursionError:
        return FileResult(path, [Diagnostic(E_NESTING, "input nested too deeply", Span(path, 1, 1))], text=text)
    try:
        diags = run_rules(effect, path, cfg, codes, ctx)
    except RecursionError:
        return FileResult(path, effect.errors + [Diagnostic(E_NESTING, "input nested too deeply", Span(path, 1, 1))],
                          text=text)
    failed = any(d.code == E_INTERNAL for d in diags)
    diags = suppress(diags, text, path, codes) + effect.errors  # errors cannot be suppressed with noqa
    diags.sort(key=lambda d: (d.span.file != path, d.span.line, d.span.col, d.code))
    return FileResult(path, diags, failed=failed, text=text, sources=sorted(effect.files or {}))


def _load(text: str, path: str, opts: Options, encoding: str = "auto", fs=None, load=None):
    if load is None:
        from .. import loads as load
    return load(text, path, opts.defines, opts.include_dirs, recover=True, encoding=encoding, fs=fs)


def _with_sources(cfg, opts: Options) -> Options:
    """`opts` with the configuration's `include` / `defines` before the command line's (config.with_sources)."""
    from dataclasses import replace
    from .config import with_sources
    defines, include_dirs = with_sources(cfg, opts.defines, opts.include_dirs)
    return replace(opts, defines=defines, include_dirs=include_dirs)


def suppress(diags: list, text: str, path: str, codes: set) -> list:
    noqas = parse_noqa(text)
    if not noqas:
        return diags
    by_line: dict = {}
    file_wide = [n for n in noqas if n.file_wide]
    for n in noqas:
        if not n.file_wide:
            by_line.setdefault(n.line, []).append(n)
    kept = []
    for d in diags:
        hit = None
        for n in file_wide + by_line.get(d.span.line, []):
            if n.codes is None or d.code in n.codes:
                hit = n
                break
        if hit is None:
            kept.append(d)
        else:
            hit.used.add(d.code)
    if UNUSED_NOQA in codes:
        for n in noqas:
            if n.codes is None:
                if not n.used and not n.file_wide:
                    kept.append(Diagnostic(UNUSED_NOQA, "unused 'noqa' directive (nothing to suppress)",
                                           Span(path, n.line, n.col), "warning"))
                continue
            unused = [c for c in n.codes if c not in n.used]
            # a code that is not enabled here cannot be matched: that suppression is unused too
            if unused:
                what = "non-enabled or unused" if any(c not in codes for c in unused) else "unused"
                kept.append(Diagnostic(UNUSED_NOQA, f"{what} 'noqa' code{'s' if len(unused) > 1 else ''}: "
                                                    f"{', '.join(unused)}", Span(path, n.line, n.col), "warning"))
    return kept


def lint_file(path: str, cfg, opts: Options, load=None) -> FileResult:
    """Lint the file at `path` (`load`: as lint_text's)."""
    try:
        text = read_text(path, encoding_for(cfg, opts))
    except FxError as e:
        return FileResult(path, list(e.diagnostics), failed=True)
    return lint_text(text, path, cfg, opts, load=load)


# ---------------------------------------------------------------------------- fixes
def _offsets(text: str) -> list:
    starts = [0]
    for i, ch in enumerate(text):
        if ch == "\n":
            starts.append(i + 1)
    return starts


def apply_fixes(text: str, fixes) -> tuple:
    """Apply non-overlapping fix edits (earliest fix wins on overlap). Returns (new text, number applied)."""
    starts = _offsets(text)

    def off(line, col):
        return starts[line - 1] + col - 1 if 1 <= line <= len(starts) else None

    taken: list = []
    chosen: list = []
    introduced: set = set()
    applied = 0
    for fix in fixes:
        edits = []
        ok = True
        for sp, new in fix.edits:
            a, b = off(sp.line, sp.col), off(sp.end_line, sp.end_col)
            if a is None or b is None or b < a or b > len(text):
                ok = False
                break
            edits.append((a, b, new))
        if not ok or any(a < tb and ta < b for a, b, _ in edits for ta, tb in taken):
            continue
        # two renames to the same new name (`mvp` and `wvp` both to object_to_clip) would collide
        if any(new in introduced for _, _, new in edits):
            continue
        introduced.update(new for _, _, new in edits)
        taken.extend((a, b) for a, b, _ in edits)
        chosen.extend(edits)
        applied += 1
    out = text
    for a, b, new in sorted(chosen, reverse=True):
        out = out[:a] + new + out[b:]
    return out, applied


def applicable_fixes(diags, opts: Options) -> list:
    """The fixes of `diags` that --fix applies: the safe ones, and the unsafe ones with --unsafe-fixes."""
    return [d.fix for d in diags if d.fix is not None and (d.fix.safe or opts.unsafe_fixes)]


def fix_text(text: str, path: str, cfg, opts: Options, max_rounds: int = 5) -> tuple:
    """Repeatedly lint and apply fixes (the safe ones; unsafe ones too with opts.unsafe_fixes) until none apply.
    Returns (text, number of fixes applied). A round whose result has other front-end errors than its input is
    discarded."""
    text, total, _ = fix_result(text, path, cfg, opts, max_rounds)
    return text, total


def fix_result(text: str, path: str, cfg, opts: Options, max_rounds: int = 5, res: FileResult | None = None):
    """fix_text, and the lint result of the text it returns: (text, fixes applied, FileResult). Each round lints
    once; `res` is the result of linting `text` where the caller has it."""
    total = 0
    res = res if res is not None else lint_text(text, path, cfg, opts)
    for _ in range(max_rounds):
        fixes = applicable_fixes(res.diagnostics, opts)
        if res.failed or not fixes:
            break
        new, n = apply_fixes(text, fixes)
        if n == 0 or new == text:
            break
        after = lint_text(new, path, cfg, opts)
        if after.failed or _front_end_errors(after) != _front_end_errors(res):
            break
        text, total, res = new, total + n, after
    return text, total, res


def _front_end_errors(res: FileResult) -> list:
    """The findings of a result that are not a rule's (the front end's errors), as sorted (code, message)."""
    return sorted((d.code, d.message) for d in res.diagnostics if registry.get(d.code) is None)


def add_noqa(text: str, path: str, diags) -> tuple:
    """`// noqa: CODES` at the end of each line with a rule finding of this file (merged into a `// noqa:` that
    is there): (new text, number of lines changed). Errors cannot be suppressed and keep their findings; a line
    ending in `\\` (a macro continued) is left alone."""
    codes_by_line: dict = {}
    for d in diags:
        if d.span.file == path and registry.get(d.code) is not None and d.code != UNUSED_NOQA:
            codes_by_line.setdefault(d.span.line, []).append(d.code)
    if not codes_by_line:
        return text, 0
    lines = text.splitlines(True)
    changed = 0
    for n, codes in sorted(codes_by_line.items()):
        if not 1 <= n <= len(lines):
            continue
        line = lines[n - 1]
        body = line.rstrip("\r\n")
        ending = line[len(body):]
        if body.rstrip().endswith("\\"):
            continue
        m = _NOQA.search(body)
        if m and m.group("codes") is None:
            continue  # a bare `// noqa` suppresses everything already
        if m:
            have = re.split(r"[\s,]+", m.group("codes").upper())
            new = have + [c for c in dict.fromkeys(codes) if c not in have]
            body = body[:m.start()] + "// noqa: " + ", ".join(new) + body[m.end():]
        else:
            body = body.rstrip() + "  // noqa: " + ", ".join(sorted(dict.fromkeys(codes)))
        lines[n - 1] = body + ending
        changed += 1
    return "".join(lines), changed


def unified_diff(path: str, old: str, new: str) -> str:
    import difflib
    return "".join(difflib.unified_diff(old.splitlines(True), new.splitlines(True), path, path))
