"""Regenerate src/fxtool/front/fx_parser.py, the shipped standalone parser, from grammars/fx.lark.

    python tools/gen_parser.py            # rewrite the file
    python tools/gen_parser.py --check    # exit 1 when the grammar changed since the file was generated

grammars/fx.lark stays the source of truth: the file is Lark's standalone generator output (MPL-2.0, its notice
kept at the top) for that grammar, with the edits in `EDITS` applied so that loading it imports none of the
optional `regex` module, `logging`, `dataclasses` and `inspect` (all cost start-up time and the parser needs none).
The file records the grammar's SHA-256; tests check that it matches grammars/fx.lark and that the shipped parser and a
Lark parser built from the grammar give the same trees on every sample and corpus effect.
"""
from __future__ import annotations

import argparse
import hashlib
import io
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
GRAMMAR = REPO / "grammars" / "fx.lark"
OUT = REPO / "src" / "fxtool" / "front" / "fx_parser.py"
# the options fxtool.front.parser uses (start rule, lexer, positions, placeholders)
OPTIONS = ["-s", "start", "-l", "contextual", "--propagate_positions", "--maybe_placeholders"]

# (Lark's text, replacement): exact, each must occur once
EDITS = [
    ("import logging\n", ""),
    ('logger: logging.Logger = logging.getLogger("lark")\nlogger.addHandler(logging.StreamHandler())\n',
     "class _SilentLogger:  # fxtool: Lark logs nothing at CRITICAL; importing logging costs start-up time\n"
     "    def _drop(self, *args, **kwargs):\n"
     "        pass\n"
     "    debug = info = warning = error = exception = critical = setLevel = _drop\n\n\n"
     "logger = _SilentLogger()\n"),
    ("logger.setLevel(logging.CRITICAL)\n", ""),
    ("import pickle, zlib, base64\n",
     "# fxtool: pickle, zlib and base64 serve only Lark's cache files and compressed data, "
     "which this file never uses\n"),
    ("try:\n    import regex\n    _has_regex = True\nexcept ImportError:\n    _has_regex = False\n",
     "_has_regex = False  # fxtool: the grammar needs only `re`; importing `regex` costs start-up time\n"),
    ("from dataclasses import dataclass\n", ""),
    ("@dataclass(frozen=True)\nclass TextSlice(Generic[AnyStr]):\n"
     "    #--\n    text: AnyStr\n    start: int\n    end: int\n\n"
     "    def __post_init__(self):\n",
     "class TextSlice(Generic[AnyStr]):\n"
     "    #-- fxtool: a plain class, not a frozen dataclass (importing dataclasses costs start-up time)\n"
     "    text: AnyStr\n    start: int\n    end: int\n\n"
     "    def __repr__(self):\n"
     "        return f'TextSlice(text={self.text!r}, start={self.start!r}, end={self.end!r})'\n\n"
     "    def __init__(self, text, start, end):\n"
     "        self.text, self.start, self.end = text, start, end\n"),
    ("    def deserialize(cls: Type[_T], data: Dict[str, Any], memo: Dict[int, Any]) -> _T:\n"
     "        namespace = getattr(cls, '__serialize_namespace__', [])\n",
     "    def deserialize(cls: Type[_T], data: Dict[str, Any], memo: Dict[int, Any]) -> _T:\n"
     "        if '@' in data:  # fxtool: a reference first (most calls), before building the namespace\n"
     "            return memo[data['@']]\n"
     "        namespace = getattr(cls, '__serialize_namespace__', [])\n"),
    ("from inspect import getmembers, getmro\n", ""),
    ("    def _apply_v_args(cls, visit_wrapper):\n        mro = getmro(cls)\n",
     "    def _apply_v_args(cls, visit_wrapper):\n"
     "        from inspect import getmembers, getmro  # fxtool: imported where used (start-up time)\n"
     "        mro = getmro(cls)\n"),
]


def grammar_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def shipped_digest() -> str | None:
    """The grammar digest the shipped file was generated from (read as text: importing it is not needed)."""
    if not OUT.is_file():
        return None
    m = re.search(r"^GRAMMAR_SHA256 = '([0-9a-f]+)'$", OUT.read_text(encoding="utf-8"), re.M)
    return m.group(1) if m else None


def generate() -> str:
    """The standalone parser for grammars/fx.lark. Lark numbers states and tokens in an order that varies from run
    to run, so two runs differ in text but not in meaning; the shipped file records the grammar's digest."""
    import lark
    from lark.tools import build_lalr, lalr_argparser
    from lark.tools.standalone import gen_standalone
    grammar = GRAMMAR.read_text(encoding="utf-8")
    ns = lalr_argparser.parse_args([*OPTIONS, str(GRAMMAR)])
    try:
        parser, _ = build_lalr(ns)
    finally:
        ns.grammar_file.close()
    buf = io.StringIO()
    gen_standalone(parser, out=buf, compress=False)
    code = buf.getvalue()
    for old, new in EDITS:
        if code.count(old) != 1:
            raise SystemExit(f"gen_parser: Lark {lark.__version__}'s output changed; edit not applicable: {old!r}")
        code = code.replace(old, new)
    header = ('"""The LALR parser for grammars/fx.lark: generated by tools/gen_parser.py with Lark\'s standalone tool '
              '(MPL-2.0, notice below).\nDo not edit: change the grammar and rerun the tool."""\n'
              f"GRAMMAR_SHA256 = {grammar_digest(grammar)!r}\n"
              f"LARK_VERSION = {lark.__version__!r}\n")
    return header + code


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 when the shipped file is out of date")
    ap.add_argument("--print", action="store_true", help="print the file instead of writing it")
    args = ap.parse_args()
    if args.check:
        same = shipped_digest() == grammar_digest(GRAMMAR.read_text(encoding="utf-8"))
        print(f"{OUT.relative_to(REPO)}: {'up to date' if same else 'OUT OF DATE (run tools/gen_parser.py)'}")
        return 0 if same else 1
    code = generate()
    if args.print:
        sys.stdout.write(code)
        return 0
    OUT.write_text(code, encoding="utf-8")
    print(f"wrote {OUT.relative_to(REPO)} ({len(code)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
