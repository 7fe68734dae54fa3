"""C preprocessor front for effect files: runs pcpp and maps every position of its output back to the original file, line and column."""
from __future__ import annotations

import bisect
import copy
import os
import re
from dataclasses import dataclass, field

from ..diagnostics import Diagnostic, FxError, Span, error

# Include search (documented decision):
#   #include "x"  -> the including file's folder, then each -I dir;
#   #include <x>  -> each -I dir, then the including file's folder (fxc's include handler treats both alike,
#                    so effect libraries use either spelling).
# A path may never resolve (after `..` and symlinks) outside the main file's folder and the -I dirs;
# absolute paths are refused. For in-memory source ("<string>") the main folder is the current directory.

_DIRECTIVE_LINE = re.compile(r"^[ \t\f\v]*#", re.M)
# Strings first so a "/*" inside one is not a comment; group 1 is an unterminated block comment.
_COMMENT_SCAN = re.compile(r'"(?:\\.|[^"\\\n])*"|//[^\n]*|/\*.*?\*/|(/\*)', re.S)
_MACRO_NAME = re.compile(r"[A-Za-z_]\w*(\([^()]*\))?\Z")
_WIN_DRIVE = re.compile(r"[A-Za-z]:")
# HLSL compilers do not replace trigraphs but pcpp does; this same-length stand-in for the second '?' of
# every "??" keeps them (and every column) intact, and is turned back into '?' on output.
_QQ = "\uffff"
_MAX_INCLUDE_DEPTH = 64
_IDENT = re.compile(r"[A-Za-z_]\w*")
_DYNAMIC = ("__LINE__", "__COUNTER__")  # expanded by pcpp without being in its macro table
_RAW = "FX_PLAIN_LINE"  # token type of a plain line handed to pcpp whole
_BREAK = "FX_INCLUDE_EDGE"  # token type our #include yields around a file, so output lines never mix
_NO_NAME = "__fxtool_no_macro_name__"  # stand-in argument of an empty #define
_PP_CLASS = None
_LexToken = None


class _Pos(int):
    """A physical line number that also carries its token's column.

    pcpp copies `lineno` (only) onto every token a macro expansion produces, so riding on it is what lets
    expanded tokens keep the column of the macro use site."""

    def __new__(cls, line: int, col: int):
        self = int.__new__(cls, line)
        self.col = col
        return self


class _LineMap:
    """(source index, physical line) -> (name shown in diagnostics, line), honouring #line directives."""

    def __init__(self):
        self.names: list[str] = []
        self.remaps: list[dict] = []  # per source: end line of a #line directive -> (new line, new name)
        self._sorted: dict[int, list] = {}

    def add_line_directive(self, src: int, end_phys: int, line: int, name: str) -> None:
        self.remaps[src][end_phys] = (line, name)
        self._sorted.pop(src, None)

    def map(self, src: int, phys: int) -> tuple[str, int]:
        remap = self.remaps[src]
        if remap:
            keys = self._sorted.get(src)
            if keys is None:
                keys = self._sorted[src] = sorted(remap)
            i = bisect.bisect_left(keys, phys) - 1  # last directive that ends before this line
            if i >= 0:
                line, name = remap[keys[i]]
                return name, max(1, line + (phys - keys[i] - 1))  # `#line 0` must not make line 0
        return self.names[src], phys


