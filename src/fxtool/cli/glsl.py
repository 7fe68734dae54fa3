"""`fxtool glsl`: transpile technique passes to .vert/.frag/.json files (atomic writes) or print them."""
from __future__ import annotations

import json
import os
import sys

from ..back.glsl.targets import TARGET_NAMES


def add_arguments(parser) -> None:
    from .common import add_output, add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    parser.add_argument("--technique", help="only this technique (default: all)")
    parser.add_argument("--pass", dest="pass_", metavar="PASS", help="only this pass (default: all)")
    parser.add_argument("--target", default="330", choices=TARGET_NAMES, help="GLSL version (default 330)")
    add_output(parser, "DIR", "write DIR/<technique>.<pass>.vert/.frag/.json (default: print to stdout)")
    add_source_arguments(parser)


def run(args) -> int:
    from .common import load_effect
    from ..diagnostics import Span, error
    from ..outfile import write_atomic
    from ..back.glsl.generator import emit_effect
    effect = load_effect(args, args.file)
    errors: list = []
    programs = emit_effect(effect, args.target, technique=args.technique, pass_=args.pass_, errors=errors)
    status = 0
    if errors:  # a pass the target cannot express: the others are still written (exit 1), or none is (exit 2)
        from .common import print_diagnostics
        print_diagnostics(errors)
        if not programs:
            return 2
        status = 1
    if args.output is None:
        out = sys.stdout
        for p in programs:
            out.write(f"// ===== {p.technique}.{p.pass_name}.vert\n{p.vertex}")
            out.write(f"// ===== {p.technique}.{p.pass_name}.frag\n{p.fragment}")
            out.write(f"// ===== {p.technique}.{p.pass_name}.json\n{json.dumps(p.reflection, indent=2)}\n")
        return status
    try:
        os.makedirs(args.output, exist_ok=True)
        for p in programs:
            stem = os.path.join(args.output, f"{p.technique}.{p.pass_name}")
            write_atomic(stem + ".vert", p.vertex)
            write_atomic(stem + ".frag", p.fragment)
            write_atomic(stem + ".json", json.dumps(p.reflection, indent=2) + "\n")
    except OSError as e:
        raise error("G0105", f"cannot write output: {e.strerror or e}",
                                  Span(args.output, 1, 1)) from None
    return status
