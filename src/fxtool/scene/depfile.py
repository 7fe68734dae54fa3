"""Depfiles in Make syntax (as gcc -MD writes them), read by make, ninja and CMake's DEPFILE."""
from __future__ import annotations

from ..outfile import write_atomic


def escape(path: str) -> str:
    """A path as a Make word: spaces and `#` backslash-escaped, `$` doubled."""
    return path.replace("\\", "/").replace("$", "$$").replace("#", "\\#").replace(" ", "\\ ")


def render(target: str, prerequisites) -> str:
    lines = [escape(target) + ":"] + [escape(p) for p in prerequisites]
    return " \\\n  ".join(lines) + "\n"


def write(path: str, target: str, prerequisites) -> None:
    write_atomic(path, render(target, prerequisites))
