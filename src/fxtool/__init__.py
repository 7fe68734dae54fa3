"""fxtool: lint, transpile (GLSL) and execute (NumPy) DirectX 9 HLSL effect files."""
from __future__ import annotations

from .diagnostics import Diagnostic, FxError, Span

__version__ = "0.1.0"
__all__ = ["load", "loads", "FxError", "Diagnostic", "Span", "__version__"]


def load(path, defines=None, include_dirs=None, encoding: str = "auto"):
    """Load an effect file: preprocess, parse, lower and type-check. Raises FxError with diagnostics.
    The result is a `fxtool.effect.Effect`: the typed model, with `compile_numpy` and `compile_pass`.
    `encoding`: "auto" (UTF-8, else Windows-1252 with W0006), "utf-8" or "cp1252", for the file and its includes."""
    from .effect import as_user_effect
    from .front.pipeline import load as _load
    return as_user_effect(_load(path, defines, include_dirs, encoding))


def loads(source: str, filename: str = "<string>", defines=None, include_dirs=None, recover: bool = False,
          encoding: str = "auto", fs=None, pieces=None):
    """Like `load`, for source text; `filename` is used in diagnostics and for relative includes.
    `recover=True` is lint mode: syntax and semantic errors do not raise but are listed in `effect.errors`
    (a syntax error costs the top-level declaration it is in; an undeclared name gets an error type).
    `encoding` is how includes are decoded (as in `load`); `fs` where they are read from (front.includefs: the real
    file system by default). `pieces` (a front.incremental.Pieces kept for one document that is loaded again and
    again after edits: the language server, `lint --watch`) lets a load reuse the last loads' parse and lowering of
    what the edit left alone; the model is the same as without it."""
    from .effect import as_user_effect
    from .front.pipeline import compile_effect
    return as_user_effect(compile_effect(source, filename, defines, include_dirs, recover, fs=fs, encoding=encoding,
                                         pieces=pieces))
