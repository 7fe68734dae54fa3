"""Regenerate src/fxtool/front/fx_parser.py, the shipped LALR tables, from grammars/fx.lark.

    python tools/gen_parser.py            # rewrite the file
    python tools/gen_parser.py --check    # exit 1 when the grammar changed since the file was generated

grammars/fx.lark stays the source of truth. The lark library builds its LALR parser for the grammar (the options
of fxtool.front.parser.build_lark_parser: contextual lexer, positions, placeholders, the TypeNames post-lexer) and
this tool writes down, as plain literals, what that parser computed: the parse table, each state's lexer (its
alternatives in Lark's order, its keyword folding, whether the root regex's match decides it) and each rule's
tree builder. src/fxtool/front/lalr.py runs them with Lark's algorithms, so loading the parser builds almost no
objects. The file records the grammar's SHA-256; tests check that it matches grammars/fx.lark and that the shipped
parser and the lark-built one give the same trees and errors on every sample and corpus effect.
"""
from __future__ import annotations

import argparse
import hashlib
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
GRAMMAR = REPO / "grammars" / "fx.lark"
OUT = REPO / "src" / "fxtool" / "front" / "fx_parser.py"


def grammar_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def shipped_digest() -> str | None:
    """The grammar digest the shipped file was generated from (read as text: importing it is not needed)."""
    if not OUT.is_file():
        return None
    m = re.search(r"^GRAMMAR_SHA256 = '([0-9a-f]+)'$", OUT.read_text(encoding="utf-8"), re.MULTILINE)
    return m.group(1) if m else None


def _plain_keywords(callback, where: str) -> dict:
    """A lexer's keyword folding (Lark's `unless` callbacks) as {terminal: {keyword text: keyword terminal}}."""
    from lark.lexer import PatternStr, UnlessCallback
    out = {}
    for name, cb in callback.items():
        if not isinstance(cb, UnlessCallback):
            raise SystemExit(f"gen_parser: {where}: callback on {name} is not keyword folding")
        kws = cb.scanner.terminals
        if any(not isinstance(k.pattern, PatternStr) or k.pattern.flags for k in kws):
            raise SystemExit(f"gen_parser: {where}: {name} folds a keyword with flags or a regex")
        out[name] = {k.pattern.value: k.name for k in kws}
    return out


def _shared(scan, root_types):
    """(before, order) for lalr.Parser._match, or None where the state's alternatives outside the root's are not
    all plain strings (the state then always uses its own regex)."""
    from lark.lexer import PatternStr

    def string(t):
        return t.pattern.value if isinstance(t.pattern, PatternStr) and not t.pattern.flags else None
    if any(string(t) is None for t in scan if t.name not in root_types):
        return None
    before, shadows = {}, []  # terminal -> the extra keyword strings ahead of it in the state's order
    for t in scan:
        if t.name in root_types:
            before[t.name] = tuple(shadows)
        else:
            shadows.append(t.pattern.value)
    return before, tuple((t.name, string(t)) for t in scan)


def stored_regex(pattern: str) -> tuple:
    """What re.compile(pattern) hands the regex engine, for lalr.compile_stored (as re._compiler.compile makes it)."""
    from fxtool.front.lalr import sre_key
    try:
        from re import _compiler, _parser
    except ImportError:  # Python 3.10
        import sre_compile as _compiler
        import sre_parse as _parser
    parsed = _parser.parse(pattern, 0)
    groupindex = parsed.state.groupdict
    indexgroup = [None] * parsed.state.groups
    for name, i in groupindex.items():
        indexgroup[i] = name
    code = tuple(int(c) for c in _compiler._code(parsed, 0))  # plain ints (re's opcodes are named ints)
    return (sre_key(), pattern, parsed.state.flags, code, parsed.state.groups - 1, tuple(groupindex.items()),
            tuple(indexgroup))


