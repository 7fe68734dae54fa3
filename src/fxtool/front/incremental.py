"""The incremental parser: preprocessed text split at top-level declarations, each piece's parse cached by its text.

An editor changes one declaration at a time; the language server parses the buffer again after each edit. Here the
text is cut at line starts after a `;` or `}` at bracket depth 0, each piece is parsed on its own (its cached parse
reused where its text, and what the post-lexer knows of the names declared before it, are the same), and the
pieces' declarations are put together into the tree of the whole text, their positions shifted to where the piece
now stands. The result is that of parsing the whole text, errors included (tests/front/test_incremental.py
compares them on every sample and corpus effect, edited at random places), because a cut is kept only where the
whole parse would cut too:

- a piece whose parse runs out of text (an annotation's `;`, `struct S {...}` then `s;` on the next line) is
  parsed together with the next one;
- a piece that fails at its first token is parsed together with the one before (the whole parse reads that token
  in the state where the declaration before ended, not in the start state);
- a piece that parsed is kept apart from the next only if the whole parse, reading the next piece's first token
  where the piece's own parse read its end, would make the same reductions up to a finished top-level declaration
  (`cbuffer B {...}` then `;` is one declaration, not two) with the same lexer. From the state after a finished
  top-level declaration the LALR tables act as from the start state (the same shifts and gotos, tested).

The post-lexer's state between declarations is the set of struct and typedef names and of type words declared as
variables (parser.TypeNames); a piece's key holds the part of it that the piece's text can see."""
from __future__ import annotations

import re

from .lalr import Token, Tree, UnexpectedCharacters, UnexpectedToken, _propagate_positions
from .parser import TypeNames, _TooDeep, get_parser

# what can hide a `;`, `}` or newline from the cut: strings and comments (the lexer's), and brackets
_LEXEME = re.compile(r'"(?:[^"\\\n]|\\.)*"?|//[^\n]*|(?s:/\*.*?(?:\*/|\Z))|[{}()\[\];\n]')
_OPEN, _CLOSE = frozenset("{(["), frozenset("})]")
KEEP_RUNS = 2  # a cached piece unused in this many runs is dropped (a run in recovery mode parses many times)


def cuts(text: str) -> list:
    """The offsets where pieces start: 0, and each line start after a `;` or `}` at bracket depth 0 (outside
    strings and comments) that has more than white space after it."""
    out = [0]
    depth, last = 0, ""
    for m in _LEXEME.finditer(text):
        ch = m.group()
        if ch == "\n":
            if depth == 0 and last in (";", "}"):
                out.append(m.end())
                last = ""
        elif ch in _OPEN:
            depth += 1
            last = ch
        elif ch in _CLOSE:
            depth = max(0, depth - 1)
            last = ch
        elif ch == ";":
            last = ch
        elif ch[0] == '"':
            last = '"'
    while len(out) > 1 and not text[out[-1]:].strip():
        out.pop()
    return out


class _Piece:
    """One piece's parse: its declarations (positions as shifted for `line`, `pos`), the parser's state stack at its
    end, its first token (type, offset) and the names it declared; or the exception its parse raised."""
    __slots__ = ("children", "line", "pos", "states", "first", "declared", "names", "error", "used")

    def __init__(self):
        self.children = self.states = self.first = self.error = None
        self.line = self.pos = 0
        self.declared = self.names = frozenset()
        self.used = 0


class Pieces:
    """The cache of piece parses, for one document edited again and again (the language server keeps one per root
    effect). `parse(text)` gives the tree `get_parser().parse(text)` gives, or raises what it raises; `new_run()`
    starts the parses of one run (parser.parse calls it: a run in recovery mode parses again after each error)."""

    def __init__(self):
        self._cache: dict = {}
        self._run = 0
        self.parsed = self.reused = 0  # pieces parsed / taken from the cache by the last parse (for the tests)
        self._spans: tuple = ("", {})  # the name of the text and its spans of the last run (span_reuse)
        self.lowerings: list = []  # the last runs' lowerings of the text (front/lower/reuse.py), newest first

    def new_run(self) -> None:
        """Drop the pieces no parse of the last KEEP_RUNS runs used, and count the parses after as a new run."""
        old = self._run - KEEP_RUNS
        if any(p.used <= old for p in self._cache.values()):
            self._cache = {k: p for k, p in self._cache.items() if p.used > old}
        self._run += 1

    def span_reuse(self, name: str) -> tuple:
        """(the last run's spans, this run's) for Preprocessed._span_reuse of an identity-mapped text named `name`:
        a position that keeps its place keeps its (immutable) Span, and only the two last runs' are held."""
        last_name, last = self._spans
        now: dict = {}
        self._spans = (name, now)
        return (last if last_name == name else {}), now

    def parse(self, text: str):
        self.parsed = self.reused = 0
        parser = get_parser()
        starts = cuts(text) + [len(text)]
        n = len(starts) - 1
        lines = [1]
        for k in range(1, n):
            lines.append(lines[-1] + text.count("\n", starts[k - 1], starts[k]))
        declared, names = set(TypeNames.lost_types), set()
        seen: dict = {}  # piece text -> how often it came so far (equal texts get their own trees)
        done: list = []  # (first piece index, _Piece) of the pieces kept
        i = 0
        while i < n:
            j = i + 1
            while True:
                piece = self._piece(parser, text[starts[i]:starts[j]], declared, names, seen)
                if done and (piece.first is None or piece.error is not None and _at_first(piece)
                             or not _ends_before(parser, done[-1][1].states, piece.first[0],
                                                 text[starts[i]:starts[j]])):
                    # the cut before this piece is not one the whole parse makes: parse it with the one before
                    i, prev = done.pop()
                    declared -= prev.declared
                    names -= prev.names
                    continue
                if piece.error is not None:
                    if j < n and _at_end(piece):
                        j += 1  # a declaration that goes on into the next piece
                        continue
                    raise _shifted_error(piece.error, lines[i] - 1, starts[i])
                break
            _place(piece, lines[i] - 1, starts[i])
            done.append((i, piece))
            declared |= piece.declared
            names |= piece.names
            i = j
        children = [c for _, p in done for c in p.children]
        tree = Tree("start", children)
        _propagate_positions(tree.meta, children)
        return tree

    def _piece(self, parser, text: str, declared: set, names: set, seen: dict) -> _Piece:
        k = seen.get(text, 0)
        seen[text] = k + 1
        key = (text, k, frozenset(d for d in declared if d in text), frozenset(d for d in names if d in text))
        piece = self._cache.get(key)
        if piece is not None:
            self.reused += 1
            piece.used = self._run
            return piece
        self.parsed += 1
        piece = _Piece()
        post = TypeNames(key[2], key[3])
        trace: list = []
        try:
            tree = parser.parse(text, post, trace)
            piece.children = tree.children
            piece.states = trace[1]
            piece.declared = frozenset(post.declared - key[2] - TypeNames.lost_types)
            piece.names = frozenset(post.names - key[3])
        except (UnexpectedToken, UnexpectedCharacters, _TooDeep) as e:
            piece.error = e
        first = trace[0] if trace else None
        piece.first = None if first is None else (first.type, first.start_pos)
        piece.used = self._run
        self._cache[key] = piece
        return piece


