"""`fxtool numpy`: print the generated NumPy module for an entry point of an effect."""
from __future__ import annotations

import ast
import sys


def add_arguments(parser) -> None:
    from .common import add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    parser.add_argument("--entry", required=True, help="entry point function")
    parser.add_argument("--args", nargs="*", default=[], metavar="VALUE",
                        help="values of the entry's uniform parameters (numbers, true/false, or (1,2,3) tuples)")
    parser.add_argument("--dtype", default="float32", choices=("float32", "float64"))
    parser.add_argument("--stage", choices=("vertex", "pixel"), help="default: from the techniques or semantics")
    parser.add_argument("--nan-checks", action="store_true", help="record where NaN/Inf first appear (nan_line)")
    add_source_arguments(parser)


def parse_value(text: str):
    """A compile argument from the command line: literal numbers, booleans and tuples only (never evaluated)."""
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    try:
        v = ast.literal_eval(t)
    except (ValueError, SyntaxError):
        v = None
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return v
    if isinstance(v, (tuple, list)) and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return tuple(v)
    from .common import usage_error
    raise usage_error("E0503", f"invalid --args value {text!r} (numbers, true/false or tuples)")


def run(args) -> int:
    from .common import load_effect
    from ..back.numpy import generate_source
    effect = load_effect(args, args.file)
    values = tuple(parse_value(a) for a in args.args)
    src = generate_source(effect, args.entry, values, args.dtype, args.nan_checks, args.stage)
    sys.stdout.write(src)
    return 0