def tables() -> dict:
    """The literals of fx_parser.py, read off the parser the lark library builds from the grammar."""
    import lark
    from lark.parse_tree_builder import (
        ChildFilterLALR,
        ChildFilterLALR_NoPlaceholders,
        ExpandSingleChild,
        PropagatePositions,
    )
    sys.path.insert(0, str(REPO / "src"))
    from fxtool.front.lalr import _alternation as alternation
    from fxtool.front.parser import build_lark_parser
    lp = build_lark_parser()
    front = lp.parser
    ctx = front.lexer.lexer  # PostLexConnector -> ContextualLexer
    root = ctx.root_lexer
    if root.user_callbacks:
        raise SystemExit("gen_parser: lexer callbacks are not supported")
    root_scan = root.scanner.terminals
    root_types = {t.name for t in root_scan}
    terminals = {t.name: t.pattern.to_regexp() for t in root_scan}
    lexers, lexer_index, state_lexer = [], {}, []
    table = front.parser._parse_table
    n_states = len(table.states)
    if sorted(table.states) != list(range(n_states)):
        raise SystemExit("gen_parser: parse states are not numbered 0..n-1")
    for state in range(n_states):
        lx = ctx.lexers[state]
        if id(lx) not in lexer_index:
            scan = lx.scanner.terminals
            for t in scan:
                terminals.setdefault(t.name, t.pattern.to_regexp())
            lexer_index[id(lx)] = len(lexers)
            lexers.append((tuple(t.name for t in scan), _plain_keywords(lx.callback, f"state {state}"),
                           _shared(scan, root_types)))
        state_lexer.append(lexer_index[id(lx)])
    rule_index, rules = {}, []
    for rule, chain in lp._parse_tree_builder.rule_builders:
        include, nones_after, expand1 = None, None, False
        for w in chain:
            if w is ExpandSingleChild:
                expand1 = True
            elif getattr(w, "func", None) is ChildFilterLALR_NoPlaceholders:
                include = tuple(tuple(x) for x in w.args[0])
            elif getattr(w, "func", None) is ChildFilterLALR:
                include, nones_after = tuple(tuple(x) for x in w.args[0]), w.args[1]
            elif w is not PropagatePositions:
                raise SystemExit(f"gen_parser: rule {rule}: tree builder {w} is not supported")
        name = rule.alias or rule.options.template_source or rule.origin.name
        rule_index[rule] = len(rules)
        rules.append((str(rule.origin.name), len(rule.expansion), str(name), expand1, include, nones_after))
    states = []
    for state in range(n_states):
        acts = {}
        for sym, (action, arg) in table.states[state].items():
            acts[str(sym)] = arg if str(action) == "Shift" else ~rule_index[arg]
        states.append(acts)
    ignore = root.ignore_types
    if any(name in ignore for _, retype, _ in lexers for name in retype) or ignore & set(root.callback):
        raise SystemExit("gen_parser: an ignored terminal has a callback")
    root_regex = alternation(tuple(t.name for t in root_scan), terminals)
    return {"LARK_VERSION": lark.__version__, "START": table.start_states["start"], "END": table.end_states["start"],
            "TERMINALS": terminals, "IGNORE": tuple(sorted(ignore)), "NEWLINES": tuple(sorted(root.newline_types)),
            "ROOT": tuple(t.name for t in root_scan), "ROOT_RETYPE": _plain_keywords(root.callback, "root"),
            "ROOT_SRE": stored_regex(root_regex),
            "LEXERS": tuple(lexers), "STATE_LEXER": tuple(state_lexer), "RULES": tuple(rules),
            "STATES": tuple(states)}


COMMENTS = {
    "START": "the parser's start state and its accepting state (rule `start`)",
    "TERMINALS": "terminal -> its regular expression",
    "IGNORE": "terminals the lexer skips (comments, white space)",
    "NEWLINES": "terminals whose text may hold newlines (line counting)",
    "ROOT": "the root lexer's alternatives in Lark's order (priority, length, name), keywords folded out",
    "ROOT_RETYPE": "the root lexer's keyword folding: terminal -> {keyword text: keyword terminal}",
    "ROOT_SRE": ("the root lexer's regex as this generator's interpreter compiled it (lalr.compile_stored: used by "
                 "an interpreter with the same regex engine, compiled again by any other)"),
    "LEXERS": ("each distinct state lexer: (its alternatives in order, its keyword folding, (before, order) for the "
               "shared root match or None)"),
    "STATE_LEXER": "parser state -> its lexer (index into LEXERS)",
    "RULES": ("rule -> (symbol it reduces to, length, tree name, ?rule (expand one child), children kept "
              "((index, splice), ...) or with placeholders ((index, splice, Nones before), ...) or None, Nones "
              "after (None: no placeholders))"),
    "STATES": "parser state -> {symbol: shift to state (>= 0) or reduce by rule ~value (< 0)}",
}


def generate() -> str:
    """fx_parser.py for grammars/fx.lark. Lark numbers states and tokens in an order that varies from run to run
    (sets of objects), so two runs differ in text but not in meaning; the file records the grammar's digest."""
    t = tables()
    grammar = GRAMMAR.read_text(encoding="utf-8")
    out = [('"""The LALR(1) tables for grammars/fx.lark that front/lalr.py runs: generated by tools/gen_parser.py '
            'from the parser\nthe lark library builds for the grammar. Do not edit: change the grammar and rerun the '
            'tool."""\n'),
           "# fmt: off\n# ruff: noqa\n",
           f"GRAMMAR_SHA256 = {grammar_digest(grammar)!r}\n",
           f"LARK_VERSION = {t.pop('LARK_VERSION')!r}\n",
           f"# {COMMENTS['START']}\nSTART, END = {t.pop('START')!r}, {t.pop('END')!r}\n"]
    for key, value in t.items():
        out.append(f"# {COMMENTS[key]}\n")
        if isinstance(value, tuple) and value and isinstance(value[0], (tuple, dict)):
            out.append(f"{key} = (\n" + "".join(f"    {v!r},\n" for v in value) + ")\n")
        else:
            out.append(f"{key} = {value!r}\n")
    return "".join(out)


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
