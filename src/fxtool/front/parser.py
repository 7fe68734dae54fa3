"""Loads (once) the LALR parser generated from grammars/fx.lark and parses preprocessed effect text to a tree."""
from __future__ import annotations

import re

from ..codes import E_LEXICAL, E_NESTING, E_SYNTAX, E_UNDECLARED
from ..diagnostics import Span, error
from ..ir.types import SamplerType, TextureType, parse_builtin
from dataclasses import dataclass


MAX_NESTING = 200  # deeper () [] {} nesting is rejected: later passes recurse, and no real shader comes close

_PARSER = None

# Direct3D 10 object types that fxc also reads in an effect built for SM 2/3: `SamplerState` is a sampler there; the
# state objects are skipped with a warning (front/lower/decls.py)
SAMPLER_OBJECT_TYPES = ("SamplerState",)
D3D10_STATE_OBJECT_TYPES = ("RasterizerState", "BlendState", "DepthStencilState")


def _object_word(name: str) -> bool:
    """A type word that may also name a variable (`texture Texture;`, `sampler2D Texture;`): the sampler, texture
    and state-object types. Numeric types and declared structs never do."""
    if name in SAMPLER_OBJECT_TYPES or name in D3D10_STATE_OBJECT_TYPES:
        return True
    return isinstance(parse_builtin(name), (SamplerType, TextureType))


def grammar_text() -> str:
    """fx.lark, the package data of fxtool.grammars (the top-level grammars/ folder; src/fxtool/grammars links
    to it)."""
    from importlib.resources import files
    return files("fxtool.grammars").joinpath("fx.lark").read_text(encoding="utf-8")


class TypeNames:
    """Lark post-lexer: marks identifiers that name types (builtins, structs, typedefs) as TYPE_NAME.

    This is the classic C lexer feedback that makes `(T)x` a cast and `T f(T x)` a declaration in LALR.
    A sampler or texture type word right after a type is the name being declared (`sampler2D Texture;`, as
    MonoGame's `DECLARE_TEXTURE(Texture, 0)` writes), and an identifier from there on, as fxc reads it.
    It also bounds nesting depth so that no later recursive pass can overflow the stack."""
    always_accept = ("IDENT",)

    lost_types: frozenset = frozenset()  # struct and typedef names of declarations lost in recovery mode

    def __init__(self, declared=frozenset(), names=frozenset()):
        # what the text before declared (the incremental front end parses a declaration at a time)
        self.declared_before, self.names_before = declared, names
        self.declared = self.names = None

    def process(self, stream):
        declared: set = set(self.lost_types) | self.declared_before
        names: set = set(self.names_before)  # type words declared as variable names
        self.declared, self.names = declared, names  # the sets as the stream fills them in
        after_type = False
        after_struct = False
        in_typedef = False
        typedef_has_type = False
        typedef_depth = 0
        angle = 0
        depth = 0
        for tok in stream:
            tt = tok.type
            if tt == "IDENT":
                v = tok.value
                if after_struct:
                    tok.type = "STRUCT_NAME"
                    declared.add(v)
                elif in_typedef and typedef_has_type and angle == 0 and depth == typedef_depth:
                    declared.add(v)  # the new type name itself stays an IDENT for the grammar
                elif v in names:
                    pass
                elif after_type and v not in declared and _object_word(v):
                    names.add(v)
                elif v in declared or parse_builtin(v) is not None or _object_word(v):
                    tok.type = "TYPE_NAME"
                    typedef_has_type = True
            elif tt in ("MODIFIER", "PARAM_MOD") and tok.value in declared:
                tok.type = "TYPE_NAME"  # `typedef float4 precise; precise f()`: the modifier words are no keywords
            after_type = tok.type == "TYPE_NAME"
            after_struct = tt == "STRUCT"
            if tt == "TYPEDEF":
                in_typedef, typedef_has_type, angle, typedef_depth = True, False, 0, depth
            elif in_typedef:
                if tt in ("VECTOR", "MATRIX", "STRUCT"):
                    typedef_has_type = True
                elif tt == "LESSTHAN":
                    angle += 1
                elif tt == "MORETHAN":
                    angle -= 1
                elif tt == "SEMICOLON" and depth == typedef_depth:  # not a field's (`typedef struct {...} T;`)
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
    """The LALR parser: front/lalr.py running the tables generated from grammars/fx.lark (tools/gen_parser.py), so
    a cold start neither imports lark nor builds a Lark parser."""
    global _PARSER
    if _PARSER is None:
        from .._generated import fx_parser
        from .lalr import Parser
        _PARSER = Parser(fx_parser, TypeNames())
    return _PARSER


def build_lark_parser():
    """A parser built by the lark library from grammars/fx.lark itself (tests check the shipped one against it)."""
    from lark import Lark
    return Lark(grammar_text(), parser="lalr", lexer="contextual", postlex=TypeNames(),
                propagate_positions=True, maybe_placeholders=True, start="start")


