"""The `fxtool` command line: subcommands, error rendering and exit codes (0 ok, 1 findings, 2 bad input/usage)."""
from __future__ import annotations

import argparse
import importlib
import sys

# subcommand -> module with add_arguments(parser) and run(args) -> int; imported only when used (fast start).
COMMANDS = {
    "reflect": ("fxtool.front.reflect", "show an effect's techniques, passes, uniforms, samplers and functions"),
    "lint": ("fxtool.lint.command", "check naming convention, correctness and numerical hazards"),
    "rule": ("fxtool.lint.command_rule", "print the documentation of a lint rule"),
    "glsl": ("fxtool.back.glsl.command", "transpile technique passes to GLSL programs with reflection JSON"),
    "numpy": ("fxtool.back.numpy.command", "print the generated NumPy module for an entry point"),
    "render": ("fxtool.back.numpy.render_command", "draw a pass to PNG/NPY with NumPy or Mesa"),
    "bench": ("fxtool.bench.command", "benchmark run time against error for BRDF variants"),
    "stress": ("fxtool.bench.stress_command", "drive an entry point with adversarial inputs"),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # usage errors exit 2, as argparse does, but without a traceback path
        self.print_usage(sys.stderr)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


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
    from .diagnostics import SourceCache, render
    stream = stream or sys.stderr
    if color is None:
        color = stream.isatty()
    cache = SourceCache()
    for d in diags:
        stream.write(render(d, cache, color) + "\n")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = _Parser(prog="fxtool", description="Tools for DirectX 9 HLSL effect files (.fx/.fxh).")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    # Only the chosen subcommand's module is imported, so `fxtool lint` never loads numpy.
    chosen = next((a for a in argv if not a.startswith("-")), None)
    for name, (module, help_) in COMMANDS.items():
        sp = sub.add_parser(name, help=help_, description=help_)
        if name == chosen:
            mod = importlib.import_module(module)
            mod.add_arguments(sp)
            sp.set_defaults(_module=mod)
    args = parser.parse_args(argv)
    if args.version:
        from . import __version__
        print(f"fxtool {__version__}")
        return 0
    if not getattr(args, "_module", None):
        parser.print_help(sys.stderr)
        return 2
    from .diagnostics import FxError
    try:
        return int(args._module.run(args) or 0)
    except FxError as e:
        print_diagnostics(e.diagnostics)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except RecursionError:
        sys.stderr.write("fxtool: error[E0003]: input nested too deeply\n")
        return 2


def entry() -> None:
    sys.exit(main())


if __name__ == "__main__":
    entry()
