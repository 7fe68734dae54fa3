"""Regenerate src/fxtool/_generated/fx_parser.py, the shipped LALR tables, from grammars/fx.lark.

    pip install lark==1.3.1               # the lark that generated the shipped tables (pinned in the test extra)
    python tools/gen_parser.py            # rewrite the file
    python tools/gen_parser.py --check    # exit 1 when the shipped file is not what this tool generates now
    python tools/gen_parser.py --print    # write the file's text to stdout instead

grammars/fx.lark stays the source of truth. The lark library builds its LALR parser for the grammar (the options
of fxtool.front.parser.build_lark_parser: contextual lexer, positions, placeholders, the TypeNames post-lexer) and
this tool writes down, as plain literals, what that parser computed: the parse table, each state's lexer (its
alternatives in Lark's order, its keyword folding, whether the root regex's match decides it) and each rule's
tree builder. src/fxtool/front/lalr.py runs them with Lark's algorithms, so loading the parser builds almost no
objects. The file records the grammar's SHA-256 and the lark version; tests check that they match grammars/fx.lark
and the pinned lark, and that the shipped parser and the lark-built one give the same trees and errors on every
sample and corpus effect.

The output is reproducible, so that a grammar edit shows in fx_parser.py as a reviewable diff: Lark numbers its
parse states by object identity, and this tool renumbers them breadth-first from the start state. --check
regenerates the file and compares texts.
"""
from __future__ import annotations

import argparse
import hashlib
import re
import sys
from collections import deque
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
GRAMMAR = REPO / "grammars" / "fx.lark"
OUT = REPO / "src" / "fxtool" / "_generated" / "fx_parser.py"


