"""Runs the front end end to end: read the source, preprocess, parse, lower and type-check to an Effect."""
from __future__ import annotations

import gc
import os
from typing import Mapping, Optional, Sequence

from ..diagnostics import FxError
from ..source import read_source


def compile_effect(source: str, filename: str = "<string>", defines: Optional[Mapping[str, str]] = None,
                   include_dirs: Optional[Sequence[str]] = None, recover: bool = False):
    """The Effect of `source`; FxError on any error. With `recover` (lint mode) syntax and semantic errors are
    lowered past and listed in `effect.errors` (preprocessor errors still raise)."""
    from . import lower, parser, preprocess
    pre = preprocess.preprocess(source, filename, dict(defines or {}), list(include_dirs or []))
    pre.files.setdefault(filename, source)
    # The parse tree is acyclic and short-lived: cyclic GC passes over its many small objects only cost time
    # (measured: about 2x on the whole front end).
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        if not recover:
            return lower.lower(parser.parse(pre), pre, filename)
        parsed = parser.parse(pre, recover=True)
        if parsed.tree is None:
            raise FxError(parsed.diagnostics)
        effect = lower.lower(parsed.tree, pre, filename, recover=True, lost_names=parsed.lost_names)
        effect.lost_words = parsed.lost_words
        effect.errors = sorted(parsed.diagnostics + effect.errors,
                               key=lambda d: (d.span.file != filename, d.span.file, d.span.line, d.span.col))
        return effect
    finally:
        if was_enabled:
            gc.enable()


def load(path: str, defines=None, include_dirs=None):
    return compile_effect(read_source(path), os.fspath(path), defines, include_dirs)