@dataclass
class Preprocessed:
    text: str                 # preprocessed text handed to the parser
    files: dict[str, str]     # every file read (name as shown in diagnostics -> original text), for carets
    pragmas: list[tuple[Span, str]]  # each #pragma line's text after 'pragma', in order (#pragma once excluded)
    # Line table: per output line its home (source index, physical line); anchors where columns diverge.
    # Empty homes = identity mapping (the fast path).
    _homes: list = field(default_factory=list, repr=False)
    _anchors: dict = field(default_factory=dict, repr=False)  # out line -> ([out cols], [(src, phys, col, width)])
    _map: _LineMap | None = field(default=None, repr=False)
    _name: str = field(default="", repr=False)
    _text_lines: list | None = field(default=None, repr=False)

    def _where(self, line: int, col: int) -> tuple[str, int, int, int]:
        """(file, line, col, width): width is 1 for a real character, the macro name's length inside an expansion."""
        if not self._homes:
            return (self._name or next(iter(self.files), "<string>")), line, col, 1
        homes = self._homes
        extra = 0
        if line < 1:
            line = 1
        elif line > len(homes):
            extra, line = line - len(homes), len(homes)
        src, phys = homes[line - 1]
        width = 1
        anchors = self._anchors.get(line)
        if anchors:
            cols, targets = anchors
            i = bisect.bisect_right(cols, col) - 1
            if i >= 0:
                src, phys, tcol, twidth = targets[i]
                if twidth:  # inside a macro expansion: everything maps to the use site
                    col, width = tcol, twidth
                else:
                    col = tcol + (col - cols[i])
        name, mline = self._map.map(src, phys)
        return name, mline + extra, col, width

    def locate(self, line: int, col: int) -> tuple[str, int, int]:
        """Map a 1-based (line, col) in `text` to (file, line, col) in the original source."""
        name, mline, mcol, _ = self._where(line, col)
        return name, mline, mcol

    def span(self, line: int, col: int, end_line: int = 0, end_col: int = 0) -> Span:
        """Map a span of `text` (end exclusive) to a diagnostics.Span in the original source."""
        name, sl, sc, sw = self._where(line, col)
        if not end_line or (end_line, end_col) <= (line, col):
            return Span(name, sl, sc, sl, sc + sw)
        if end_col > 1:  # map the last character, then step past it
            last = self._where(end_line, end_col - 1)
        else:
            if self._text_lines is None:
                self._text_lines = self.text.split("\n")
            prev = self._text_lines[end_line - 2] if 2 <= end_line <= len(self._text_lines) + 1 else ""
            last = self._where(end_line - 1, max(1, len(prev)))
        lname, ll, lc, lw = last
        if lname != name or (ll, lc) < (sl, sc):
            return Span(name, sl, sc, sl, sc + sw)
        return Span(name, sl, sc, ll, lc + lw)


def preprocess(source: str, filename: str = "<string>", defines: dict[str, str] | None = None,
               include_dirs: list[str] | None = None) -> Preprocessed:
    """Preprocess effect source; raise FxError with diagnostics (never print, never leak a traceback)."""
    if not defines and not _DIRECTIVE_LINE.search(source):
        # Fast path: nothing for a preprocessor to do, so pcpp is not even imported (CLI cold start).
        bad = _unterminated_comment(source)
        if bad:
            raise error("E0104", "unterminated /* comment", Span(filename, bad[0], bad[1], bad[0], bad[1] + 2))
        return Preprocessed(source, {filename: source}, [], _name=filename)
    return _Run(source, filename, dict(defines or {}), list(include_dirs or [])).run()


def _unterminated_comment(text: str):
    """(line, col) of an unterminated /* comment, counting lines as pcpp does, or None."""
    if "/*" not in text:
        return None
    joined = "\n".join(text.splitlines())  # pcpp's line breaks; columns are unchanged
    for m in _COMMENT_SCAN.finditer(joined):
        if m.group(1):
            off = m.start(1)
            return joined.count("\n", 0, off) + 1, off - (joined.rfind("\n", 0, off) + 1) + 1
    return None


def _inside(path: str, root: str) -> bool:
    return path == root or path.startswith(root.rstrip(os.sep) + os.sep)