def _describe(tok) -> str:
    if tok is None or tok.type == "$END":
        return "end of input"
    return f"'{tok.value}'"


_EXPECT_NAMES = {"SEMICOLON": "';'", "RBRACE": "'}'", "RPAR": "')'", "LPAR": "'('", "LBRACE": "'{'",
                 "IDENT": "identifier", "TYPE_NAME": "type", "COMMA": "','", "RSQB": "']'", "EQUAL": "'='",
                 "COLON": "':'", "MORETHAN": "'>'", "STRUCT_NAME": "struct name"}


def parse(pre, recover: bool = False, pieces=None):
    """Parse a front.preprocess.Preprocessed result; syntax errors raise FxError with original locations.

    With `recover` (lint mode) a syntax error costs only the top-level declaration it is in: the text of that
    declaration is blanked (newlines kept, so every position stays exact) and the rest parsed again, up to
    MAX_RECOVERED errors. Returns (tree, diagnostics) then. Re-parsing with the failed declaration blanked was
    chosen over Lark's interactive LALR recovery because getting back to a top-level parser state from inside
    a function would mean rebuilding the state stack by hand, and because the post-lexer's knowledge of the
    struct and typedef names declared earlier stays the same in every attempt. The names a lost declaration
    may have declared (the words before its first '{' or '=') come back in `lost_names`, so that the lowerer
    does not report their uses as undeclared; every word of them comes back in `lost_words` (what they may
    have used). `pieces` (front/incremental.py) parses from cached declarations, to the same result."""
    if pieces is not None:
        pieces.new_run()
    if not recover:
        try:
            return _parse_text(pre, pre.text, pieces)
        except _Failed as f:
            raise f.err from None
    text = pre.text
    result = Recovered(None, [], set(), set())
    try:
        while True:
            try:
                result.tree = _parse_text(pre, text, pieces)
                return result
            except _Failed as f:
                decls = _declarations(text)
                i = next((k for k, d in enumerate(decls) if d[1] > f.offset), len(decls) - 1)
                diag = f.diagnostic
                if i > 0 and decls[i - 1][2] is not None:
                    # the parser noticed only here that the declaration before left a '{' open: that one is lost
                    i -= 1
                    line, col = _line_col(text, decls[i][2])
                    diag = error(E_SYNTAX, "syntax error: this '{' is not closed before the next declaration",
                                 pre.span(line, col, line, col + 1)).diagnostics[0]
                result.diagnostics.append(diag)
                if len(result.diagnostics) >= MAX_RECOVERED or not decls:
                    return result
                start, end = decls[i][0], decls[i][1]
                lost = text[start:end]
                lost_types = set(re.findall(r"\bstruct\s+([A-Za-z_]\w*)", lost))
                lost_types.update(re.findall(r"\btypedef\b[^;]*?([A-Za-z_]\w*)\s*(?:\[[^\]]*\]\s*)*;", lost))
                if lost_types:  # later uses must still lex as type names, or every use is another syntax error
                    TypeNames.lost_types = TypeNames.lost_types | lost_types
                result.lost_words.update(re.findall(r"[A-Za-z_]\w*", lost))
                result.lost_names.update(re.findall(r"[A-Za-z_]\w*", re.split(r"[{=]", lost, maxsplit=1)[0]))
                text = text[:start] + re.sub(r"[^\n]", " ", lost) + text[end:]
    finally:
        TypeNames.lost_types = frozenset()


@dataclass
class Recovered:
    """What a parse in recovery mode gives: the tree of what parsed (None when nothing could), the syntax errors,
    and the names the lost declarations may have declared."""
    tree: object
    diagnostics: list
    lost_names: set
    lost_words: set


MAX_RECOVERED = 50


class _Failed(Exception):
    """A syntax error at a text offset (recovery mode's view of the FxError)."""

    def __init__(self, err, offset: int):
        self.err = err
        self.diagnostic = err.diagnostics[0]
        self.offset = offset


def _line_col(text: str, offset: int) -> tuple:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


# patterns for error reporting and recovery, compiled on first use (re caches them): a clean parse needs none
_TOP_START = (r"(technique1?[01]?|struct|typedef|static|uniform|extern|shared|const)\b"
              r"|(?!return\b|else\b)[A-Za-z_]\w*\s+[A-Za-z_]\w*\s*\(")
_LEXEME = r'"(?:[^"\\\n]|\\.)*"?|[{}();]|\n'