def grammar_digest(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


_DIGEST = re.compile(r"^GRAMMAR_SHA256 = '([0-9a-f]+)'$", re.MULTILINE)
_LARK = re.compile(r"^LARK_VERSION = .*$", re.MULTILINE)


def check(shipped: str | None, generated: str) -> str | None:
    """Why the shipped fx_parser.py text is not `generated` (what this tool makes now), or None when it is."""
    if shipped is None:
        return "MISSING (run tools/gen_parser.py)"
    if shipped == generated:
        return None
    digest = _DIGEST.search(shipped)
    if digest is None or digest.group(1) != _DIGEST.search(generated).group(1):
        return "OUT OF DATE: grammars/fx.lark changed (run tools/gen_parser.py)"
    lark = _LARK.search(shipped)
    if lark is None or lark.group(0) != _LARK.search(generated).group(0):
        return f"OUT OF DATE: generated with another lark ({lark and lark.group(0)}; run tools/gen_parser.py)"
    return "OUT OF DATE: not what tools/gen_parser.py generates from the grammar (run it, review the diff)"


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
        out[name] = {k.pattern.value: k.name for k in sorted(kws, key=lambda k: k.pattern.value)}
    return dict(sorted(out.items()))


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
    return dict(sorted(before.items())), tuple((t.name, string(t)) for t in scan)


def _is_shift(action) -> bool:
    return str(action) == "Shift"


def canonical_states(table) -> list:
    """Lark's parse states in the order fx_parser.py numbers them: breadth-first from the start states (by start
    symbol), each state's shifts and gotos in the order of their symbols' names. Lark numbers its states by where
    their item sets fall in sets of objects, which changes from run to run; this order is the automaton's own."""
    starts = [table.start_states[name] for name in sorted(table.start_states)]
    order, seen = [], set()
    queue = deque(dict.fromkeys(starts))
    seen.update(queue)
    while queue:
        state = queue.popleft()
        order.append(state)
        for _sym, (action, arg) in sorted(table.states[state].items(), key=lambda item: str(item[0])):
            if _is_shift(action) and arg not in seen:
                seen.add(arg)
                queue.append(arg)
    if seen != set(table.states):
        raise SystemExit(f"gen_parser: {len(set(table.states) - seen)} parse states are not reachable from the start")
    return order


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
    table = front.parser._parse_table
    order = canonical_states(table)
    number = {state: i for i, state in enumerate(order)}
    lexers, lexer_index, state_lexer = [], {}, []
    for state in order:
        lx = ctx.lexers[state]
        scan = lx.scanner.terminals
        for t in scan:
            terminals.setdefault(t.name, t.pattern.to_regexp())
        spec = (tuple(t.name for t in scan), _plain_keywords(lx.callback, f"state {state}"), _shared(scan, root_types))
        key = repr(spec)  # Lark builds one lexer per set of symbols a state accepts, so equal ones recur
        if key not in lexer_index:
            lexer_index[key] = len(lexers)
            lexers.append(spec)
        state_lexer.append(lexer_index[key])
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
    for state in order:
        acts = {}
        for sym, (action, arg) in sorted(table.states[state].items(), key=lambda item: str(item[0])):
            acts[str(sym)] = number[arg] if _is_shift(action) else ~rule_index[arg]
        states.append(acts)
    ignore = root.ignore_types
    if any(name in ignore for _, retype, _ in lexers for name in retype) or ignore & set(root.callback):
        raise SystemExit("gen_parser: an ignored terminal has a callback")
    return {"LARK_VERSION": lark.__version__, "START": number[table.start_states["start"]],
            "END": number[table.end_states["start"]], "TERMINALS": dict(sorted(terminals.items())),
            "IGNORE": tuple(sorted(ignore)), "NEWLINES": tuple(sorted(root.newline_types)),
            "ROOT": tuple(t.name for t in root_scan), "ROOT_RETYPE": _plain_keywords(root.callback, "root"),
            "LEXERS": tuple(lexers), "STATE_LEXER": tuple(state_lexer), "RULES": tuple(rules),
            "STATES": tuple(states)}


COMMENTS = {
    "START": "the parser's start state and its accepting state (rule `start`)",
    "TERMINALS": "terminal -> its regular expression",
    "IGNORE": "terminals the lexer skips (comments, white space)",
    "NEWLINES": "terminals whose text may hold newlines (line counting)",
    "ROOT": "the root lexer's alternatives in Lark's order (priority, length, name), keywords folded out",
    "ROOT_RETYPE": "the root lexer's keyword folding: terminal -> {keyword text: keyword terminal}",
    "LEXERS": ("each distinct state lexer: (its alternatives in order, its keyword folding, (before, order) for the "
               "shared root match or None)"),
    "STATE_LEXER": "parser state -> its lexer (index into LEXERS, numbered in order of first use)",
    "RULES": ("rule -> (symbol it reduces to, length, tree name, ?rule (expand one child), children kept "
              "((index, splice), ...) or with placeholders ((index, splice, Nones before), ...) or None, Nones "
              "after (None: no placeholders))"),
    "STATES": ("parser state (numbered breadth-first from START, symbols in name order) -> {symbol: shift to state "
               "(>= 0) or reduce by rule ~value (< 0)}"),
}


def generate() -> str:
    """fx_parser.py for grammars/fx.lark: the same text on every run for the same grammar and lark version (states
    in canonical_states' order, every dict in sorted order, lexers in order of first use)."""
    t = tables()
    grammar = GRAMMAR.read_text(encoding="utf-8")
    lark_version = t.pop("LARK_VERSION")
    out = [('"""The LALR(1) tables for grammars/fx.lark that front/lalr.py runs. Generated: do not edit.\n\n'
            'Generator: tools/gen_parser.py, from the parser the lark library builds for the grammar.\n'
            f'Inputs: grammars/fx.lark (GRAMMAR_SHA256) and lark {lark_version} (LARK_VERSION; the test extra '
            'pins it).\n'
            'Regenerate: python tools/gen_parser.py; check: python tools/gen_parser.py --check (the tests do).\n'
            '"""\n'),
           "# fmt: off\n# ruff: noqa\n",
           f"GRAMMAR_SHA256 = {grammar_digest(grammar)!r}\n",
           f"LARK_VERSION = {lark_version!r}\n",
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
        shipped = OUT.read_text(encoding="utf-8") if OUT.is_file() else None
        try:
            problem, note = check(shipped, generate()), ""
        except ImportError:  # without lark only the grammar can be compared
            digest = shipped and _DIGEST.search(shipped)
            same = bool(digest) and digest.group(1) == grammar_digest(GRAMMAR.read_text(encoding="utf-8"))
            problem = None if same else "OUT OF DATE: grammars/fx.lark changed (run tools/gen_parser.py)"
            note = " (lark is not installed: only the grammar's digest compared)"
        print(f"{OUT.relative_to(REPO)}: {problem or 'up to date'}{note}")
        return 1 if problem else 0
    code = generate()
    if args.print:
        sys.stdout.write(code)
        return 0
    OUT.write_text(code, encoding="utf-8")
    print(f"wrote {OUT.relative_to(REPO)} ({len(code)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
