"""The LALR(1) parser runtime for the tables in _generated/fx_parser.py: Lark's contextual lexer, LALR driver and
tree builder (propagate_positions, maybe_placeholders), cut down to what fxtool's grammar uses.

The classes and the algorithms are Lark's (Lark's standalone generator output, MPL-2.0; notice below), so trees,
positions and errors are those of the parser the lark library builds from grammars/fx.lark (a test compares them
on every sample and corpus effect). What differs is loading: everything a Lark parser computes when it is built
(terminal order, keyword folding, each state's lexer, the tree builder of each rule) was computed once by
tools/gen_parser.py and is read here from plain literals, so a cold start builds ~20 objects instead of ~30 000
and compiles one regular expression.

    This tool and its generated code use a separate license from Lark, and are subject to the terms of the
    Mozilla Public License, v. 2.0. If a copy of the MPL was not distributed with this file, You can obtain one
    at https://mozilla.org/MPL/2.0/.  (Lark: https://github.com/lark-parser/lark, Erez Shinan)
"""
import re


class LarkError(Exception):
    pass


class UnexpectedInput(LarkError):
    """A syntax error (Lark's classes and attributes: line, column, pos_in_stream)."""
    line: int
    column: int
    pos_in_stream = None
    state = None

    def get_context(self, text: str, span: int = 40) -> str:
        pos = self.pos_in_stream or 0
        start = max(pos - span, 0)
        end = pos + span
        before = text[start:pos].rsplit('\n', 1)[-1]
        after = text[pos:end].split('\n', 1)[0]
        return before + after + '\n' + ' ' * len(before.expandtabs()) + '^\n'


class UnexpectedCharacters(UnexpectedInput):
    def __init__(self, seq, lex_pos, line, column, allowed=None, state=None):
        self.line = line
        self.column = column
        self.pos_in_stream = lex_pos
        self.state = state
        self.allowed = allowed
        self.char = seq[lex_pos]
        self._context = self.get_context(seq)

    def __str__(self):
        message = (f"No terminal matches '{self.char}' in the current parser context, at line {self.line} col "
                   f"{self.column}")
        message += '\n\n' + self._context
        if self.allowed:
            message += _expected(self.allowed)
        return message


class UnexpectedToken(UnexpectedInput):
    def __init__(self, token, expected, state=None):
        self.line = getattr(token, 'line', '?')
        self.column = getattr(token, 'column', '?')
        self.pos_in_stream = getattr(token, 'start_pos', None)
        self.state = state
        self.token = token
        self.expected = expected

    def __str__(self):
        where = f"Unexpected token {self.token!r} at line {self.line}, column {self.column}.\n"
        return where + _expected(self.expected)


def _expected(names) -> str:
    return "Expected one of: \n\t* " + "\n\t* ".join(names) + "\n"


class Meta:
    """A tree's position: line, column, start_pos, end_line, end_column, end_pos once it covers any token."""

    def __init__(self):
        self.empty = True


class Tree:
    __match_args__ = ("data", "children")

    def __init__(self, data: str, children: list, meta=None) -> None:
        self.data = data
        self.children = children
        self._meta = meta

    @property
    def meta(self) -> Meta:
        if self._meta is None:
            self._meta = Meta()
        return self._meta

    def __repr__(self):
        return f'Tree({self.data!r}, {self.children!r})'

    def _pretty(self, level, indent_str):
        yield f'{indent_str * level}{self.data}'
        if len(self.children) == 1 and not isinstance(self.children[0], Tree):
            yield f'\t{self.children[0]}\n'
        else:
            yield '\n'
            for n in self.children:
                if isinstance(n, Tree):
                    yield from n._pretty(level + 1, indent_str)
                else:
                    yield f'{indent_str * (level + 1)}{n}\n'

    def pretty(self, indent_str: str = '  ') -> str:
        return ''.join(self._pretty(0, indent_str))

    def __eq__(self, other):
        try:
            return self.data == other.data and self.children == other.children
        except AttributeError:
            return False

    def __ne__(self, other):
        return not (self == other)

    def __hash__(self) -> int:
        return hash((self.data, tuple(self.children)))


