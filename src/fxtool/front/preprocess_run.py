"""The state of one pcpp preprocessor run, free of pcpp itself: the sources read, include resolution, diagnostics,
and the token stream laid out as text with its line table (front/pcpp_preprocessor.py drives pcpp over it)."""
from __future__ import annotations

import bisect
import os
import re

from ..diagnostics import Diagnostic, Span
from ..codes import E_INCLUDE_NOT_FOUND, E_PREPROCESSOR, W_INCLUDE_CASE
from .includefs import search_folders

# Include search (as D3DX and FX Composer resolve includes; includefs.search_folders):
#   #include "x"  -> the including file's folder, then the root effect's folder, then each -I dir;
#   #include <x>  -> each -I dir, then the root effect's folder (NVIDIA's headers in include/ write
#                    `#include <include\\Quad.fxh>`, meant from the root effect's folder).
# `..` and absolute paths are allowed, as every C and HLSL compiler takes them. For in-memory source ("<string>")
# the root folder is the current directory. Backslashes are folder separators; a name that matches a file only
# ignoring case is used with W0003.

# Diagnostic codes of the preprocessor (docs/diagnostics.md); front/pcpp_preprocessor.py reports them too.

# Strings first so a "/*" inside one is not a comment; group 1 is an unterminated block comment.
_COMMENT_SCAN = re.compile(r'"(?:\\.|[^"\\\n])*"|//[^\n]*|/\*.*?\*/|(/\*)', re.S)
# HLSL compilers do not replace trigraphs but pcpp does; this same-length stand-in for the second '?' of
# every "??" keeps them (and every column) intact, and is turned back into '?' on output.
QMARK_STANDIN = "\uffff"
INCLUDE_EDGE = "FX_INCLUDE_EDGE"  # token type our #include yields around a file, so output lines never mix


class LineMap:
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


def unterminated_comment(text: str):
    """(line, col) of an unterminated /* comment, counting lines as pcpp does, or None."""
    if "/*" not in text:
        return None
    joined = "\n".join(text.splitlines())  # pcpp's line breaks; columns are unchanged
    for m in _COMMENT_SCAN.finditer(joined):
        if m.group(1):
            off = m.start(1)
            return joined.count("\n", 0, off) + 1, off - (joined.rfind("\n", 0, off) + 1) + 1
    return None


class PreprocessRun:
    """State of one preprocess() call: sources seen, diagnostics, and the output being built."""

    def __init__(self, source, filename, defines, include_dirs, fs=None, encoding="auto"):
        if fs is None:
            from .includefs import OsFS
            fs = OsFS()
        self.fs = fs
        self.encoding = encoding  # of the includes (source.decode_source)
        self.source, self.filename, self.defines = source, filename, defines
        self.map = LineMap()
        self.index: dict[str, int] = {}      # pcpp source key (real path) -> source index
        self.texts: list[str] = []
        self.dirs: list[tuple[str, str]] = []  # per source: (real folder, folder as shown)
        self.files: dict[str, str] = {}
        self.pragmas_raw: list = []
        self.diags_raw: list = []            # (code, message, raw position, [(raw position, note)])
        self.warns_raw: list = []            # warnings, same form
        self.stack: list[str] = []           # real paths of files being included, outermost first
        self.sites: list = []                # raw position of the #include that entered each stack entry but the first
        if filename.startswith("<"):
            self.main_key, main_dir, main_disp = filename, fs.realpath(os.getcwd()), ""
        else:
            self.main_key = fs.realpath(filename)
            main_dir, main_disp = os.path.dirname(self.main_key), os.path.dirname(filename)
        self.idirs = [(fs.realpath(d), d) for d in include_dirs]
        self.root_dir = (main_dir, main_disp)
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

    def error(self, code, message, src, line, col, end_line=0, end_col=0, notes=()):
        self.diags_raw.append((code, message, (src, line, col, end_line, end_col), list(notes)))

    def chain(self, site=None) -> list:
        """Notes giving where each file being included was included from, innermost first (`site`: the raw
        position of an #include being entered, innermost of all)."""
        out = []
        for site in ([site] if site is not None else []) + self.sites[::-1]:
            span = self.span_of(site)
            out.append((site, f"included from {span.file}:{span.line}"))
        return out

    def diagnostics(self, raws, severity="error") -> list:
        """Diagnostics of recorded (code, message, raw position, notes)."""
        return [Diagnostic(code, msg, self.span_of(raw), severity, [(self.span_of(r), n) for r, n in notes])
                for code, msg, raw, notes in raws]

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
            if typ == INCLUDE_EDGE:  # an #include starts or ends: never share an output line across it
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
            if QMARK_STANDIN in value:
                value = value.replace(QMARK_STANDIN, "?")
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
            self.error(E_PREPROCESSOR, "empty #include file name" if not rel else "NUL byte in #include file name",
                       *where)
            return None
        if os.path.isabs(rel):
            folders = [("/", "/")]  # joined with an absolute path, any folder gives the path itself
        else:
            here = self.dirs[self.index.get(includer_key, self.main)]
            folders = search_folders(angled, here, self.root_dir, self.idirs)
        for real_dir, shown_dir in folders:
            try:
                real = self.fs.realpath(os.path.join(real_dir, rel))
                if self.fs.isfile(real):
                    return real, os.path.normpath(os.path.join(shown_dir, rel))
                fixed = _case_fold_path(self.fs, real_dir, rel)
                if fixed is not None:
                    # Windows file systems ignore case and effect files rely on it
                    self.warns_raw.append((W_INCLUDE_CASE, f"include '{name}' matches '{fixed}' only when case is "
                                           "ignored (Windows file systems do; this one does not)", where, []))
                    return (self.fs.realpath(os.path.join(real_dir, fixed)),
                            os.path.normpath(os.path.join(shown_dir, fixed)))
            except (OSError, ValueError):  # e.g. a name too long for the file system
                continue
        searched = "" if os.path.isabs(rel) else \
            "; searched " + ", ".join(shown or "." for _, shown in folders)
        self.error(E_INCLUDE_NOT_FOUND, f"cannot find include file '{name}'{searched}", *where, notes=self.chain())
        return None


def _case_fold_path(fs, folder: str, rel: str):
    """`rel` under `folder` with each component matched ignoring case (one match each), or None."""
    parts = [p for p in rel.split("/") if p not in ("", ".")]
    cur, out = folder, []
    for i, part in enumerate(parts):
        if part == "..":
            cur, out = os.path.dirname(cur), out + [part]
            continue
        try:
            names = [n for n in fs.listdir(cur) if n.lower() == part.lower()]
        except OSError:
            return None
        if len(names) != 1:
            return None
        cur = os.path.join(cur, names[0])
        out.append(names[0])
    return "/".join(out) if fs.isfile(cur) else None


def guard_trigraphs(text: str) -> str:
    """`text` with every "??" kept from pcpp's trigraph replacement (QMARK_STANDIN)."""
    return text.replace("??", "?" + QMARK_STANDIN) if "??" in text else text
