"""Options and helpers shared by the subcommands: -D/-I, loading an effect, printing diagnostics, values."""
from __future__ import annotations

import argparse
import sys


def add_source_arguments(p: argparse.ArgumentParser) -> None:
    """-D and -I, shared by every subcommand that loads effects."""
    p.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME[=VAL]",
                   help="define a preprocessor macro")
    p.add_argument("-I", dest="include_dirs", action="append", default=[], metavar="DIR",
                   help="add an include directory")


def defines_of(args) -> dict:
    out = {}
    for d in getattr(args, "defines", []) or []:
        name, _, val = d.partition("=")
        out[name] = val if _ else "1"
    return out


def load_effect(args, path: str):
    import fxtool
    return fxtool.load(path, defines=defines_of(args), include_dirs=args.include_dirs)


def print_diagnostics(diags, stream=None, color=None) -> None:
    from ..diagnostics import SourceCache, render
    stream = stream or sys.stderr
    if color is None:
        color = stream.isatty()
    cache = SourceCache()
    for d in diags:
        stream.write(render(d, cache, color) + "\n")


