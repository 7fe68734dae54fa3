"""`fxtool glsl`: transpile technique passes to .vert/.frag/.json files (atomic writes) or print them."""
from __future__ import annotations

import json
import os
import sys

from ..back.glsl.targets import TARGET_NAMES
from ..codes import E_PROFILE, G_SELECT, G_WRITE


def add_arguments(parser) -> None:
    from .common import add_output, add_set_argument, add_source_arguments
    parser.add_argument("file", help="effect file (.fx), or a plain shader file (.vsh/.psh/.hlsl) with --vs/--ps")
    parser.add_argument("--technique", help="only this technique (default: all)")
    parser.add_argument("--vs", metavar="ENTRY", help="plain shader file: the vertex shader entry (writes ENTRY.vert)")
    parser.add_argument("--ps", metavar="ENTRY", help="plain shader file: the pixel shader entry (writes ENTRY.frag)")
    parser.add_argument("--vs-profile", default="vs_3_0", metavar="PROFILE", help="with --vs (default vs_3_0)")
    parser.add_argument("--ps-profile", default="ps_3_0", metavar="PROFILE", help="with --ps (default ps_3_0)")
    parser.add_argument("--pass", dest="pass_", metavar="PASS", help="only this pass (default: all)")
    parser.add_argument("--target", default="330", choices=TARGET_NAMES, help="GLSL version (default 330)")
    parser.add_argument("--validate", action="store_true",
                        help="run glslangValidator on what was written; a rejection is E0999 (exit 2)")
    add_set_argument(parser)
    add_output(parser, "DIR", "write DIR/<technique>.<pass>.vert/.frag/.json (default: print to stdout)")
    add_source_arguments(parser)


def start_up() -> None:
    """The modules run() needs, imported during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()
    from ..back.glsl import program  # noqa: F401


def run(args) -> int:
    from .common import COMMAND_LINE, load_effect, sets_of
    from ..diagnostics import Span, error
    from ..back.glsl import emit_effect
    from ..proc.select import set_values
    sets = sets_of(args)
    validator = _validator(args)
    loaded = load_effect(args, args.file)
    effect = set_values(loaded, sets, COMMAND_LINE)
    if args.vs or args.ps:
        return _run_stages(args, effect, sets, validator)
    if not effect.techniques:
        from ..proc.entries import stage_entries
        found = ", ".join(f"--{'vs' if st == 'vertex' else 'ps'} {f.name}" for f, st in stage_entries(effect))
        raise error(G_SELECT, "no techniques in this file: name its entries with --vs ENTRY and/or --ps ENTRY"
                    + (f" (stage entries: {found})" if found else " (it has no stage entry)"),
                    Span(args.file, 1, 1))
    errors: list = []
    programs = emit_effect(effect, args.target, technique=args.technique, pass_=args.pass_, errors=errors,
                           fixed=sets, unspecialised=loaded)
    status = 0
    if errors:  # a pass the target cannot express: the others are still written (exit 1), or none is (exit 2)
        from .common import print_diagnostics
        print_diagnostics(errors)
        if not programs:
            return 2
        status = 1
    files = []
    for p in programs:
        stem = f"{p.technique}.{p.pass_name}"
        files += [(stem + ".vert", p.vertex), (stem + ".frag", p.fragment),
                  (stem + ".json", json.dumps(p.reflection, indent=2) + "\n")]
    return _write(args, files, validator) or status


def _validator(args):
    """glslangValidator's path with --validate (E0013 before any work when it is not on PATH), else None."""
    if not args.validate:
        return None
    from ..back.glsl.validate import validator_path
    return validator_path("--validate")


def _write(args, files: list, validator) -> int:
    """Write (name, text) pairs to -o DIR (atomic) or print them; with `validator`, validate the stages written:
    2 when it rejects one (E0999 at the GLSL file and line), else 0."""
    from ..diagnostics import Span, error
    from ..outfile import write_atomic
    if args.output is None:
        for name, text in files:
            sys.stdout.write(f"// ===== {name}\n{text}")
        return _validate_printed(files, validator) if validator else 0
    try:
        os.makedirs(args.output, exist_ok=True)
        for name, text in files:
            write_atomic(os.path.join(args.output, name), text)
    except OSError as e:
        raise error(G_WRITE, f"cannot write output: {e.strerror or e}", Span(args.output, 1, 1)) from None
    if validator is None:
        return 0
    from ..back.glsl.validate import validate_files
    return _rejected(validate_files([os.path.join(args.output, name) for name, _ in files], validator))


def _validate_printed(files: list, validator) -> int:
    """Printed programs are validated as files in a temporary folder, reported as `<stdout>/NAME`."""
    import tempfile
    from dataclasses import replace
    from ..back.glsl.validate import validate_files
    with tempfile.TemporaryDirectory(prefix="fxtool-validate-") as tmp:
        for name, text in files:
            with open(os.path.join(tmp, name), "w", encoding="utf-8") as f:
                f.write(text)
        diags = validate_files([os.path.join(tmp, name) for name, _ in files], validator)
    shown = [replace(d, span=replace(d.span, file="<stdout>/" + os.path.basename(d.span.file))) for d in diags]
    return _rejected(shown)


def _rejected(diags: list) -> int:
    if not diags:
        return 0
    from .common import print_diagnostics
    print_diagnostics(diags)
    return 2


def _run_stages(args, effect, sets, validator) -> int:
    """`--vs A` writes A.vert + A.json, `--ps B` writes B.frag + B.json, both write A.vert, B.frag, A.B.json."""
    from ..diagnostics import Span, error
    from ..back.glsl import emit_stages
    for flag, prefix, value in (("--vs-profile", "vs_", args.vs_profile), ("--ps-profile", "ps_", args.ps_profile)):
        if not value.startswith(prefix):
            raise error(E_PROFILE, f"{flag} {value!r} is not a {prefix[:2]} profile", Span("<command line>", 1, 1))
    prog = emit_stages(effect, args.vs, args.ps, args.target, args.vs_profile, args.ps_profile, fixed=sets)
    files = []
    if args.vs:
        files.append((f"{args.vs}.vert", prog.vertex))
    if args.ps:
        files.append((f"{args.ps}.frag", prog.fragment))
    files.append((".".join(x for x in (args.vs, args.ps) if x) + ".json", json.dumps(prog.reflection, indent=2) + "\n"))
    return _write(args, files, validator)