class _Run:
    """State of one preprocess() call: sources seen, diagnostics, and the output being built."""

    def __init__(self, source, filename, defines, include_dirs):
        self.source, self.filename, self.defines = source, filename, defines
        self.map = _LineMap()
        self.index: dict[str, int] = {}      # pcpp source key (real path) -> source index
        self.texts: list[str] = []
        self.dirs: list[tuple[str, str]] = []  # per source: (real folder, folder as shown)
        self.files: dict[str, str] = {}
        self.pragmas_raw: list = []
        self.diags_raw: list = []            # (code, message, raw position)
        self.stack: list[str] = []           # real paths of files being included, outermost first
        if filename.startswith("<"):
            self.main_key, main_dir, main_disp = filename, os.path.realpath(os.getcwd()), ""
        else:
            self.main_key = os.path.realpath(filename)
            main_dir, main_disp = os.path.dirname(self.main_key), os.path.dirname(filename)
        self.idirs = [(os.path.realpath(d), d) for d in include_dirs]
        self.roots = [main_dir] + [r for r, _ in self.idirs]
        self.main = self.add_source(self.main_key, filename, source, (main_dir, main_disp))
        self.stack.append(self.main_key)

    def add_source(self, key, shown, text, dirs) -> int:
        if key in self.index:
            return self.index[key]
        self.index[key] = idx = len(self.texts)
        self.texts.append(text)
        self.dirs.append(dirs)
        self.map.names.append(shown)
        self.map.remaps.append({})
        self.files.setdefault(shown, text)
        return idx

    # -- diagnostics -------------------------------------------------------------------------------

    def error(self, code, message, src, line, col, end_line=0, end_col=0):
        self.diags_raw.append((code, message, (src, line, col, end_line, end_col)))

    def span_of(self, raw) -> Span:
        src, line, col, end_line, end_col = raw
        name, mline = self.map.map(src, line)
        if end_line and (end_line, end_col) > (line, col):
            ename, eline = self.map.map(src, end_line)
            if ename == name:
                return Span(name, mline, col, eline, end_col)
        return Span(name, mline, col)

    def first_nonblank(self, src, line, col=1) -> int:
        """The column of the first non-blank character at or after `col` on a physical line."""
        lines = self.texts[src].splitlines()
        if 1 <= line <= len(lines):
            text = lines[line - 1]
            i = max(col - 1, 0)
            while i < len(text) and text[i] in " \t\f\v":
                i += 1
            if i < len(text):
                return i + 1
        return max(col, 1)

    # -- the run -----------------------------------------------------------------------------------

    def run(self) -> Preprocessed:
        bad = _unterminated_comment(self.source)
        if bad:
            raise error("E0104", "unterminated /* comment",
                                      Span(self.filename, bad[0], bad[1], bad[0], bad[1] + 2))
        pp = None
        out = None
        try:
            pp = _preprocessor_class()(self)
            for name, value in self.defines.items():
                if not _MACRO_NAME.match(name or ""):
                    raise error("E0100", f"invalid macro name {name!r} in defines",
                                              Span("<command line>", 1, 1))
                pp.define(f"{name} {value}" if value else name)
            out = self.emit(pp.parsegen(_guard(self.source), self.filename, self.main_key), pp)
        except FxError:
            raise
        except Exception as e:  # a pcpp crash on malformed input must still come out as a diagnostic
            d = getattr(pp, "last_hash", None)
            where = self.pos(d) if d is not None else (self.main, 1, 1, 0, 0)
            what = f"malformed #{pp.lastdirective.value} directive" if d is not None else "preprocessor failure"
            self.diags_raw.append(("E0100", f"{what} (internal error: {type(e).__name__})", where))
        if self.diags_raw:
            raise FxError([Diagnostic(code, msg, self.span_of(raw)) for code, msg, raw in self.diags_raw])
        text, homes, anchors = out
        pragmas = [(self.span_of(raw), t) for raw, t in self.pragmas_raw]
        return Preprocessed(text, self.files, pragmas, homes, anchors, self.map, self.filename)

    def pos(self, tok, end_tok=None):
        """Raw position of a token (or from one token to the end of another) on its physical lines."""
        src = self.index.get(tok.source, self.main)
        line = tok.lineno
        col = getattr(line, "col", 1)
        end = end_tok or tok
        eline = end.lineno
        ecol = getattr(eline, "col", 1) + (len(str(end.value)) if "\n" not in str(end.value) else 1)
        return (src, int(line), col, int(eline), ecol)

    def emit(self, tokens, pp):
        """Lay pcpp's token stream out as text and record the line table as we go: one output line per source
        line, blank lines kept so a file's lines stay aligned, tokens at their original columns until a macro
        expansion on the line (then single spaces, like cpp output)."""
        ws_types = set(pp.t_WS)
        comment_types = set(pp.t_COMMENT)
        comment2 = pp.t_COMMENT2
        index = self.index
        out: list[str] = []
        homes: list = []
        anchors: dict = {}
        cur: list[str] = []
        cur_col = 1
        home_src, home_phys = self.main, 1
        pred = (home_src, home_phys, 0)  # what the line's mapping predicts: (src, phys, col - out col)
        pending_space = diverged = False
        break_line = False  # set after a // comment or at an #include edge: start a new output line
        last_source, last_src = None, self.main
        for tok in tokens:
            typ = tok.type
            if typ in ws_types:
                pending_space = True
                continue
            if typ == _BREAK:  # an #include starts or ends: never share an output line across it
                break_line = True
                continue
            expanded = getattr(tok, "expanded_from", None)
            if expanded and typ in comment_types:
                pending_space = True  # a comment inside macro arguments: a // one would eat the line
                continue
            if tok.source is not last_source:
                last_source, last_src = tok.source, index.get(tok.source, self.main)
            src = last_src
            ln = tok.lineno
            col = getattr(ln, "col", None)
            if src != home_src or ln != home_phys or break_line:
                if src == home_src and ln > home_phys:
                    while home_phys < ln:  # blank lines keep the file's line numbers aligned
                        out.append("".join(cur))
                        homes.append((home_src, home_phys))
                        cur = []
                        home_phys += 1
                else:
                    if cur:
                        out.append("".join(cur))
                        homes.append((home_src, home_phys))
                        cur = []
                    home_src, home_phys = src, int(ln)
                cur_col = 1
                pred = (home_src, home_phys, 0)
                pending_space = diverged = break_line = False
            if col is None:
                col = cur_col
            if col > cur_col and not diverged:  # after an expansion, text reads like cpp output instead
                cur.append(" " * (col - cur_col))
                cur_col = col
            elif pending_space and cur_col > 1:
                cur.append(" ")
                cur_col += 1
            pending_space = False
            if expanded:
                target = (src, int(ln), col, len(expanded[-1]))
                if pred != target:  # one anchor per use site: all of an expansion maps to it
                    self._anchor(anchors, len(out) + 1, cur_col, target)
                    pred = target
                diverged = True
            elif pred != (src, ln, col - cur_col):
                self._anchor(anchors, len(out) + 1, cur_col, (src, int(ln), col, 0))
                pred = (src, ln, col - cur_col)
            value = tok.value
            if not isinstance(value, str):
                value = str(value)
            if _QQ in value:
                value = value.replace(_QQ, "?")
            if "\n" in value:  # a block comment over several lines: each piece gets its own line
                parts = value.split("\n")
                cur.append(parts[0])
                for part in parts[1:]:
                    out.append("".join(cur))
                    homes.append((home_src, home_phys))
                    home_phys += 1
                    cur = [part]
                cur_col = len(part) + 1
                pred = (home_src, home_phys, 0)
                diverged = False
            else:
                cur.append(value)
                cur_col += len(value)
                if typ == comment2:  # nothing may follow it on this output line
                    break_line = True
        out.append("".join(cur))
        homes.append((home_src, home_phys))
        while len(out) > 1 and not out[-1]:
            out.pop()
            homes.pop()
        return "\n".join(out) + "\n", homes, anchors

    @staticmethod
    def _anchor(anchors, line, out_col, target):
        entry = anchors.get(line)
        if entry is None:
            anchors[line] = ([out_col], [target])
        else:
            entry[0].append(out_col)
            entry[1].append(target)

    # -- includes ----------------------------------------------------------------------------------

    def resolve(self, name, angled, includer_key, where):
        """(real path, name as shown) of an include, or None after recording a diagnostic."""
        rel = name.replace("\\", "/")
        if not rel or "\x00" in rel:
            self.error("E0100", "empty #include file name" if not rel else "NUL byte in #include file name", *where)
            return None
        if os.path.isabs(rel) or _WIN_DRIVE.match(rel):
            self.error("E0105", f"include path '{name}' is absolute; only paths inside the include folders are allowed", *where)
            return None
        here = self.dirs[self.index.get(includer_key, self.main)]
        candidates = self.idirs + [here] if angled else [here] + self.idirs
        escaped = False
        for real_dir, shown_dir in candidates:
            try:
                real = os.path.realpath(os.path.join(real_dir, rel))
                if not any(_inside(real, root) for root in self.roots):
                    escaped = True  # never even look at it
                    continue
                if os.path.isfile(real):
                    return real, os.path.normpath(os.path.join(shown_dir, rel))
            except (OSError, ValueError):  # e.g. a name too long for the file system
                continue
        if escaped:
            self.error("E0105", f"include path '{name}' resolves outside the include folders", *where)
        else:
            self.error("E0102", f"cannot find include file '{name}'", *where)
        return None


