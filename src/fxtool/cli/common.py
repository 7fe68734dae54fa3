"""Options and helpers shared by the subcommands: the flag convention (-D/-I, --output-format, -o/--output,
--report), optional-package checks, loading an effect, printing diagnostics.

Flag convention (every command): `--output-format` chooses what goes to standard output, `-o/--output` names a
file or folder to write, `--report FILE` writes a machine-readable JSON report. Old spellings stay as hidden
aliases (`hidden_alias`) so scripts keep working. Exit codes are in cli/__init__.py."""
from __future__ import annotations

import argparse
import os
import sys

from ..diagnostics import Span, error
from ..codes import E_MISSING_PACKAGE, E_OUTPUT

COMMAND_LINE = Span("<command line>", 1, 1)

# optional feature -> (module to import, extra of pyproject.toml that installs it)
EXTRAS = {"plot": ("matplotlib", "plot"), "image": ("PIL", "image"), "gl": ("moderngl", "gl")}
EXTRAS["lsp"] = ("pygls.lsp.server", "lsp")  # pygls 2.x (1.x has no pygls.lsp.server)


def usage_error(code: str, message: str):
    """An FxError located on the command line (exit 2): `raise usage_error(E_OPTION, "...")`."""
    return error(code, message, COMMAND_LINE)


def warm_front_end() -> None:
    """Start-up of a command that loads effects (called first from its `start_up()`): the front end imported and
    the parser built during a fresh process's start-up (cli._start_up), with collection off, so both are frozen."""
    from ..front import pipeline  # noqa: F401
    from ..front.parser import get_parser
    get_parser()


def add_source_arguments(p: argparse.ArgumentParser, encoding_default: str | None = "auto") -> None:
    """-D, -I and --encoding, shared by every subcommand that loads effects (lint: no default, so that the
    configuration's `encoding` applies unless the command line names one)."""
    from ..textcodec import ENCODINGS
    p.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME[=VAL]",
                   help="define a preprocessor macro")
    p.add_argument("-I", dest="include_dirs", action="append", default=[], metavar="DIR",
                   help="add an include directory")
    p.add_argument("--encoding", choices=ENCODINGS, default=encoding_default,
                   help="how effect files and their includes are decoded: auto (UTF-8, else Windows-1252 with "
                        "W0006, as fxc reads them on Windows), utf-8 (anything else is E0004) or cp1252 (default: "
                        + ("auto)" if encoding_default else "the lint configuration's `encoding`, else auto)"))


def add_output_format(p: argparse.ArgumentParser, choices=("text", "json"), default: str = "text") -> None:
    """--output-format: what the command prints on standard output."""
    p.add_argument("--output-format", choices=choices, default=default,
                   help=f"what to print on standard output (default: {default})")


def add_output(p: argparse.ArgumentParser, metavar: str, help: str, required: bool = False) -> None:
    """-o/--output: the file or folder the command writes (args.output)."""
    p.add_argument("-o", "--output", dest="output", metavar=metavar, required=required, help=help)


def add_report(p: argparse.ArgumentParser, what: str = "the results") -> None:
    """--report FILE: a machine-readable JSON report (args.report); `--json FILE` is its old spelling."""
    p.add_argument("--report", metavar="FILE", help=f"write {what} as JSON to FILE")
    hidden_alias(p, "--json", dest="report", metavar="FILE")


def hidden_alias(p: argparse.ArgumentParser, *flags: str, **kw) -> None:
    """An old spelling kept working but left out of --help."""
    p.add_argument(*flags, help=argparse.SUPPRESS, **kw)


def require_extra(feature: str, what: str) -> None:
    """Before any work: exit 2 with the extra to install when `what` (e.g. "--plot") needs a missing package."""
    module, extra = EXTRAS[feature]
    try:
        __import__(module)
    except ImportError:
        raise usage_error(E_MISSING_PACKAGE, f"{what} needs the optional package '{module}', which cannot be imported: "
                                   f"pip install 'fxtool[{extra}]'") from None


def check_output_path(path: str | None, what: str) -> None:
    """Before any work: the folder an output file goes into must exist (a long run must not end in E-nothing)."""
    if path is None:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise usage_error(E_OUTPUT, f"{what} {path}: folder {folder} does not exist")


def write_report(path: str, data) -> None:
    """Write a JSON report atomically (never half a file)."""
    import json
    from ..outfile import write_atomic
    try:
        write_atomic(path, json.dumps(data, indent=2) + "\n")
    except OSError as e:
        raise error(E_OUTPUT, f"cannot write report: {e.strerror or e}", Span(path, 1, 1)) from None


SET_HELP = ("a uniform's value, a number, true/false or comma-separated components (repeatable). It selects "
            "the shader an indexed shader array builds (vsArray[NAME]); glsl, reflect and numpy build with "
            "the uniform fixed to the value (folded as a constant), render draws with it")


def add_set_argument(p: argparse.ArgumentParser) -> None:
    """--set NAME=VALUE (args.sets), one meaning on every command (proc.select.set_values)."""
    p.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE", help=SET_HELP)


def parse_value(text: str, code: str, what: str):
    """A value from the command line: literal numbers, booleans and tuples only (never evaluated)."""
    import ast
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    try:
        v = ast.literal_eval(t)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        v = None
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return v
    if isinstance(v, (tuple, list)) and v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return tuple(v)
    raise usage_error(code, f"invalid {what} value {text!r} (numbers, true/false or tuples)")


def sets_of(args) -> dict:
    """The --set options as {name: value}: `NAME=1`, `NAME=true`, `NAME=1,0,0` or `NAME=(1,0,0)`."""
    from ..codes import E_SET
    out = {}
    for text in getattr(args, "sets", []) or []:
        name, eq, value = text.partition("=")
        if not eq or not name.strip().isidentifier():
            raise usage_error(E_SET, f"invalid --set {text!r} (expected NAME=VALUE)")
        v = value.strip()
        if "," in v and not v.startswith("("):
            v = f"({v})"
        out[name.strip()] = parse_value(v, E_SET, f"--set {name.strip()}")
    return out


def defines_of(args) -> dict:
    out = {}
    for d in getattr(args, "defines", []) or []:
        name, _, val = d.partition("=")
        out[name] = val if _ else "1"
    return out


def load_effect(args, path: str, spec_defines=None):
    """The effect at `path` with the sources of `sources_for` (a spec's defines between configuration and -D)."""
    import fxtool
    defines, include_dirs = sources_for(args, path, spec_defines)
    return fxtool.load(path, defines=defines, include_dirs=include_dirs, encoding=encoding_of(args))


def sources_for(args, path: str, spec_defines=None) -> tuple:
    """(defines, include folders) for the effect at `path`: the configuration's `defines` / `include` (found as
    lint finds it, or --config) first, as if given with -D / -I before the command line's, which come after."""
    from ..lint.config import ConfigCache, with_sources
    cfg = ConfigCache(getattr(args, "config", None)).for_file(path)
    return with_sources(cfg, {**(spec_defines or {}), **defines_of(args)}, list(getattr(args, "include_dirs", [])
                                                                              or []))


def encoding_of(args) -> str:
    """--encoding (source.decode_source), `auto` where the command has none."""
    return getattr(args, "encoding", None) or "auto"


def print_diagnostics(diags, stream=None, color=None) -> None:
    from ..diagnostics import SourceCache, render
    stream = stream or sys.stderr
    if color is None:
        color = stream.isatty()
    cache = SourceCache()
    for d in diags:
        stream.write(render(d, cache, color) + "\n")
