"""Where each name of an analysed effect is declared and used: occurrences, macros, symbols and folding ranges."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

from ..ir import nodes as N
from .text import Lines, blank_comments

_DEFINE = re.compile(r"^[ \t]*#[ \t]*define[ \t]+([A-Za-z_][A-Za-z0-9_]*)(\([^)]*\))?[ \t]*(.*)$", re.M)
_TECHNIQUE = re.compile(r"\b(technique(?:10|11)?)\b\s*([A-Za-z_][A-Za-z0-9_]*)?")
_PASS = re.compile(r"\bpass\b\s*([A-Za-z_][A-Za-z0-9_]*)?")
_IF = re.compile(r"^[ \t]*#[ \t]*(if|ifdef|ifndef|elif|else|endif)\b")


@dataclass(frozen=True)
class Occurrence:
    """A name at a place: `target` is the model object named (Variable, Function, StructType, StructField,
    Technique, Pass, Typedef) or ("intrinsic", name) / ("macro", name)."""
    file: str
    line: int
    col: int
    end_col: int
    target: object
    declaration: bool = False
    node: object = field(default=None, compare=False)  # the expression (VarRef, Member...) where it is one

    def contains(self, file: str, line: int, col: int) -> bool:
        return file == self.file and line == self.line and self.col <= col <= self.end_col


@dataclass
class Macro:
    name: str
    params: str  # "(a, b)" or ""
    body: str
    file: str
    line: int
    col: int


class Index:
    """Every occurrence in the files of one analysis (Analysis.files), built once per run."""

    def __init__(self, effect, files: dict):
        self.effect = effect
        self.files = files  # absolute path -> text
        self.lines = {p: Lines(t) for p, t in files.items()}
        self.occurrences: list = []
        self.macros: dict = {}
        self.technique_names: dict = {}  # id(Technique) -> (line, col) of its name
        self.pass_names: dict = {}
        for path, text in files.items():
            for m in _DEFINE.finditer(text):
                line, col = self.lines[path].position(m.start(1))
                self.macros.setdefault(m.group(1), Macro(m.group(1), m.group(2) or "", m.group(3).strip(), path,
                                                         line, col))
        if effect is not None:
            self._build(effect)

    # ------------------------------------------------------------------ building
    def _add(self, span, target, name: str, declaration: bool = False, node=None) -> None:
        """The occurrence of `name` at `span` when the text there reads as the name (not a macro expanding to it)."""
        lines = self.lines.get(span.file)
        if lines is None or span.line < 1:
            return
        s = lines.line(span.line)
        col = span.col
        if s[col - 1:col - 1 + len(name)] != name:
            if span.end_line == span.line and s[span.end_col - 1 - len(name):span.end_col - 1] == name:
                col = span.end_col - len(name)  # a member: the name ends the span
            else:
                return
        self.occurrences.append(Occurrence(span.file, span.line, col, col + len(name), target, declaration, node))

    def _find_on_line(self, file, line, start_col, name, target) -> None:
        lines = self.lines.get(file)
        if lines is None:
            return
        m = re.compile(r"\b%s\b" % re.escape(name)).search(lines.line(line), max(start_col - 1, 0))
        if m:
            self.occurrences.append(Occurrence(file, line, m.start() + 1, m.end() + 1, target))

    def _build(self, effect) -> None:
        for g in effect.globals:
            if g.synthetic:
                continue
            self._add(g.span, g, g.name, True)
            if g.init is not None:
                self._expr(g.init)
            for st in g.states:
                if isinstance(st.value, N.Variable):
                    self._find_on_line(st.span.file, st.span.line, st.span.col + len(st.name), st.value.name,
                                       st.value)
                if st.expr is not None:
                    self._expr(st.expr)
        for s in effect.structs:
            self._add(s.span, s, s.name, True)
            for f in s.fields:
                self._add(f.span, f, f.name, True)
        for t in effect.typedefs:
            self._add(t.span, t, t.name, True)
        for fn in effect.functions:
            self._add(fn.span, fn, fn.name, True)
            for p in fn.params:
                self._add(p.span, p, p.name, True)
            for v in fn.locals:
                if not v.synthetic:
                    self._add(v.span, v, v.name, True)
            if fn.body is not None:
                self._expr(fn.body)
        for t in effect.techniques:
            self._named_block(t, _TECHNIQUE, 2, self.technique_names)
            for p in t.passes:
                self._named_block(p, _PASS, 1, self.pass_names)
                for st in p.states:
                    if isinstance(st.value, N.ShaderBinding):
                        self._find_on_line(st.span.file, st.span.line, st.span.col + len(st.name),
                                           st.value.function.name, st.value.function)
                        for a in st.value.args:
                            self._expr(a)
                    elif st.expr is not None:
                        self._expr(st.expr)
        # type names in declarations are not in the model: every word that names a struct or typedef is one
        types = {s.name: s for s in effect.structs} | {t.name: t for t in effect.typedefs}
        declared = {(o.file, o.line, o.col) for o in self.occurrences}
        for path, lines in self.lines.items() if types else ():
            for line, col, word in lines.words(types):
                if word in types and (path, line, col) not in declared:
                    self.occurrences.append(Occurrence(path, line, col, col + len(word), types[word]))

    def _named_block(self, node, rx, group: int, names: dict) -> None:
        lines = self.lines.get(node.span.file)
        if lines is None:
            return
        m = rx.match(lines.line(node.span.line), node.span.col - 1)
        if m and m.group(group):
            names[id(node)] = (node.span.line, m.start(group) + 1)
            self.occurrences.append(Occurrence(node.span.file, node.span.line, m.start(group) + 1,
                                               m.end(group) + 1, node, True))

    def _expr(self, root) -> None:
        for n in N.walk(root):
            if isinstance(n, N.VarRef):
                self._add(n.span, n.var, n.var.name, node=n)
            elif isinstance(n, N.Call):
                self._add(n.span, n.function, n.function.name, node=n)
            elif isinstance(n, N.IntrinsicCall):
                self._add(n.span, ("intrinsic", n.name), n.name, node=n)
            elif isinstance(n, N.Member):
                self._add(n.span, n.field, n.field.name, node=n)

    # ------------------------------------------------------------------ queries
    def at(self, file: str, line: int, col: int):
        """The occurrence at a position (the narrowest), or None."""
        best = None
        for o in self.occurrences:
            if o.contains(file, line, col) and (best is None or o.end_col - o.col < best.end_col - best.col):
                best = o
        return best

    def macro_at(self, file: str, line: int, col: int):
        lines = self.lines.get(file)
        w = lines.word_at(line, col) if lines else None
        return self.macros.get(w[0]) if w else None

    def references(self, target) -> list:
        return [o for o in self.occurrences if o.target is target or (isinstance(target, tuple) and o.target == target)]

    def declaration(self, target):
        for o in self.occurrences:
            if o.declaration and o.target is target:
                return o
        return None

    def macro_references(self, name: str) -> list:
        out = []
        for path, lines in self.lines.items():
            for line, col, word in lines.words((name,)):
                if word == name:
                    out.append(Occurrence(path, line, col, col + len(name), ("macro", name)))
        return out


def enclosing_function(effect, file: str, line: int, col: int):
    """The defined function whose body holds the position (its name line up to the body's closing brace)."""
    best = None
    for fn in getattr(effect, "functions", []) or []:
        b = fn.body
        if b is None or fn.span.file != file:
            continue
        if (fn.span.line, fn.span.col) <= (line, col) <= (b.span.end_line, b.span.end_col):
            if best is None or fn.span.line > best.span.line:
                best = fn
    return best


def folding_ranges(lines: Lines) -> list:
    """(start line, end line) 1-based: technique and pass blocks, function and struct bodies, `#if` regions."""
    out = []
    for m in re.finditer(r"\b(technique(?:10|11)?|pass|struct)\b|\)\s*(?::\s*\w+\s*)?\{", blank_comments(lines.text)):
        line, col = lines.position(m.start())
        end = lines.block_end(line, col, stop=";" if m.group(1) == "struct" else "")
        if end and end[0] > line:
            out.append((line, end[0]))
    stack = []
    for i, s in enumerate(lines.lines, 1):
        m = _IF.match(s)
        if not m:
            continue
        kw = m.group(1)
        if kw in ("if", "ifdef", "ifndef"):
            stack.append(i)
        elif kw in ("elif", "else") and stack:
            start = stack.pop()
            if i - 1 > start:
                out.append((start, i - 1))
            stack.append(i)
        elif kw == "endif" and stack:
            start = stack.pop()
            if i > start:
                out.append((start, i))
    return sorted(set(out))
