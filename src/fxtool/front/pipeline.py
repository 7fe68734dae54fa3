"""Runs the front end end to end: read the source, preprocess, parse, lower and type-check to an Effect."""
from __future__ import annotations

import gc
import os
from typing import Mapping, Optional, Sequence

from ..source import read_source


def compile_effect(source: str, filename: str = "<string>", defines: Optional[Mapping[str, str]] = None,
                   include_dirs: Optional[Sequence[str]] = None):
    from . import lower, parser, preprocess
    pre = preprocess.preprocess(source, filename, dict(defines or {}), list(include_dirs or []))
    pre.files.setdefault(filename, source)
    # The parse tree is acyclic and short-lived: cyclic GC passes over its many small objects only cost time
    # (measured: about 2x on the whole front end).
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        tree = parser.parse(pre)
        return lower.lower(tree, pre, filename)
    finally:
        if was_enabled:
            gc.enable()


def load(path: str, defines=None, include_dirs=None):
    return compile_effect(read_source(path), os.fspath(path), defines, include_dirs)
