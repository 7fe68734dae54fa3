"""The cheap text scan the planner relies on: the identifiers, includes and technique/pass names of an effect.

A define that no identifier of the effect or of any file it can include names (in a directive or in code)
cannot change the preprocessed text, so the planner merges its values without preprocessing. The scan is
conservative where text alone cannot tell: token pasting (`##`) or a computed `#include MACRO` make every
define count as mentioned.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..front.includefs import read_text, search_folders

COMMENT_OR_STRING = re.compile(r'//[^\n]*|/\*.*?(?:\*/|\Z)|"(?:\\.|[^"\\\n])*"', re.S)
_COMMENT = re.compile(r"//[^\n]*|/\*.*?(?:\*/|\Z)", re.S)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*(?:"([^"\n]*)"|<([^>\n]*)>|(\S+))', re.M)
_PASTE = re.compile(r"^[ \t]*#[ \t]*define\b[^\n]*##", re.M)
_TECHNIQUE = re.compile(r"\btechnique\s+([A-Za-z_]\w*)\s*(?:<[^>]*>)?\s*\{")
_PASS = re.compile(r"\bpass\s+([A-Za-z_]\w*)\s*(?:<[^>]*>)?\s*\{")


@dataclass
class Scan:
    """What the text of an effect and its includes can mention."""
    files: list = field(default_factory=list)  # the effect and every include found, absolute paths
    identifiers: set = field(default_factory=set)
    everything: bool = False  # token pasting or a computed include: any define may matter
    missing: bool = False  # an #include that resolves nowhere (the files a load reads are not all known)
    techniques: list = field(default_factory=list)  # [(technique, [pass, ...])] as written in the effect

    def mentions(self, name: str) -> bool:
        return self.everything or name in self.identifiers


def _read(path: str):
    try:
        return read_text(path)
    except OSError:
        return None


def scan(path: str, include_dirs: list) -> Scan:
    """Scan `path` and, transitively, every include that resolves (as the front end resolves it:
    front.includefs.search_folders, looking in real folders and naming files by the folders as given)."""
    s = Scan()
    root = (os.path.dirname(os.path.realpath(path)), os.path.dirname(os.path.abspath(path)))
    idirs = [(os.path.realpath(d), d) for d in include_dirs]
    todo = [os.path.abspath(path)]
    seen = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        text = _read(p)
        if text is None:
            continue
        s.files.append(p)
        code = _COMMENT.sub(" ", text)
        if _PASTE.search(code):
            s.everything = True
        for m in _INCLUDE.finditer(code):
            quoted, angled, other = m.groups()
            if other is not None:
                s.everything = s.missing = True  # #include MACRO: the file depends on the defines
                continue
            name = (quoted if quoted is not None else angled).replace("\\", "/")
            here = (os.path.dirname(os.path.realpath(p)), os.path.dirname(p))
            for real_dir, shown_dir in search_folders(angled is not None, here, root, idirs):
                if os.path.isfile(os.path.join(real_dir, name)):
                    todo.append(os.path.normpath(os.path.join(shown_dir, name)))
                    break
            else:
                s.missing = True
        s.identifiers.update(_IDENT.findall(COMMENT_OR_STRING.sub(" ", text)))
        if p == os.path.abspath(path):
            s.techniques = techniques_of(code)
    return s


def techniques_of(code: str) -> list:
    """[(technique, [passes])] found in comment-free effect text (a technique inside `#if` is listed too)."""
    out = []
    for m in _TECHNIQUE.finditer(code):
        depth, i = 1, m.end()
        while i < len(code) and depth:
            c = code[i]
            depth += (c == "{") - (c == "}")
            i += 1
        body = code[m.end():i]
        out.append((m.group(1), [p.group(1) for p in _PASS.finditer(body)]))
    return out
