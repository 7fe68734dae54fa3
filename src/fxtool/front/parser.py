"""Builds (once, cached) the Lark LALR parser for grammars/fx.lark and parses preprocessed effect text to a tree."""
from __future__ import annotations

import os
from pathlib import Path

from ..diagnostics import E_NESTING, Span, error
from ..ir.types import parse_builtin

E_LEXICAL = "E0002"  # an unexpected character or unterminated string (lower.py: a bad octal literal)

MAX_NESTING = 200  # deeper () [] {} nesting is rejected: later passes recurse, and no real shader comes close

_PARSER = None


def grammar_path() -> Path:
    """The grammar shipped as package data (fxtool.grammars), or the source tree's grammars/ folder."""
    here = Path(__file__).resolve().parent.parent
    for cand in (here / "grammars" / "fx.lark", here.parent.parent / "grammars" / "fx.lark"):
        if cand.is_file():
            return cand
    raise FileNotFoundError("fxtool grammar fx.lark not found")


class TypeNames:
    """Lark post-lexer: marks identifiers that name types (builtins, structs, typedefs) as TYPE_NAME.

    This is the classic C lexer feedback that makes `(T)x` a cast and `T f(T x)` a declaration in LALR.
    It also bounds nesting depth so that no later recursive pass can overflow the stack."""
    always_accept = ("IDENT",)

    def process(self, stream):
        declared: set = set()
        after_struct = False
        in_typedef = False
        typedef_has_type = False
        angle = 0
        depth = 0
        for tok in stream:
            tt = tok.type
            if tt == "IDENT":
                v = tok.value
                if after_struct:
                    tok.type = "STRUCT_NAME"
                    declared.add(v)
                elif in_typedef and typedef_has_type and angle == 0 and depth == 0:
                    declared.add(v)  # the new type name itself stays an IDENT for the grammar
                elif v in declared or parse_builtin(v) is not None:
                    tok.type = "TYPE_NAME"
                    typedef_has_type = True
            after_struct = tt == "STRUCT"
            if tt == "TYPEDEF":
                in_typedef, typedef_has_type, angle = True, False, 0
            elif in_typedef:
                if tt in ("VECTOR", "MATRIX", "STRUCT"):
                    typedef_has_type = True
                elif tt == "LESSTHAN":
                    angle += 1
                elif tt == "MORETHAN":
                    angle -= 1
                elif tt == "SEMICOLON":
                    in_typedef = False
            if tt in ("LPAR", "LSQB", "LBRACE"):
                depth += 1
                if depth > MAX_NESTING:
                    raise _TooDeep(tok)
            elif tt in ("RPAR", "RSQB", "RBRACE"):
                depth -= 1
            yield tok


class _TooDeep(Exception):
    def __init__(self, tok):
        self.tok = tok


def get_parser():
    global _PARSER
    if _PARSER is None:
        from lark import Lark
        text = grammar_path().read_text(encoding="utf-8")
        cache_dir = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "fxtool"
        cache = True
        try:
            cache_dir.mkdir(parents=True, exist_ok=True)
            import hashlib
            import lark
            digest = hashlib.sha256((text + lark.__version__).encode()).hexdigest()[:16]
            cache = str(cache_dir / f"fx-lalr-{digest}.cache")
        except OSError:
            pass
        _PARSER = Lark(text, parser="lalr", lexer="contextual", postlex=TypeNames(), propagate_positions=True,
                       maybe_placeholders=True, cache=cache, start="start")
    return _PARSER


def _describe(tok) -> str:
    if tok is None or tok.type == "$END":
        return "end of input"
    return f"'{tok.value}'"


_EXPECT_NAMES = {"SEMICOLON": "';'", "RBRACE": "'}'", "RPAR": "')'", "LPAR": "'('", "LBRACE": "'{'",
                 "IDENT": "identifier", "TYPE_NAME": "type", "COMMA": "','", "RSQB": "']'", "EQUAL": "'='",
                 "COLON": "':'", "MORETHAN": "'>'", "STRUCT_NAME": "struct name"}


def parse(pre) -> "object":
    """Parse a front.preprocess.Preprocessed result; syntax errors raise FxError with original locations."""
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken
    parser = get_parser()
    try:
        return parser.parse(pre.text)
    except _TooDeep as e:
        raise error(E_NESTING, f"nesting deeper than {MAX_NESTING} levels",
                                  _tok_span(pre, e.tok)) from None
    except UnexpectedToken as e:
        tok = e.token
        expected = sorted(_EXPECT_NAMES.get(x, x.lower()) for x in (e.expected or ()) if not x.startswith("__"))
        msg = f"syntax error: unexpected {_describe(tok)}"
        if expected and len(expected) <= 6:
            msg += ", expected " + " or ".join(expected)
        if tok is None or tok.type == "$END" or getattr(tok, "line", None) is None:
            span = _end_span(pre)
        else:
            span = _tok_span(pre, tok)
        raise error("E0001", msg, span) from None
    except UnexpectedCharacters as e:
        ch = pre.text[e.pos_in_stream] if e.pos_in_stream < len(pre.text) else ""
        what = {'"': "unterminated string", "\x00": "NUL byte in source"}.get(ch)
        if ch.startswith("/") and pre.text.startswith("/*", e.pos_in_stream):
            what = "unterminated comment"
        msg = what or f"syntax error: unexpected character {ch!r}"
        raise error(E_LEXICAL, msg, pre.span(e.line, e.column, e.line, e.column + 1)) from None
    except UnexpectedEOF:
        raise error("E0001", "syntax error: unexpected end of input", _end_span(pre)) from None
    except UnexpectedInput as e:  # pragma: no cover - other lark errors
        raise error("E0001", f"syntax error: {e}", _end_span(pre)) from None


def _tok_span(pre, tok) -> Span:
    end_line = tok.end_line or tok.line
    end_col = tok.end_column or tok.column + len(str(tok.value))
    return pre.span(tok.line, tok.column, end_line, end_col)


def _end_span(pre) -> Span:
    lines = pre.text.split("\n")
    n = len(lines)
    while n > 1 and not lines[n - 1].strip():
        n -= 1
    return pre.span(n, len(lines[n - 1]) + 1, n, len(lines[n - 1]) + 2)
