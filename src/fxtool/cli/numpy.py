"""`fxtool numpy`: print the generated NumPy module for an entry point of an effect."""
from __future__ import annotations

import sys

from ..codes import E_ARGS_VALUE


def add_arguments(parser) -> None:
    from .common import add_set_argument, add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    parser.add_argument("--entry", required=True, help="entry point function")
    parser.add_argument("--args", nargs="*", default=[], metavar="VALUE",
                        help="values of the entry's uniform parameters (numbers, true/false, or (1,2,3) tuples)")
    parser.add_argument("--dtype", default="float32", choices=("float32", "float64"))
    parser.add_argument("--stage", choices=("vertex", "pixel"), help="default: from the techniques or semantics")
    add_set_argument(parser)
    parser.add_argument("--nan-checks", action="store_true", help="record where NaN/Inf first appear (nan_line)")
    add_source_arguments(parser)


def start_up() -> None:
    """The front end, imported and its parser built during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()


def run(args) -> int:
    from .common import COMMAND_LINE, load_effect, parse_value, sets_of
    from ..back.numpy import generate_source
    from ..proc.select import set_values
    sets = sets_of(args)
    values = tuple(parse_value(a, E_ARGS_VALUE, "--args") for a in args.args)
    effect = set_values(load_effect(args, args.file), sets, COMMAND_LINE)
    src = generate_source(effect, args.entry, values, args.dtype, args.nan_checks, args.stage)
    sys.stdout.write(src)
    return 0
