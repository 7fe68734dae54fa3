"""fxtool's pcpp preprocessor: fxtool's include rules, diagnostics instead of printing, and column tracking.

A module of its own so that pcpp is imported only when a source needs it (front/preprocess.py passes a source with
no directive and no -D through without it). It owns the pcpp subclass and what only pcpp's side needs; the run's
pcpp-free state is front/preprocess_run.py's. Imports point one way: preprocess -> pcpp_preprocessor ->
preprocess_run.
"""
from __future__ import annotations

import copy
import os
import re

from pcpp import Action, OutputDirective, Preprocessor
from pcpp.parser import LexToken

from ..diagnostics import FxError, Span, error
from .includefs import decode_include, include_text
from .preprocess_run import INCLUDE_EDGE, QMARK_STANDIN, PreprocessRun, guard_trigraphs, unterminated_comment
from ..codes import E_COMMENT, E_ERROR_DIRECTIVE, E_INCLUDE_CYCLE, E_INCLUDE_NOT_FOUND, E_PREPROCESSOR

_MACRO_NAME = re.compile(r"[A-Za-z_]\w*(\([^()]*\))?\Z")
_MAX_INCLUDE_DEPTH = 64
_IDENT = re.compile(r"[A-Za-z_]\w*")
_DYNAMIC = ("__LINE__", "__COUNTER__")  # expanded by pcpp without being in its macro table
_RAW = "FX_PLAIN_LINE"  # token type of a plain line handed to pcpp whole
_NO_NAME = "__fxtool_no_macro_name__"  # stand-in argument of an empty #define


class _Pos(int):
    """A physical line number that also carries its token's column.

    pcpp copies `lineno` (only) onto every token a macro expansion produces, so riding on it is what lets
    expanded tokens keep the column of the macro use site."""

    def __new__(cls, line: int, col: int):
        self = int.__new__(cls, line)
        self.col = col
        return self