class Token(str):
    __slots__ = ('column', 'end_column', 'end_line', 'end_pos', 'line', 'start_pos', 'type', 'value')
    __match_args__ = ('type', 'value')

    def __new__(cls, type, value, start_pos=None, line=None, column=None, end_line=None, end_column=None,
                end_pos=None):
        inst = str.__new__(cls, value)
        inst.type = type
        inst.start_pos = start_pos
        inst.value = value
        inst.line = line
        inst.column = column
        inst.end_line = end_line
        inst.end_column = end_column
        inst.end_pos = end_pos
        return inst

    @classmethod
    def new_borrow_pos(cls, type_, value, borrow_t):
        return cls(type_, value, borrow_t.start_pos, borrow_t.line, borrow_t.column, borrow_t.end_line,
                   borrow_t.end_column, borrow_t.end_pos)

    def __reduce__(self):
        return (self.__class__, (self.type, self.value, self.start_pos, self.line, self.column))

    def __repr__(self):
        return f'Token({self.type!r}, {self.value!r})'

    def __deepcopy__(self, memo):
        return Token(self.type, self.value, self.start_pos, self.line, self.column)

    def __eq__(self, other):
        if isinstance(other, Token) and self.type != other.type:
            return False
        return str.__eq__(self, other)

    __hash__ = str.__hash__


def _alternation(names, regexps) -> str:
    return '|'.join(f'(?P<{n}>{regexps[n]})' for n in names)


class _Scanner:
    """One state's lexer (Lark's BasicLexer after its scanner is built): the alternatives in order, keyword
    retyping (Lark's `unless` callbacks, as a dict from the keyword's text to its terminal), and, where the state's
    first matching alternative can be read off the root regex's match, what that needs (`shared`)."""
    __slots__ = ("_regex", "_tables", "names", "retype", "shared")

    def __init__(self, spec, tables):
        self.names, self.retype, self.shared = spec
        self._regex = None
        self._tables = tables

    def own_match(self, text, pos):
        """The state's own alternation (Lark's), compiled on first use."""
        if self._regex is None:
            self._regex = re.compile(_alternation(self.names, self._tables.TERMINALS))
        m = self._regex.match(text, pos)
        if m:
            return m.group(0), m.lastgroup
        return None


