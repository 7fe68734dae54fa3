"""`fxtool reflect`: an effect's techniques, passes, uniforms, samplers and functions, as text or JSON."""
from __future__ import annotations

import sys


def add_arguments(p) -> None:
    from .common import add_output_format, add_set_argument, add_source_arguments, hidden_alias
    p.add_argument("file", help="effect file (.fx)")
    add_output_format(p, ("text", "json"))
    hidden_alias(p, "--json", dest="output_format", action="store_const", const="json")
    add_set_argument(p)
    add_source_arguments(p)


def start_up() -> None:
    """The modules run() needs, imported during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()
    from ..proc import reflect  # noqa: F401


def run(args) -> int:
    from ..proc.reflect import effect_to_dict, format_text
    from ..proc.select import set_values
    from .common import COMMAND_LINE, load_effect, print_diagnostics, sets_of
    sets = sets_of(args)
    effect = load_effect(args, args.file)
    if effect.warnings:
        print_diagnostics(effect.warnings)
    d = effect_to_dict(set_values(effect, sets, COMMAND_LINE), fixed=sets)
    if args.output_format == "json":
        import json
        sys.stdout.write(json.dumps(d, indent=2) + "\n")
    else:
        sys.stdout.write(format_text(d) + "\n")
    return 0
