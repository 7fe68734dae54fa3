"""Which macro names can change a pass: read from the text of a loaded effect, so other define sets can skip a parse.

After one define set of an effect is built, `pass_influence` gives, per pass, a set U of names such that
another define set that gives every name in U the same value (or leaves it undefined alike) preprocesses to
the same code for that pass: the pass is then that build's output (`same_as`) without being parsed.

U is grown to a fixed point over the source text (comments and strings blanked), conservatively:
- the text of the pass block and its technique's header, and of every top-level declaration (function,
  global, struct, typedef) whose name is in U, from its name to its end (`;` or the body's `}`), with both
  arms of any `#if` inside it: its identifiers join U;
- a conditional region (`#if`/`#ifdef`/`#ifndef` to its `#endif`) counts when it overlaps that text, when it
  declares or `#define`s/`#undef`s a name in U (an overload, a field, a macro the pass uses), or when it could
  change the file's structure (an `#include`, `#error`, `#line` or `#pragma`, unbalanced brackets in an arm,
  a technique or pass); then every name its conditions test joins U;
- a `#define` of a name in U adds the identifiers of its body, and a define given to the build adds those
  of its value.
Regions are read in both arms whatever the defines, so the result holds for every define set that agrees on U
(what the first set does not compile is not seen: a merged set is not checked for errors in code its pass
never uses).
"""
from __future__ import annotations

import bisect
import re

from .scan import COMMENT_OR_STRING

_IDENT = re.compile(r"[A-Za-z_]\w*")
_DIRECTIVE = re.compile(r"[ \t]*#[ \t]*([A-Za-z_]\w*)?(.*)")
# An identifier that a declaration could introduce: followed by ( ; = [ : , { < (at the region's own depth).
_DECLARED = re.compile(r"([A-Za-z_]\w*)\s*(?=[(;=\[:,{<])")
_STRUCTURE = {"technique", "technique9", "technique10", "technique11", "pass", "Technique", "Pass"}
_HAZARD_DIRECTIVES = {"include", "error", "line", "pragma", "import"}
_OPEN, _CLOSE = "([{", ")]}"


def _blank(m):
    return re.sub(r"[^\n]", " ", m.group())


class _Region:
    __slots__ = ("start", "end", "tested", "names", "top", "hazard", "arm_depth")

    def __init__(self, start):
        self.start, self.end = start, None
        self.tested, self.names, self.top = set(), set(), set()  # top: what a top-level declaration can name
        self.hazard = False
        self.arm_depth = [0, 0, 0]