def _declarations(text: str) -> list:
    """The top-level declarations of `text` as [start, end, unclosed] (`unclosed`: the offset of a '{' that the
    declaration leaves open, or None). A declaration ends at a ';' or a '}' at brace depth 0 (with the ';'
    after a struct); a line that starts in column 1 with a declaration's first words (`technique`, `struct`,
    `float4 f(`) starts one even inside braces, so an unbalanced brace costs one declaration, not the rest of
    the file. A piece that starts indented or with a brace belongs to the declaration before it: a stray '}'
    inside a function must not make the rest of its body parse as globals."""
    out = []
    start, stack = 0, []

    def close(end, unclosed=None):
        nonlocal start
        body = text[start:end]
        k = start + len(body) - len(body.lstrip())  # its first character
        indented = (k > 0 and text[k - 1] != "\n") or body.lstrip()[:1] in ("{", "}")
        if out and body.strip() and indented:
            out[-1][1] = end
            if unclosed is not None:
                out[-1][2] = unclosed
        elif body.strip():
            out.append([start, end, unclosed])
        start = end

    top_start = re.compile(_TOP_START)
    for m in re.finditer(_LEXEME, text):
        ch, pos = m.group(), m.start()
        if ch == "\n":
            if stack and top_start.match(text, pos + 1):
                close(pos + 1, stack[-1])
                stack = []
        elif ch == "{":
            stack.append(pos)
        elif ch == "}":
            if stack:
                stack.pop()
            if not stack:
                j = pos + 1
                while j < len(text) and text[j] in " \t\r\n":
                    j += 1
                close(j + 1 if j < len(text) and text[j] == ";" else pos + 1)
        elif ch == ";" and not stack:
            close(pos + 1)
    close(len(text), stack[-1] if stack else None)
    return out


def _parse_text(pre, text: str, pieces=None):
    """The tree of `text` (the preprocessed text, or it with lost declarations blanked); `pieces`: the
    incremental front end (front/incremental.py) that gives the same tree, or raises the same errors, from the
    parses of the declarations it has cached."""
    from .lalr import UnexpectedCharacters, UnexpectedToken
    try:
        return pieces.parse(text) if pieces is not None else get_parser().parse(text)
    except (_TooDeep, UnexpectedToken, UnexpectedCharacters) as e:
        raise _failure(pre, text, e) from None


def _failure(pre, text: str, e) -> _Failed:
    """The _Failed of a parser exception, its positions in `text`."""
    from .lalr import UnexpectedToken
    if isinstance(e, _TooDeep):
        err = error(E_NESTING, f"nesting deeper than {MAX_NESTING} levels", _tok_span(pre, e.tok))
        return _Failed(err, e.tok.start_pos)
    if isinstance(e, UnexpectedToken):
        tok = e.token
        unknown = _unknown_type_before(pre, text, tok)
        if unknown is not None:
            return _Failed(error(E_UNDECLARED, f"unknown type '{unknown[0]}'", unknown[1]), tok.start_pos)
        expected = sorted(_EXPECT_NAMES.get(x, x.lower()) for x in (e.expected or ()) if not x.startswith("__"))
        msg = f"syntax error: unexpected {_describe(tok)}"
        if expected and len(expected) <= 6:
            msg += ", expected " + " or ".join(expected)
        if tok is None or tok.type == "$END" or getattr(tok, "line", None) is None:
            span, offset = _end_span(pre), len(text.rstrip()) - 1
        else:
            span, offset = _tok_span(pre, tok), tok.start_pos
        return _Failed(error(E_SYNTAX, msg, span), max(0, offset))
    ch = text[e.pos_in_stream] if e.pos_in_stream < len(text) else ""  # UnexpectedCharacters
    what = {'"': "unterminated string", "\x00": "NUL byte in source"}.get(ch)
    if ch.startswith("/") and text.startswith("/*", e.pos_in_stream):
        what = "unterminated comment"
    msg = what or f"syntax error: unexpected character {ch!r}"
    return _Failed(error(E_LEXICAL, msg, pre.span(e.line, e.column, e.line, e.column + 1)), e.pos_in_stream)


# compiled on first use, as the patterns above
_DECL_START = r"(?:^|[;{}(,]|\b(?:static|const|uniform|extern|in|out|inout))\s*([A-Za-z_]\w*)\s+$"
_KEYWORDS = {"return", "if", "else", "for", "while", "do", "struct", "typedef", "break", "continue", "discard",
             "switch", "case", "default", "technique", "pass"}


def _unknown_type_before(pre, text, tok):
    """`colour4 c = ...;`: a declaration whose type is not a known type parses as two identifiers in a row; name
    the first (fxc reports an unknown identifier there) instead of a bare syntax error. (name, span) or None."""
    if tok is None or tok.type != "IDENT" or getattr(tok, "start_pos", None) is None:
        return None
    m = re.compile(_DECL_START).search(text, max(0, tok.start_pos - 200), tok.start_pos)
    if m is None or m.group(1) in _KEYWORDS:
        return None
    after = text[tok.end_pos:tok.end_pos + 40].lstrip()
    if not after or after[0] not in ";=,[:)":
        return None
    start = m.start(1)
    line = text.count("\n", 0, start) + 1
    col = start - (text.rfind("\n", 0, start) + 1) + 1
    return m.group(1), pre.span(line, col, line, col + len(m.group(1)))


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