class FxPreprocessor(Preprocessor):
    """pcpp with fxtool's include rules, diagnostics instead of printing, and column tracking."""

    def __init__(self, run: PreprocessRun):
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
            tok = LexToken()
            tok.type, tok.value, tok.source = typ, value, abssource
            tok.lineno, tok.lexpos = _Pos(ln, col), starts[ln - 1] + col - 1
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
        msg = " ".join(str(msg).split()).replace(QMARK_STANDIN, "?")
        if msg.startswith("Unterminated "):
            msg = f"unterminated {msg[len('Unterminated '):]} (missing #endif)"
        if src is None or not line:
            where = run.pos(self.last_hash) if self.last_hash is not None else (run.main, 1, 1, 0, 0)
        elif self.lastdirective is not None and line is self.lastdirective.lineno and self.last_hash is not None:
            where = run.pos(self.last_hash, self.lastdirective)  # "Misplaced #endif": point at its '#'
        else:
            where = (src, int(line), run.first_nonblank(src, int(line), getattr(line, "col", 1)), 0, 0)
        run.diags_raw.append((E_PREPROCESSOR, msg, where, run.chain()))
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
                self.run.error(E_PREPROCESSOR, f"#{name} with no {'macro name' if 'def' in name else 'expression'}",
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
            run.error(E_PREPROCESSOR, f"#{what} with no macro name", *run.pos(self.last_hash, self.lastdirective))
            return False
        if tokens[0].type != self.t_ID:
            run.error(E_PREPROCESSOR, f"macro names must be identifiers (#{what} {tokens[0].value})",
                      *run.pos(self.last_hash, tokens[0]))
            return False
        return True

    def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
        run = self.run
        name = directive.value
        hash_tok = precedingtoks[0] if precedingtoks else directive
        last = toks[-1] if toks else directive
        text = "".join(str(t.value) for t in toks).strip().replace(QMARK_STANDIN, "?")
        if name == "error":
            run.error(E_ERROR_DIRECTIVE, text or "#error", *run.pos(hash_tok, last))
        elif name == "pragma":
            run.pragmas_raw.append((run.pos(hash_tok, last), text))
        elif name == "line" or directive.type == self.t_INTEGER:  # also GCC's `# 12 "file"` marker
            self.line_directive_seen(hash_tok, [directive] + toks if name != "line" else toks, last)
        elif name != "warning":  # #warning has nowhere to go (Preprocessed carries no warnings)
            run.error(E_PREPROCESSOR, f"unknown preprocessor directive '#{name}'", *run.pos(hash_tok, directive))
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
            run.error(E_PREPROCESSOR, "malformed #line directive (expected #line NUMBER \"file\")", *where)
            return
        src = run.index.get(hash_tok.source, run.main)
        end_phys = int(max(t.lineno for t in toks + [hash_tok]))
        shown = run.map.map(src, end_phys + 1)[0]
        if len(args) == 2:
            shown = args[1].value[1:-1].replace("\\\\", "\\").replace(QMARK_STANDIN, "?")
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
                run.error(E_PREPROCESSOR, "malformed #include <...>: missing '>'", *where)
                return
            name, angled = "".join(str(t.value) for t in tokens[1:close]), True
        elif tokens and tokens[0].type == self.t_STRING:
            name, angled = tokens[0].value[1:-1], False
        else:
            run.error(E_PREPROCESSOR, "#include expects \"FILE\" or <FILE>", *where)
            return
        name = name.replace(QMARK_STANDIN, "?")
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
            run.error(E_INCLUDE_CYCLE, f"include cycle: {names}", *where, notes=run.chain())
            return
        if len(run.stack) >= _MAX_INCLUDE_DEPTH:
            run.error(E_INCLUDE_CYCLE, f"#include nested more than {_MAX_INCLUDE_DEPTH} levels deep", *where,
                      notes=run.chain())
            return
        try:
            raw = run.fs.read_bytes(real)
        except OSError as e:
            run.error(E_INCLUDE_NOT_FOUND, f"cannot read include file '{name}': {e.strerror}", *where,
                      notes=run.chain())
            return
        found, failure = [], None  # the include's W0006; its E0004/E0005
        try:
            data = decode_include(raw, shown, run.encoding, found)
        except FxError as e:
            data, failure = include_text(raw, run.encoding), e.diagnostics[0]
        src = run.add_source(real, shown, data, (os.path.dirname(real), os.path.dirname(shown)))
        for d in found:
            run.warns_raw.append((d.code, d.message, (src, d.span.line, d.span.col, 0, 0), run.chain(where)))
        if failure is not None:
            run.error(failure.code, failure.message, src, failure.span.line, failure.span.col,
                      notes=run.chain(where))
            return
        bad = unterminated_comment(data)
        if bad:
            run.error(E_COMMENT, "unterminated /* comment", src, bad[0], bad[1], bad[0], bad[1] + 2,
                      notes=run.chain(where))
            return
        run.stack.append(real)
        run.sites.append(where)
        edge = copy.copy(hash_tok)
        edge.type = INCLUDE_EDGE
        try:
            yield edge
            yield from self.parsegen(guard_trigraphs(data), name, real)
            yield edge
        finally:
            run.stack.pop()
            run.sites.pop()


def preprocess_with_pcpp(source, filename, defines, include_dirs, fs=None, encoding="auto") -> tuple:
    """Run pcpp over `source` with fxtool's include rules: (text, files, pragmas, homes, anchors, line map,
    warnings), the parts of a front.preprocess.Preprocessed; FxError with every diagnostic. Includes are decoded
    with `encoding` (source.decode_source)."""
    run = PreprocessRun(source, filename, defines, include_dirs, fs, encoding)
    bad = unterminated_comment(run.source)
    if bad:
        raise error(E_COMMENT, "unterminated /* comment", Span(run.filename, bad[0], bad[1], bad[0], bad[1] + 2))
    pp = None
    out = None
    try:
        pp = FxPreprocessor(run)
        for name, value in run.defines.items():
            if not _MACRO_NAME.match(name or ""):
                raise error(E_PREPROCESSOR, f"invalid macro name {name!r} in defines", Span("<command line>", 1, 1))
            pp.define(f"{name} {value}" if value else name)
        out = run.emit(pp.parsegen(guard_trigraphs(run.source), run.filename, run.main_key), pp)
    except FxError:
        raise
    except Exception as e:  # a pcpp crash on malformed input must still come out as a diagnostic
        d = getattr(pp, "last_hash", None)
        where = run.pos(d) if d is not None else (run.main, 1, 1, 0, 0)
        what = f"malformed #{pp.lastdirective.value} directive" if d is not None else "preprocessor failure"
        run.diags_raw.append((E_PREPROCESSOR, f"{what} (internal error: {type(e).__name__})", where, []))
    if run.diags_raw:
        raise FxError(run.diagnostics(run.diags_raw))
    text, homes, anchors = out
    pragmas = [(run.span_of(raw), t) for raw, t in run.pragmas_raw]
    warnings = run.diagnostics(run.warns_raw, "warning")
    return text, run.files, pragmas, homes, anchors, run.map, warnings