class FileText:
    """One source file, read for the analysis: code with directive lines blanked, regions, #defines."""

    def __init__(self, text: str):
        text = COMMENT_OR_STRING.sub(_blank, text.replace("\r\n", "\n").replace("\r", "\n"))
        lines = text.split("\n")
        self.regions: list = []
        self.defines: list = []  # (name, identifiers of the body)
        self.directives: list = []  # (line, the directive's text, continuations joined)
        code_lines = list(lines)
        stack: list = []
        self.depth, self.skewed = 0, False  # brace depth at the current line; skewed: it cannot be trusted
        i = 0
        while i < len(lines):
            m = _DIRECTIVE.match(lines[i])
            first = i
            if m is None:
                self._count(stack, lines[i])
                i += 1
                continue
            body = lines[i]
            while body.endswith("\\") and i + 1 < len(lines):  # a continued directive
                i += 1
                body = body[:-1] + " " + lines[i]
            for k in range(first, i + 1):
                code_lines[k] = ""
            self.directives.append((first + 1, " ".join(body.split())))
            m = _DIRECTIVE.match(body)
            name, rest = m.group(1) or "", m.group(2)
            idents = set(_IDENT.findall(rest))
            line = first + 1
            if name in ("if", "ifdef", "ifndef"):
                r = _Region(line)
                r.tested |= idents
                stack.append(r)
            elif name in ("elif", "else") and stack:
                r = stack[-1]
                r.tested |= idents
                if any(r.arm_depth):
                    r.hazard = self.skewed = True
                r.arm_depth = [0, 0, 0]
            elif name == "endif" and stack:
                r = stack.pop()
                r.end = line
                if any(r.arm_depth):
                    r.hazard = self.skewed = True
                self.regions.append(r)
                for outer in stack:
                    outer.names |= r.names
                    outer.top |= r.top
                    outer.hazard |= r.hazard
            else:
                if name in ("define", "undef"):
                    mm = _IDENT.match(rest.strip())
                    if mm:
                        for r in stack:
                            r.names.add(mm.group())
                            r.top.add(mm.group())
                        if name == "define":
                            self.defines.append((mm.group(), idents - {mm.group()}))
                elif name in _HAZARD_DIRECTIVES or name == "":
                    for r in stack:
                        r.hazard = True
            i += 1
        for r in stack:  # unterminated
            r.end, r.hazard = len(lines), True
            self.regions.append(r)
            self.skewed = True
        if self.skewed or self.depth != 0:
            for r in self.regions:  # brace depth unknown: any name a region's text declares may be top level
                r.top = r.names
        self.lines = code_lines
        self.code = "\n".join(code_lines)
        self.starts = [0]
        for ln in code_lines:
            self.starts.append(self.starts[-1] + len(ln) + 1)

    def _count(self, stack, line):
        depth = self.depth
        self.depth += line.count("{") - line.count("}")
        if self.depth < 0:
            self.skewed = True
        if not stack:
            return
        words = set(_IDENT.findall(line))
        declared, top = set(), set()
        for m in _DECLARED.finditer(line):
            declared.add(m.group(1))
            if depth + line.count("{", 0, m.start()) - line.count("}", 0, m.start()) <= 0:
                top.add(m.group(1))
        hazard = bool(words & _STRUCTURE)
        for r in stack:
            r.names |= declared
            r.top |= top
            r.hazard |= hazard
            for k, (o, c) in enumerate(zip(_OPEN, _CLOSE)):
                r.arm_depth[k] += line.count(o) - line.count(c)

    def line_of(self, offset: int) -> int:
        return bisect.bisect_right(self.starts, offset)

    def extent(self, line: int, col: int, block: bool) -> tuple:
        """(first, last) line of the declaration whose name is at (line, col): to the first `;` at depth 0, or
        for a block (function, technique, pass) to the `}` closing its body when a `{` comes first."""
        code = self.code
        i = self.starts[line - 1] + col - 1 if 0 < line <= len(self.lines) else len(code)
        depth = 0
        n = len(code)
        while i < n:
            c = code[i]
            if c in _OPEN:
                depth += 1
            elif c in _CLOSE:
                depth -= 1
                if depth <= 0 and c == "}" and block:
                    break
                if depth < 0:
                    break
            elif c == ";" and depth == 0:
                break
            i += 1
        return line, self.line_of(i)

    def identifiers(self, first: int, last: int) -> set:
        return set(_IDENT.findall("\n".join(self.lines[first - 1:last])))

    def statements(self):
        """(first line, text, names declared at its top level) of each top-level declaration, in order: up to a
        `;` at depth 0, or a `}` back at depth 0 that no `;` follows (a function body, a technique)."""
        code, n = self.code, len(self.code)
        start = depth = 0
        i = 0
        while i < n:
            c = code[i]
            end = None
            if c in _OPEN:
                depth += 1
            elif c in _CLOSE:
                depth = max(0, depth - 1)
                if depth == 0 and c == "}":
                    j = i + 1
                    while j < n and code[j].isspace():
                        j += 1
                    if j >= n or code[j] != ";":
                        end = i + 1
            elif c == ";" and depth == 0:
                end = i + 1
            if end is not None or i == n - 1:
                end = end or n
                text = code[start:end]
                if text.strip():
                    first = start + len(text) - len(text.lstrip())
                    yield self.line_of(first), " ".join(text.split()), set(_DECLARED.findall(_top_level(text)))
                start = end
            i += 1


