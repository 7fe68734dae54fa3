"""`fxtool lsp`: the language server on standard input and output (needs the optional extra `fxtool[lsp]`)."""
from __future__ import annotations


def add_arguments(p) -> None:
    p.add_argument("--stdio", action="store_true",
                   help="talk over standard input and output (the default and only transport; accepted because "
                        "editors pass it)")


def run(args) -> int:
    from .common import require_extra
    require_extra("lsp", "fxtool lsp")
    try:
        import lsprotocol.types  # noqa: F401
    except ImportError:
        require_extra("lsp", "fxtool lsp (lsprotocol)")
    from ..lsp.server import main
    return main()


def start_up() -> None:
    """The front end and the lint rules imported, the parser built, during start-up (cli._start_up)."""
    from .lint import start_up as lint_start_up
    lint_start_up()