def _guard(text: str) -> str:
    return text.replace("??", "?" + _QQ) if "??" in text else text


def _preprocessor_class():
    """pcpp is imported here, on first use, so that the fast path never pays for it."""
    global _PP_CLASS
    if _PP_CLASS is not None:
        return _PP_CLASS
    global _LexToken
    from pcpp import Action, OutputDirective, Preprocessor
    from pcpp.parser import LexToken as _LexToken

    class FxPreprocessor(Preprocessor):
        """pcpp with fxtool's include rules, diagnostics instead of printing, and column tracking."""

        def __init__(self, run: _Run):
            super().__init__()
            self.run = run
            self.rewrite_paths = []  # token .source stays the real path; names shown are ours
            self.last_hash = None
            self._ws = set(self.t_WS)
            self._skip = self._ws | set(self.t_COMMENT)

        # Columns: pcpp keeps none, and joins whitespace on output; each token's lexpos against the start of
        # its line (in the very text pcpp lexes) gives them back. Speed: lexing with PLY is most of pcpp's
        # cost, so a "plain" line (no directive, no macro name defined at this point, nothing that spans
        # lines) is handed over as one opaque token and emitted verbatim. Lines are pulled one at a time
        # after the previous directive ran, so `self.macros` is current when we look.
        def group_lines(self, input, abssource):
            lines = [x.rstrip() for x in input.splitlines()]
            starts = []
            pos = 0
            for text in lines:
                starts.append(pos)
                pos += len(text) + 1
            lex = self.lexer.clone()
            lex.input("\n".join(lines))
            macros = self.macros
            ws, skip, comments, t_id = self._ws, self._skip, self.t_COMMENT, self.t_ID
            newline, comment2 = self.t_NEWLINE, self.t_COMMENT2

            def make(typ, value, ln, col):
                tok = _LexToken()
                tok.type, tok.value, tok.lineno, tok.lexpos, tok.source = typ, value, _Pos(ln, col), starts[ln - 1] + col - 1, abssource
                return tok

            n = len(lines)
            ln = 1
            in_use = False   # inside a macro use that may continue on the next line: lex those lines
            depth = 0
            while ln <= n:
                text = lines[ln - 1]
                if not in_use:
                    body = text.lstrip()
                    if not body:
                        yield [make(newline, "\n", ln, len(text) + 1)]
                        ln += 1
                        continue
                    if body[0] != "#" and "/*" not in body and body[-1] != "\\" and not any(
                            w in macros or w in _DYNAMIC for w in _IDENT.findall(body)):
                        col = len(text) - len(body) + 1
                        typ = comment2 if body.startswith("//") else _RAW
                        yield [make(typ, body, ln, col), make(newline, "\n", ln, len(text) + 1)]
                        ln += 1
                        continue
                lex.lexpos, lex.lineno = starts[ln - 1], ln
                group = []
                tok = None
                while True:
                    tok = lex.token()
                    if tok is None:
                        break
                    tok.source = abssource
                    k = tok.lineno
                    tok.lineno = _Pos(k, tok.lexpos - starts[k - 1] + 1)
                    group.append(tok)
                    if tok.type in ws and tok.value == "\n":
                        break
                if not group:
                    break
                first = next((t for t in group if t.type not in skip), None)
                if first is not None and first.value == "#":
                    for t in group:
                        if t.type in comments:
                            t.fx_directive_comment = True
                elif first is not None:
                    started, last_macro = in_use, False
                    for t in group:
                        typ = t.type
                        if typ == t_id:
                            last_macro = t.value in macros or t.value in _DYNAMIC
                            started = started or last_macro
                        elif typ not in skip:
                            last_macro = False
                            if started:
                                if t.value == "(":
                                    depth += 1
                                elif t.value == ")" and depth:
                                    depth -= 1
                    in_use = started and (depth > 0 or last_macro)
                    if not in_use:
                        depth = 0
                if tok is None:  # no newline at the end of the file: add one, as pcpp does
                    nl = copy.copy(group[-1])
                    nl.type, nl.value = newline, "\n"
                    group.append(nl)
                yield group
                if tok is None:
                    break
                ln = lex.lineno

        def on_comment(self, tok):
            # Comments survive in text (as on the fast path); in directives they become a space, or
            # `#define X 1 // c` would paste the comment into every use of X.
            if getattr(tok, "fx_directive_comment", False):
                tok.type = self.t_SPACE
                tok.value = " "
            return True

        # Top-level expansion is split at line ends outside parentheses: pcpp's expand_macros slices its
        # token list per macro use, which is quadratic over a long run of text lines.
        def expand_macros(self, tokens, expanding_from=[]):
            if expanding_from:
                return super().expand_macros(tokens, expanding_from)
            macros = self.macros
            t_id = self.t_ID
            skip = self._skip
            sup = super().expand_macros
            out = []
            start = depth = 0
            need = last_is_macro = False
            for i, tok in enumerate(tokens):
                typ = tok.type
                if typ == t_id:
                    v = tok.value
                    last_is_macro = v in macros or v == "__LINE__" or v == "__COUNTER__"
                    need = need or last_is_macro
                elif typ in skip:
                    # a function-like macro name at the end of a line may take its '(' from the next one
                    if tok.value == "\n" and depth == 0 and not last_is_macro:
                        seg = tokens[start:i + 1]
                        out.extend(sup(seg) if need else seg)
                        start, need = i + 1, False
                elif typ != _RAW:
                    last_is_macro = False
                    if tok.value == "(":
                        depth += 1
                    elif tok.value == ")" and depth:
                        depth -= 1
            if start == 0:
                return sup(tokens) if need else tokens
            seg = tokens[start:]
            out.extend(sup(seg) if need else seg)
            return out

        # -- hooks: every problem becomes a diagnostic; nothing is printed ------------------------

        def on_error(self, file, line, msg):
            run = self.run
            src = run.index.get(file)
            msg = " ".join(str(msg).split()).replace(_QQ, "?")
            if msg.startswith("Unterminated "):
                msg = f"unterminated {msg[len('Unterminated '):]} (missing #endif)"
            if src is None or not line:
                where = run.pos(self.last_hash) if self.last_hash is not None else (run.main, 1, 1, 0, 0)
            elif self.lastdirective is not None and line is self.lastdirective.lineno and self.last_hash is not None:
                where = run.pos(self.last_hash, self.lastdirective)  # "Misplaced #endif": point at its '#'
            else:
                where = (src, int(line), run.first_nonblank(src, int(line), getattr(line, "col", 1)), 0, 0)
            run.diags_raw.append(("E0100", msg, where))
            self.return_code += 1

        def on_directive_handle(self, directive, toks, ifpassthru, precedingtoks):
            # Called for every directive, skipped groups included: only what keeps pcpp from crashing here.
            self.lastdirective = directive
            self.last_hash = precedingtoks[0] if precedingtoks else directive
            name = directive.value
            if not toks:
                if name == "pragma":
                    raise OutputDirective(Action.IgnoreAndRemove)
                if name in ("ifdef", "ifndef", "if", "elif"):
                    self.run.error("E0100", f"#{name} with no {'macro name' if 'def' in name else 'expression'}",
                                   *self.run.pos(self.last_hash, directive))
                    # give pcpp a false condition so its #if stack stays balanced
                    fake = copy.copy(directive)
                    fake.type, fake.value = (self.t_ID, "__fxtool_undefined__") if "def" in name else (self.t_INTEGER, "0")
                    toks.append(fake)
                elif name == "define":  # pcpp reads args[0] before define() when a guard is pending
                    fake = copy.copy(directive)
                    fake.type, fake.value = self.t_ID, _NO_NAME
                    toks.append(fake)
            return True

        # #define / #undef reach these only in active groups (caller defines come as strings).
        def define(self, tokens):
            if not isinstance(tokens, str) and not self._macro_name_ok(tokens, "define"):
                return
            super().define(tokens)

        def undef(self, tokens):
            if not isinstance(tokens, str) and not self._macro_name_ok(tokens, "undef"):
                return
            super().undef(tokens)

        def _macro_name_ok(self, tokens, what):
            run = self.run
            if not tokens or tokens[0].value == _NO_NAME:
                run.error("E0100", f"#{what} with no macro name", *run.pos(self.last_hash, self.lastdirective))
                return False
            if tokens[0].type != self.t_ID:
                run.error("E0100", f"macro names must be identifiers (#{what} {tokens[0].value})",
                          *run.pos(self.last_hash, tokens[0]))
                return False
            return True

        def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
            run = self.run
            name = directive.value
            hash_tok = precedingtoks[0] if precedingtoks else directive
            last = toks[-1] if toks else directive
            text = "".join(str(t.value) for t in toks).strip().replace(_QQ, "?")
            if name == "error":
                run.error("E0101", text or "#error", *run.pos(hash_tok, last))
            elif name == "pragma":
                run.pragmas_raw.append((run.pos(hash_tok, last), text))
            elif name == "line" or directive.type == self.t_INTEGER:  # also GCC's `# 12 "file"` marker
                self.line_directive_seen(hash_tok, [directive] + toks if name != "line" else toks, last)
            elif name != "warning":  # #warning has nowhere to go (Preprocessed carries no warnings)
                run.error("E0100", f"unknown preprocessor directive '#{name}'", *run.pos(hash_tok, directive))
            return True

        def line_directive_seen(self, hash_tok, toks, last):
            run = self.run
            where = run.pos(hash_tok, last)
            args = [t for t in toks if t.type not in self._ws]
            if args and args[0].type != self.t_INTEGER:
                args = [t for t in self.expand_macros([copy.copy(t) for t in toks]) if t.type not in self._ws]
            ok = bool(args) and args[0].type == self.t_INTEGER and str(args[0].value).isdigit() and len(args) <= 2 \
                and (len(args) == 1 or args[1].type == self.t_STRING)
            if not ok:
                run.error("E0100", "malformed #line directive (expected #line NUMBER \"file\")", *where)
                return
            src = run.index.get(hash_tok.source, run.main)
            end_phys = int(max(t.lineno for t in toks + [hash_tok]))
            shown = run.map.map(src, end_phys + 1)[0]
            if len(args) == 2:
                shown = args[1].value[1:-1].replace("\\\\", "\\").replace(_QQ, "?")
            run.map.add_line_directive(src, end_phys, int(args[0].value), shown)

        # Our own #include: search rules, escape refusal, cycle detection, and the file text for carets.
        def include(self, tokens, original_line):
            run = self.run
            body = [t for t in original_line if t.type not in self._skip]
            hash_tok = body[0] if body else original_line[0]
            where = run.pos(hash_tok, body[-1] if body else None)
            if tokens and tokens[0].value != "<" and tokens[0].type != self.t_STRING:
                tokens = self.tokenstrip(self.expand_macros(tokens))
            if tokens and tokens[0].value == "<":
                close = next((i for i, t in enumerate(tokens) if t.value == ">"), None)
                if close is None:
                    run.error("E0100", "malformed #include <...>: missing '>'", *where)
                    return
                name, angled = "".join(str(t.value) for t in tokens[1:close]), True
            elif tokens and tokens[0].type == self.t_STRING:
                name, angled = tokens[0].value[1:-1], False
            else:
                run.error("E0100", "#include expects \"FILE\" or <FILE>", *where)
                return
            name = name.replace(_QQ, "?")
            found = run.resolve(name, angled, self.source, where)
            if found is None:
                return
            real, shown = found
            if real in self.include_once:
                guard = self.include_once[real]
                if guard is None or guard in self.macros:  # #pragma once, or its include guard still defined
                    return
            chain = run.stack + [real]
            if chain.count(real) > 2:
                # a file may re-enter itself once (its guard then stops it); a third entry never ends
                first = len(chain) - 2 - chain[-2::-1].index(real)
                names = " -> ".join(run.map.names[run.index[k]] if k in run.index else k for k in chain[first:])
                run.error("E0103", f"include cycle: {names}", *where)
                return
            if len(run.stack) >= _MAX_INCLUDE_DEPTH:
                run.error("E0103", f"#include nested more than {_MAX_INCLUDE_DEPTH} levels deep", *where)
                return
            try:
                with open(real, encoding="utf-8", errors="replace") as f:
                    data = f.read()
            except OSError as e:
                run.error("E0102", f"cannot read include file '{name}': {e.strerror}", *where)
                return
            if data.startswith("\ufeff"):
                data = data[1:]
            src = run.add_source(real, shown, data, (os.path.dirname(real), os.path.dirname(shown)))
            bad = _unterminated_comment(data)
            if bad:
                run.error("E0104", "unterminated /* comment", src, bad[0], bad[1], bad[0], bad[1] + 2)
                return
            run.stack.append(real)
            edge = copy.copy(hash_tok)
            edge.type = _BREAK
            try:
                yield edge
                yield from self.parsegen(_guard(data), name, real)
                yield edge
            finally:
                run.stack.pop()

    _PP_CLASS = FxPreprocessor
    return FxPreprocessor