class Parser:
    """parse(text) -> Tree, raising UnexpectedToken / UnexpectedCharacters as Lark's LALR parser does. `postlex`
    is Lark's post-lexer interface: process(token stream) -> token stream (its always_accept terminals are already
    in the tables)."""

    def __init__(self, tables, postlex=None):
        self.tables = tables
        self.postlex = postlex
        # re's compiler is pure Python (~5 ms for this alternation): paid once, when the parser is first built
        self._root = re.compile(_alternation(tables.ROOT, tables.TERMINALS))
        self._rank = {name: i for i, name in enumerate(tables.ROOT)}
        self._single = {}
        self._scanners = [None] * len(tables.LEXERS)
        self._ignore = frozenset(tables.IGNORE)
        self._newlines = frozenset(tables.NEWLINES)
        self._callbacks = [None] * len(tables.RULES)

    # ---------------------------------------------------------------- lexer
    def _scanner(self, state):
        i = self.tables.STATE_LEXER[state]
        s = self._scanners[i]
        if s is None:
            s = self._scanners[i] = _Scanner(self.tables.LEXERS[i], self.tables)
        return s

    def _single_regex(self, name):
        r = self._single.get(name)
        if r is None:
            r = self._single[name] = re.compile(self.tables.TERMINALS[name])
        return r

    def _match(self, scanner, text, pos):
        """The state's first matching alternative at pos, (text, terminal) or None. The root regex takes the first
        of all terminals that matches; a state's alternatives are the root's restricted to its terminals, in the
        same order, plus keywords the root folds into a terminal the state lacks (`=` into ASSIGN_OP). So when the
        root matched T, the state has T and none of those extra keywords ahead of T starts the text, T is the
        state's match too; otherwise the state's alternatives are tried in order (strings directly, a regex of
        the root's ahead of T cannot match, one after T alone), as its own alternation would."""
        shared = scanner.shared
        if shared is None:
            return scanner.own_match(text, pos)
        m = self._root.match(text, pos)
        if m is None:
            return scanner.own_match(text, pos)
        name = m.lastgroup
        before, order = shared
        ahead = before.get(name)
        if ahead is not None and not any(text.startswith(s, pos) for s in ahead):
            return m.group(0), name
        rank = self._rank
        t_rank = rank[name]
        for alt, string in order:
            if string is not None:
                if text.startswith(string, pos):
                    return string, alt
            elif alt == name:
                return m.group(0), name
            elif rank[alt] > t_rank:
                m2 = self._single_regex(alt).match(text, pos)
                if m2:
                    return m2.group(0), alt
        return scanner.own_match(text, pos)

    def _lex(self, text, state_stack):
        """Lark's ContextualLexer.lex: each token by the lexer of the parser state it will be fed to."""
        ignore, newlines = self._ignore, self._newlines
        end = len(text)
        pos, line, line_start = 0, 1, 0
        while pos < end:
            scanner = self._scanner(state_stack[-1])
            while True:  # one token, after any ignored ones (Lark's BasicLexer.next_token)
                res = self._match(scanner, text, pos)
                if res is None:
                    allowed = set(scanner.names) - ignore or {"<END-OF-FILE>"}
                    err = UnexpectedCharacters(text, pos, line, pos - line_start + 1, allowed=allowed)
                    tok = self._root_token(text, pos, line, line_start)
                    if tok is None:
                        raise err
                    raise UnexpectedToken(tok, err.allowed)
                value, type_ = res
                start, start_line, column = pos, line, pos - line_start + 1
                if type_ in newlines:
                    n = value.count('\n')
                    if n:
                        line += n
                        line_start = pos + value.rindex('\n') + 1
                pos += len(value)
                if type_ not in ignore:
                    t = Token(type_, value, start, start_line, column, line, pos - line_start + 1, pos)
                    retype = scanner.retype.get(type_)
                    if retype is not None:
                        kw = retype.get(value)
                        if kw is not None:
                            t.type = kw
                    yield t
                    break
                if pos >= end:
                    return

    def _root_token(self, text, pos, line, line_start):
        """What the root lexer reads at pos (skipping ignored text), for the error a state's lexer could not
        match there (Lark reports it as an unexpected token), or None."""
        root = self._root
        retype = self.tables.ROOT_RETYPE
        while pos < len(text):
            m = root.match(text, pos)
            if m is None:
                return None
            value, type_ = m.group(0), m.lastgroup
            start, start_line, column = pos, line, pos - line_start + 1
            if type_ in self._newlines:
                n = value.count('\n')
                if n:
                    line += n
                    line_start = pos + value.rindex('\n') + 1
            pos += len(value)
            if type_ not in self._ignore:
                t = Token(type_, value, start, start_line, column, line, pos - line_start + 1, pos)
                kw = retype.get(type_, {}).get(value)
                if kw is not None:
                    t.type = kw
                return t
        return None

    # ---------------------------------------------------------------- parser
    def parse(self, text: str, postlex=None, trace=None):
        """The tree of `text`. `postlex` replaces the parser's post-lexer for this parse; `trace` (a list) gets the
        first token (None before any) and, once the last token is in, the state stack it left (what the
        incremental front end needs to tell whether a declaration may end there, front/incremental.py)."""
        tables = self.tables
        states, rules = tables.STATES, tables.RULES
        end_state = tables.END
        callbacks = self._callbacks
        state_stack = [tables.START]
        value_stack = []
        stream = self._lex(text, state_stack)
        postlex = postlex or self.postlex
        if postlex is not None:
            stream = postlex.process(stream)
        token = None
        if trace is not None:
            trace[:] = [None, None]
            stream = _first_noted(stream, trace)
        for token in stream:
            while True:
                actions = states[state_stack[-1]]
                a = actions.get(token.type)
                if a is None:
                    raise UnexpectedToken(token, {s for s in actions if s.isupper()})
                if a >= 0:  # shift
                    state_stack.append(a)
                    value_stack.append(token)
                    break
                self._reduce(~a, rules, states, state_stack, value_stack, callbacks)
        if trace is not None:
            trace[1] = tuple(state_stack)
        token = Token.new_borrow_pos('$END', '', token) if token else Token('$END', '', 0, 1, 1)
        while True:
            actions = states[state_stack[-1]]
            a = actions.get('$END')
            if a is None or a >= 0:  # no $END here (a shift of $END does not occur in an LALR table)
                raise UnexpectedToken(token, {s for s in actions if s.isupper()})
            self._reduce(~a, rules, states, state_stack, value_stack, callbacks)
            if state_stack[-1] == end_state:
                return value_stack[-1]

    def _reduce(self, r, rules, states, state_stack, value_stack, callbacks):
        origin, size = rules[r][0], rules[r][1]
        if size:
            children = value_stack[-size:]
            del state_stack[-size:]
            del value_stack[-size:]
        else:
            children = []
        cb = callbacks[r]
        if cb is None:
            cb = callbacks[r] = _tree_builder(rules[r])
        state_stack.append(states[state_stack[-1]][origin])
        value_stack.append(cb(children))


