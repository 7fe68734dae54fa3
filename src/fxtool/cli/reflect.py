"""`fxtool reflect`: an effect's techniques, passes, uniforms, samplers and functions, as text or JSON."""
from __future__ import annotations

import json
import sys


def add_arguments(p) -> None:
    from .common import add_source_arguments
    p.add_argument("file", help="effect file (.fx)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    add_source_arguments(p)


def run(args) -> int:
    from ..proc.reflect import effect_to_dict, format_text
    from .common import load_effect, print_diagnostics
    effect = load_effect(args, args.file)
    if effect.warnings:
        print_diagnostics(effect.warnings)
    d = effect_to_dict(effect)
    sys.stdout.write((json.dumps(d, indent=2) if args.json else format_text(d)) + "\n")
    return 0
