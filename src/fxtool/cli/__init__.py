"""The `fxtool` command line: the lazy subcommand registry, error rendering and exit codes.

Exit codes, every command (README, "Use"): 0 success; 1 the command ran and reports findings or some failed
parts, the rest written; 2 nothing requested could be produced: unreadable input, bad usage, bad configuration,
a missing optional package (an FxError that reaches main). Flags follow cli/common.py."""
from __future__ import annotations

import argparse
import importlib
import sys

# subcommand -> module with add_arguments(parser) and run(args) -> int; imported only when used (fast start).
COMMANDS = {
    "reflect": ("fxtool.cli.reflect", "show an effect's techniques, passes, uniforms, samplers and functions"),
    "lint": ("fxtool.cli.lint", "check naming convention, correctness and numerical hazards"),
    "rule": ("fxtool.cli.rule", "print the documentation of a lint rule"),
    "glsl": ("fxtool.cli.glsl", "transpile technique passes to GLSL programs with reflection JSON"),
    "numpy": ("fxtool.cli.numpy", "print the generated NumPy module for an entry point"),
    "render": ("fxtool.cli.render", "draw a pass to PNG/NPY with NumPy or Mesa"),
    "bench": ("fxtool.cli.bench", "benchmark run time against error for BRDF variants"),
    "stress": ("fxtool.cli.stress", "drive an entry point with adversarial inputs"),
    "scene": ("fxtool.cli.scene", "build only what a scene manifest uses: specialised, in parallel, cached"),
    "preview": ("fxtool.cli.preview", "write (or --serve) a WebGL page that draws an effect, with its widgets"),
    "lsp": ("fxtool.cli.lsp", "run the language server (stdio) for editors: diagnostics, hover, navigation, fixes"),
}


class _Formatter(argparse.HelpFormatter):
    """argparse's formatter without its `import shutil` (and bz2, lzma, ...) on every start: the width is read as
    shutil.get_terminal_size reads it."""

    def __init__(self, prog, indent_increment=2, max_help_position=24, width=None):
        if width is None:
            import os
            try:
                width = int(os.environ["COLUMNS"])
            except (KeyError, ValueError):
                try:
                    width = os.get_terminal_size(sys.__stdout__.fileno()).columns
                except (AttributeError, ValueError, OSError):
                    width = 80
            width -= 2
        super().__init__(prog, indent_increment, max_help_position, width)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        kwargs.setdefault("allow_abbrev", False)  # `--fi` must not run `--fix`: every flag spelled out
        super().__init__(*args, **kwargs)

    def unknown(self, extras: list):
        """Unrecognized arguments, reported with this (sub)command's usage and the closest valid flag."""
        import difflib
        flags = [s for a in self._actions for s in a.option_strings if a.help != argparse.SUPPRESS]
        message = f"unrecognized arguments: {' '.join(extras)}"
        first = next((x.split("=", 1)[0] for x in extras if x.startswith("-")), None)
        close = difflib.get_close_matches(first, flags, n=1, cutoff=0.5) if first else []
        if not close and first:  # a prefix (`--fi`): the flags it abbreviates
            close = [f for f in flags if f.startswith(first) and first.startswith("--")][:1]
        if close:
            message += f" (did you mean `{close[0]}`?)"
        self.error(message)

    def error(self, message):  # usage errors exit 2, as argparse does, but without a traceback path
        self.print_usage(sys.stderr)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def main(argv=None, fresh_process: bool = False) -> int:
    """Run one command; `fresh_process` (the console script, `python -m fxtool`) adds the start-up treatment."""
    argv = sys.argv[1:] if argv is None else argv
    parser = _Parser(prog="fxtool", description="Tools for DirectX 9 HLSL effect files (.fx/.fxh).")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    # Only the chosen subcommand's module is imported, so `fxtool lint` never loads numpy; and only its parser is
    # made (each argparse parser costs start-up time), all of them when there is none to list them in the help.
    chosen = next((a for a in argv if not a.startswith("-")), None)
    chosen_parser = parser
    for name, (module, help_) in COMMANDS.items() if chosen not in COMMANDS else [(chosen, COMMANDS[chosen])]:
        sp = sub.add_parser(name, help=help_, description=help_)
        if name == chosen:
            mod = importlib.import_module(module)
            mod.add_arguments(sp)
            sp.set_defaults(_module=mod)
            chosen_parser = sp
    args, extras = parser.parse_known_args(argv)
    if extras:
        _deepest(chosen_parser, argv).unknown(extras)
    if args.version:
        from .. import __version__
        print(f"fxtool {__version__}")
        return 0
    if not getattr(args, "_module", None):
        parser.print_help(sys.stderr)
        return 2
    if fresh_process:
        _start_up(args._module)
    from ..diagnostics import FxError
    try:
        return int(args._module.run(args) or 0)
    except FxError as e:
        from .common import print_diagnostics
        print_diagnostics(e.diagnostics)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except RecursionError:
        sys.stderr.write("fxtool: error[E0003]: input nested too deeply\n")
        return 2


def _deepest(parser, argv: list):
    """The innermost (sub)parser `argv` names (`fxtool scene build`): the one whose usage an error shows."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for a in argv:
                if a in action.choices:
                    return _deepest(action.choices[a], argv[argv.index(a) + 1:])
    return parser


def _start_up(module) -> None:
    """The end of a fresh process's start-up: the command's `start_up()` (a command that loads effects imports the
    front end and builds the parser there, common.warm_front_end), with the cyclic garbage collector off (`entry`
    turned it off); then everything made so far is frozen (gc.freeze) and collection turned back on. Start-up makes
    ~30k container objects that live until exit (modules, classes, the parser's tables): collecting them, and walking
    them again in later collections, is wasted work (~15 ms of a cold `fxtool lint`). Not done for `main` called as
    a function: the caller's objects are not ours to freeze."""
    import gc
    try:
        if hasattr(module, "start_up"):
            module.start_up()
    finally:
        gc.freeze()
        # The front end allocates millions of short-lived acyclic objects (tokens, trees, model nodes) on a large
        # file: at the default threshold (700) the young generation is collected every few hundred of them, which
        # made a cold load of a 5 000-line effect ~1.5x slower than with the collector off. Only the command line
        # sets this; a library caller's collector is left as it is.
        gc.set_threshold(50_000, 20, 100)
        gc.enable()


def entry() -> None:
    """The console script and `python -m fxtool`: a fresh process."""
    import gc
    gc.disable()  # until _start_up: see there
    sys.exit(main(fresh_process=True))


if __name__ == "__main__":
    entry()