def _top_level(text: str) -> str:
    """`text` with everything inside braces blanked (what remains declares the statement's names)."""
    out, depth = [], 0
    for c in text:
        if c == "{":
            depth += 1
            out.append(c if depth == 1 else " ")
        elif c == "}":
            depth -= 1
            out.append(c if depth == 0 else " ")
        else:
            out.append(c if depth == 0 else " ")
    return "".join(out)


def fingerprint(t: FileText, names) -> str:
    """A hash of what of an included file (`t`, its FileText) can reach passes that depend only on `names`: every
    directive, and every top-level declaration that declares one of them, with its line. Equal fingerprints of
    the old and the new text of an edited header mean those passes compile the same (no parse needed to know)."""
    import hashlib
    h = hashlib.blake2b(digest_size=20)
    for line, d in t.directives:
        h.update(f"#{line}:{d}\n".encode())
    for line, stmt, declared in t.statements():
        if declared & names:
            h.update(f"{line}:{stmt}\n".encode())
    return h.hexdigest()


def _overlaps(spans: list, start: int, end: int) -> bool:
    return any(a <= end and start <= b for a, b in spans)


def pass_influence(effect, technique, p, defines: dict, texts: dict) -> set:
    """The names whose values can change what `p` (of `technique`) compiles to; `texts` caches FileText by file."""
    files = effect.source.files if effect.source is not None else effect.files

    def ft(name):
        t = texts.get(name)
        if t is None and name in files:
            t = texts[name] = FileText(files[name])
        return t

    decls = [(f.name, f.span, True) for f in effect.functions]
    decls += [(g.name, g.span, False) for g in effect.globals]
    decls += [(s.name, s.span, False) for s in effect.structs if getattr(s, "span", None) is not None]
    decls += [(t.name, t.span, False) for t in effect.typedefs]
    covered: dict = {}  # file -> [(first, last)]
    used: set = set(_STRUCTURE)

    def cover(span, block, upto=None):
        t = ft(span.file)
        if t is None:
            return
        first, last = t.extent(span.line, span.col, block)
        if upto is not None:
            last = min(last, upto)
        covered.setdefault(span.file, []).append((first, last))
        used.update(t.identifiers(first, last))

    cover(p.span, True)
    if technique.passes and technique.passes[0].span.file == technique.span.file:
        cover(technique.span, True, upto=max(technique.span.line, technique.passes[0].span.line - 1))
    else:
        cover(technique.span, True)
    for name in files:
        ft(name)
    added_decls, done_regions, done_defines = set(), set(), set()
    changed = True
    while changed:
        changed = False
        for i, (name, span, block) in enumerate(decls):
            if i not in added_decls and name in used:
                added_decls.add(i)
                cover(span, block)
                changed = True
        for fname, t in texts.items():
            spans = covered.get(fname, ())
            for k, r in enumerate(t.regions):
                if (fname, k) not in done_regions and (r.hazard or (r.top & used) or _overlaps(spans, r.start, r.end)):
                    done_regions.add((fname, k))
                    used |= r.tested
                    changed = True
            for k, (name, body) in enumerate(t.defines):
                if (fname, k) not in done_defines and name in used:
                    done_defines.add((fname, k))
                    used |= body
                    changed = True
        for name, value in defines.items():
            if name in used and value:
                extra = set(_IDENT.findall(str(value))) - used
                if extra:
                    used |= extra
                    changed = True
    return used


def agrees(influence, a: dict, b: dict) -> bool:
    """Define sets `a` and `b` give every name of `influence` the same value (undefined alike)."""
    for name in set(a) | set(b):
        if name in influence and a.get(name) != b.get(name):
            return False
    return True