def _at_end(piece: _Piece) -> bool:
    """Whether the piece's parse failed at the end of its text (it wants more)."""
    e = piece.error
    return isinstance(e, UnexpectedToken) and e.token is not None and e.token.type == "$END"


def _at_first(piece: _Piece) -> bool:
    """Whether the piece's parse failed at (or before) its first token, where the start state's lexer and actions
    stand in for those of the state the declaration before ended in."""
    e = piece.error
    if piece.first is None:
        return True
    if isinstance(e, UnexpectedToken):
        tok = e.token
        return tok is not None and tok.type != "$END" and tok.start_pos is not None and tok.start_pos <= piece.first[1]
    if isinstance(e, UnexpectedCharacters):
        return e.pos_in_stream <= piece.first[1]
    return False


def _ends_before(parser, states: tuple, token_type: str, after: str) -> bool:
    """Whether the whole parse, reading the text `after` (whose first token the start state's lexer and the
    post-lexer read as `token_type`) where a piece's own parse (which left `states`) read its end, reads the same
    first token and makes the same reductions as at the end, up to and with the one that adds a finished top-level
    declaration to the list."""
    tables = parser.tables
    rows, rules = tables.STATES, tables.RULES
    end, start = states[-1], tables.START
    if tables.LEXERS[tables.STATE_LEXER[end]] != tables.LEXERS[tables.STATE_LEXER[start]]:
        if _first_token(parser, end, after) != _first_token(parser, start, after):
            return False
    stack = list(states)
    while True:
        row = rows[stack[-1]]
        a = row.get("$END")
        if a is None or a >= 0 or row.get(token_type) != a:
            return False
        origin, size = rules[~a][0], rules[~a][1]
        if origin == "__start_star_0":
            return True
        if size:
            del stack[-size:]
        stack.append(rows[stack[-1]][origin])


def _first_token(parser, state: int, text: str):
    """The first token the lexer of parser state `state` reads in `text`, as (type, text, offset), or None."""
    try:
        for tok in parser._lex(text, [state]):
            return tok.type, str(tok), tok.start_pos
    except (UnexpectedToken, UnexpectedCharacters):
        pass
    return None


def _place(piece: _Piece, line: int, pos: int) -> None:
    """Shift the piece's trees and tokens so that it stands `line` lines and `pos` characters into the text."""
    dl, dp = line - piece.line, pos - piece.pos
    if dl == 0 and dp == 0:
        return
    piece.line, piece.pos = line, pos
    todo = list(piece.children)
    while todo:
        node = todo.pop()
        if type(node) is Tree:
            m = node._meta
            if m is not None and not m.empty:
                m.line += dl
                m.end_line += dl
                m.container_line += dl
                m.container_end_line += dl
                m.start_pos += dp
                m.end_pos += dp
                m.container_start_pos += dp
                m.container_end_pos += dp
            todo.extend(node.children)
        elif node is not None:
            node.line += dl
            node.end_line += dl
            node.start_pos += dp
            node.end_pos += dp


def _shifted_token(tok, dl: int, dp: int):
    if tok is None or tok.line is None:
        return tok
    return Token(tok.type, tok.value, tok.start_pos + dp, tok.line + dl, tok.column, tok.end_line + dl,
                 tok.end_column, tok.end_pos + dp)


def _shifted_error(e, dl: int, dp: int):
    """A copy of a piece's parse error, its positions those of the whole text."""
    if isinstance(e, _TooDeep):
        return _TooDeep(_shifted_token(e.tok, dl, dp))
    if isinstance(e, UnexpectedToken):
        return UnexpectedToken(_shifted_token(e.token, dl, dp), e.expected, e.state)
    out = UnexpectedCharacters.__new__(UnexpectedCharacters)
    out.__dict__.update(e.__dict__)
    out.line, out.pos_in_stream = e.line + dl, e.pos_in_stream + dp
    return out