def _first_noted(stream, trace):
    """The token stream, with its first token put in trace[0] (the rest pass through untouched)."""
    for tok in stream:
        trace[0] = tok
        yield tok
        break
    yield from stream


def _tree_builder(rule):
    """Lark's ParseTreeBuilder callback for one rule: PropagatePositions around the child filter (dropping
    filtered-out tokens, splicing in the children of inlined `_rule`s, None for a missing [optional] item) around
    ExpandSingleChild (`?rule` with one child) around the Tree. `include` is ((index, expand), ...) without
    placeholders, ((index, expand, nones_before), ...) with them; None: the children as they are."""
    _origin, _size, name, expand1, include, nones_after = rule

    if include is None:
        def filtered(children):
            return children
    elif nones_after is None:  # ChildFilterLALR_NoPlaceholders
        def filtered(children):
            out = []
            for i, to_expand in include:
                if to_expand:
                    if out:
                        out += children[i].children
                    else:
                        out = children[i].children
                else:
                    out.append(children[i])
            return out
    else:  # ChildFilterLALR
        def filtered(children):
            out = []
            for i, to_expand, add_none in include:
                if add_none:
                    out += [None] * add_none
                if to_expand:
                    if out:
                        out += children[i].children
                    else:
                        out = children[i].children
                else:
                    out.append(children[i])
            if nones_after:
                out += [None] * nones_after
            return out

    def build(children):
        kept = filtered(children)
        if expand1 and len(kept) == 1:
            res = kept[0]
        else:
            res = Tree(name, kept)
        if isinstance(res, Tree):
            _propagate_positions(res.meta, children)
        return res
    return build


def _propagate_positions(res_meta, children) -> None:
    """Lark's PropagatePositions: a tree spans its first to its last positioned child (a token, or a tree that
    covers any). Lark reads a child tree's `container_*` positions where it has them, else its own: every tree
    this builder positions gets both at once, so those are read directly (and a token's own)."""
    for c in children:
        if isinstance(c, Token):
            line, column, start_pos = c.line, c.column, c.start_pos
            break
        if isinstance(c, Tree):
            m = c.meta
            if not m.empty:
                line, column, start_pos = m.container_line, m.container_column, m.container_start_pos
                break
    else:
        return  # no positioned child (so no last one either)
    if not hasattr(res_meta, 'line'):
        res_meta.line, res_meta.column, res_meta.start_pos = line, column, start_pos
        res_meta.empty = False
    res_meta.container_line, res_meta.container_column, res_meta.container_start_pos = line, column, start_pos
    for c in reversed(children):
        if isinstance(c, Token):
            end_line, end_column, end_pos = c.end_line, c.end_column, c.end_pos
            break
        if isinstance(c, Tree):
            m = c.meta
            if not m.empty:
                end_line, end_column, end_pos = m.container_end_line, m.container_end_column, m.container_end_pos
                break
    if not hasattr(res_meta, 'end_line'):
        res_meta.end_line, res_meta.end_column, res_meta.end_pos = end_line, end_column, end_pos
        res_meta.empty = False
    res_meta.container_end_line, res_meta.container_end_column, res_meta.container_end_pos = (
        end_line, end_column, end_pos)
