"""Runs the front end end to end: read the source, preprocess, parse, lower and type-check to an Effect."""
from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence

from ..diagnostics import FxError
from ..source import read_source
from ..codes import E_ASSEMBLY


# The version token that opens a D3D shader-assembly file (`vs.1.1`, `ps_2_0`), after comments and blank lines.
_ASM_VERSION = re.compile(r"(?:vs|ps)[._](?:1[._][1-4x]|[23][._][0-9x]|[23][._]sw)\b", re.I)


def _asm_version(source: str):
    """The match of an assembly version token at the file's first non-comment text, or None (linear scan)."""
    i, n = 0, len(source)
    while i < n:
        if source[i].isspace():
            i += 1
        elif source.startswith(("//", ";"), i):
            j = source.find("\n", i)
            i = n if j < 0 else j + 1
        elif source.startswith("/*", i):
            j = source.find("*/", i + 2)
            i = n if j < 0 else j + 2
        else:
            return _ASM_VERSION.match(source, i)
    return None


def compile_effect(source: str, filename: str = "<string>", defines: Mapping[str, str] | None = None,
                   include_dirs: Sequence[str] | None = None, recover: bool = False, fs=None,
                   encoding: str = "auto", source_warnings: Sequence = (), pieces=None):
    """The Effect of `source`; FxError on any error. With `recover` (lint mode) syntax and semantic errors are
    lowered past and listed in `effect.errors` (preprocessor errors still raise). `fs` is where includes are
    read from (front.includefs; the real file system by default), `encoding` how they are decoded;
    `source_warnings` are the warnings of reading `source` itself (W0006), first in `effect.warnings`.
    `pieces`: a front.incremental.Pieces, whose cached declaration parses the parse is made from (an editor's
    buffer, parsed again after each edit); the result is the same."""
    from . import lower, parser, preprocess
    m = _asm_version(source)
    if m:
        line = source.count("\n", 0, m.start()) + 1
        col = m.start() - (source.rfind("\n", 0, m.start()) + 1) + 1
        from ..diagnostics import Span, error
        raise error(E_ASSEMBLY, f"'{m.group()}': this is a shader-assembly file; fxtool reads HLSL only",
                    Span(filename, line, col, line, col + len(m.group())))
    pre = preprocess.preprocess(source, filename, dict(defines or {}), list(include_dirs or []), fs, encoding)
    pre.warnings[:0] = source_warnings
    pre.files.setdefault(filename, source)
    if pieces is not None:
        pre.reuse_spans(pieces)
    if not recover:
        return lower.lower(parser.parse(pre, pieces=pieces), pre, filename)
    parsed = parser.parse(pre, recover=True, pieces=pieces)
    if parsed.tree is None:
        raise FxError(parsed.diagnostics)
    effect = lower.lower(parsed.tree, pre, filename, recover=True, lost_names=parsed.lost_names, memo=pieces)
    effect.lost_words = parsed.lost_words
    effect.errors = sorted(parsed.diagnostics + effect.errors,
                           key=lambda d: (d.span.file != filename, d.span.file, d.span.line, d.span.col))
    return effect


def load(path: str, defines=None, include_dirs=None, encoding: str = "auto"):
    """The Effect of the effect file at `path`, read with `encoding` (source.decode_source), its includes too."""
    warnings: list = []
    text = read_source(path, encoding, warnings)
    return compile_effect(text, os.fspath(path), defines, include_dirs, encoding=encoding, source_warnings=warnings)
