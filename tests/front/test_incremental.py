"""The incremental parser (front/incremental.py) gives what a whole parse gives: the same trees with every position,
the same errors, the same model and lint findings, on every sample and corpus effect and on them edited at random
places; and it parses again only the declarations an edit touched."""
import random

import pytest
from helpers import CORPORA, all_samples, model_as_data

from fxtool._generated import fx_parser as tables
from fxtool.front import incremental, lalr, parser, preprocess
from fxtool.front.incremental import Pieces, cuts
from fxtool.codes import E_SYNTAX
from fxtool.front.pipeline import compile_effect
from fxtool.lint import engine
from fxtool.lint.config import Config

# what a random edit puts in: the characters that make and break declarations, and whole declarations
INSERTS = [";", "}", "{", "x", "\n", " ", "(", ")", "float4 ", "struct S { float a; };\n", '"', "/*", "<", ">",
           "\n}\n", "technique T { pass P { } }\n", "cbuffer B { float b; }\n;\n", "typedef float4 C;\n"]


def _shape(node):
    """A tree as plain data: rule names, token types and texts, and every position (a tree's container ones too)."""
    if isinstance(node, lalr.Tree):
        m = node.meta
        where = None if m.empty else (m.line, m.column, m.end_line, m.end_column, m.start_pos, m.end_pos,
                                      m.container_line, m.container_end_line, m.container_start_pos,
                                      m.container_end_pos)
        return (str(node.data), where, [_shape(c) for c in node.children])
    if node is None:
        return None
    return (node.type, str(node), node.line, node.column, node.end_line, node.end_column, node.start_pos,
            node.end_pos)


def _outcome(parse, text):
    try:
        return _shape(parse(text))
    except (lalr.UnexpectedInput, parser._TooDeep) as e:
        tok = getattr(e, "token", None) or getattr(e, "tok", None)
        return (type(e).__name__, getattr(e, "line", None), getattr(e, "column", None),
                getattr(e, "pos_in_stream", None), tok and (tok.type, str(tok), tok.line, tok.column, tok.start_pos),
                sorted(getattr(e, "expected", None) or ()))


def _edited(text: str, rng: random.Random) -> str:
    k = rng.randrange(len(text) + 1)
    op = rng.choice(["insert", "delete", "repeat"])
    if op == "insert":
        return text[:k] + rng.choice(INSERTS) + text[k:]
    if op == "delete":
        return text[:k] + text[k + rng.randint(1, 30):]
    return text[:k] + text[max(0, k - 60):k] + text[k:]


def _effects():
    """(path, source) of every sample and corpus effect (each corpus file read as text)."""
    files = [str(p) for p in all_samples()] + sorted(str(p) for p in CORPORA.rglob("*.fx"))
    for f in files:
        with open(f, encoding="utf-8", errors="replace") as fh:
            yield f, fh.read()


def _preprocessed():
    for f, src in _effects():
        try:
            yield f, preprocess.preprocess(src, f, {}, []).text
        except Exception:  # noqa: BLE001 - a file the preprocessor rejects has no parse to compare
            continue


def test_after_a_declaration_the_tables_act_as_at_the_start():
    """What makes a piece's own parse that of the whole text: the state after finished top-level declarations
    shifts and goes to where the start state does, with the same lexer."""
    rows = tables.STATES
    after = rows[tables.START]["__start_star_0"]
    for symbol, action in rows[tables.START].items():
        if symbol not in ("$END", "top_decl", "__start_star_0", "start"):
            assert rows[after][symbol] == action, symbol
    assert set(rows[after]) - {"$END", "top_decl"} == set(rows[tables.START]) - {"$END", "top_decl",
                                                                                "__start_star_0", "start"}
    assert tables.STATE_LEXER[after] == tables.STATE_LEXER[tables.START]


def test_cuts_are_line_starts_after_a_semicolon_or_brace_at_depth_zero():
    text = ('float a; // }\nfloat4 f() { return 1; }\n"x;"\nstruct S { float b; };\n/* ;\n*/ float c =\n 1;\n'
            "\n\n")
    starts = cuts(text)
    lines = [text.count("\n", 0, k) + 1 for k in starts]
    assert lines == [1, 2, 3, 5]  # not after the string's or the comment's `;`, not before the blank end


@pytest.mark.parametrize("text", [
    # the `;` of an annotation ends a line: the declaration goes on
    'float x\n<\nstring UIName = "x";\nfloat UIMin = 0;\n>\n= 0.5;\nfloat y;\n',
    # a struct's declarator on the next line: one declaration
    "struct S { float a; }\ns;\nfloat y;\n",
    # a cbuffer's optional `;` on the next line belongs to it, not an empty declaration of its own
    "cbuffer B { float b; }\n;\nfloat y;\n",
    # a piece that fails at its first token: the error is the one the whole parse reports there
    "float a;\n)\nfloat y;\n",
    "float4 f() { return 1; }\nx y;\n",
    "float a;\n\"open\nfloat y;\n",
    "float a;\n",
    "",
    "// only a comment\n",
    # nesting deeper than the parser takes, in the second declaration
    "float a;\nfloat4 f() { return " + "(" * 250 + "1" + ")" * 250 + "; }\nfloat b;\n",
    # the same declaration twice (a header included twice): each gets its own tree
    "float4 g(float4 c) { return c; }\n" * 2 + "float b;\n",
])
def test_pieces_give_the_whole_parse_where_a_cut_is_not_a_declaration_boundary(text):
    assert _outcome(Pieces().parse, text) == _outcome(parser.get_parser().parse, text)


def test_every_sample_and_corpus_effect_edited_at_random_places_parses_as_a_whole():
    rng = random.Random(24)
    whole = parser.get_parser().parse
    checked, differ = 0, []
    for n, (f, text) in enumerate(_preprocessed()):
        pieces = Pieces()
        variants = [text] + ([_edited(text, rng) for _ in range(3)] + [text] if n % 3 == 0 else [])
        for t in variants:
            checked += 1
            if _outcome(pieces.parse, t) != _outcome(whole, t):
                differ.append((f, t))
    assert checked > 300
    assert [f for f, _ in differ] == []


def test_equal_declarations_get_trees_of_their_own():
    text = "float4 g(float4 c) { return c; }\n" * 3
    tree = Pieces().parse(text)
    assert len({id(c) for c in tree.children}) == 3
    assert [c.meta.line for c in tree.children] == [1, 2, 3]


def test_an_edit_parses_only_the_declaration_it_is_in():
    text = "".join(f"float4 f{i}(float4 c : COLOR0) : COLOR0\n{{\n    return c * {i}.0;\n}}\n" for i in range(30))
    pieces = Pieces()
    pieces.parse(text)
    assert pieces.parsed == 30
    edited = text.replace("return c * 7.0;", "return c * 7.25;\n    // a line more")
    assert _shape(pieces.parse(edited)) == _shape(parser.get_parser().parse(edited))
    assert (pieces.parsed, pieces.reused) == (1, 29)  # the rest moved down a line, from the cache


def test_pieces_unused_for_a_few_runs_are_dropped():
    pieces = Pieces()
    text = "float a;\nfloat b;\n"
    for k in range(10):
        pieces.new_run()
        pieces.parse(text + f"float c{k};\n")
        pieces.parse(text + f"float d{k};\n")  # a run parses again (after a syntax error)
    assert len(pieces._cache) == 2 + 2 * (incremental.KEEP_RUNS + 1)  # this run and the last KEEP_RUNS
    pieces.new_run()
    pieces.parse(text)
    assert (pieces.parsed, pieces.reused) == (0, 2)


def _model(text, path, pieces=None):
    try:
        return model_as_data(compile_effect(text, path, recover=True, pieces=pieces))
    except Exception as e:  # noqa: BLE001 - the error (FxError's diagnostics) is the outcome to compare
        return (type(e).__name__, [(d.code, d.message, str(d.span)) for d in getattr(e, "diagnostics", [])])


def test_models_and_errors_equal_a_cold_parse_on_samples_and_the_corpus_edited_at_random():
    """Lint mode: the syntax errors, the recovery past them (the declaration lost, the rest lowered) and the whole
    model equal a cold parse's."""
    rng = random.Random(240)
    effects = list(_effects())
    differ = []
    for n, (f, src) in enumerate(effects):
        if n % 4:
            continue
        pieces = Pieces()
        for t in [src] + [_edited(src, rng) for _ in range(2)]:
            if _model(t, f, pieces) != _model(t, f):
                differ.append(f)
    assert differ == []


def _loads(pieces):
    def load(source, filename, defines, include_dirs, recover, encoding, fs):
        return compile_effect(source, filename, defines, include_dirs, recover, fs=fs, encoding=encoding,
                              pieces=pieces)
    return load


def _findings(res):
    return [(d.code, d.message, d.span.file, d.span.line, d.span.col, d.span.end_line, d.span.end_col)
            for d in res.diagnostics]


def test_a_syntax_error_in_one_declaration_leaves_the_others_findings_as_lint_gives_them():
    src = (all_samples()[0]).read_text()
    path = str(all_samples()[0])
    pieces = Pieces()
    clean = engine.lint_text(src, path, Config(), engine.Options(), load=_loads(pieces))
    assert _findings(clean) == _findings(engine.lint_text(src, path, Config(), engine.Options()))
    lines = src.split("\n")
    k = next(i for i, s in enumerate(lines) if s.strip().startswith("return"))
    broken = "\n".join(lines[:k] + [lines[k].replace("return", "return (", 1)] + lines[k + 1:])
    res = engine.lint_text(broken, path, Config(), engine.Options(), load=_loads(pieces))
    assert _findings(res) == _findings(engine.lint_text(broken, path, Config(), engine.Options()))
    assert any(d.code == E_SYNTAX and d.span.line == k + 1 for d in res.diagnostics)
    assert pieces.parsed <= 2  # the broken declaration, and the text again with it blanked is from the cache


def test_an_included_headers_declarations_come_from_the_cache(tmp_path):
    header = "".join(f"float3 h{i}(float3 v_world) {{ return v_world * {i}.0; }}\n" for i in range(20))
    (tmp_path / "lib.fxh").write_text(header)
    main = '#include "lib.fxh"\nfloat4 ps(float4 c : COLOR0) : COLOR0 { return c; }\n'
    path = str(tmp_path / "main.fx")
    pieces = Pieces()
    first = _model(main, path, pieces)
    assert first == _model(main, path)
    edited = main.replace("return c;", "return c * 2;")
    assert _model(edited, path, pieces) == _model(edited, path)
    assert (pieces.parsed, pieces.reused) == (1, 20)


def test_spans_of_a_source_without_directives_equal_those_of_its_identity_line_table():
    """Preprocessed.span's short cut for the fast path (no line table) gives what the general mapping gives with a
    table that maps every line to itself, for every token of every sample and corpus effect (ends past the line
    start, at it, before the start, and none)."""
    from fxtool.front.preprocess_run import LineMap
    for path, text in list(_effects())[:40]:
        fast = preprocess.Preprocessed(text, {path: text}, [], _name=path)
        table = LineMap()
        table.names.append(path)
        table.remaps.append({})
        lines = text.split("\n")
        general = preprocess.Preprocessed(text, {path: text}, [], [(0, n + 1) for n in range(len(lines))], {},
                                          table, path)
        rng = random.Random(path)
        for ln, line in enumerate(lines[:400], 1):
            for col in range(1, len(line) + 2, 3):
                for end in ((0, 0), (ln, col + rng.randint(1, 9)), (ln + 1, 1), (ln + rng.randint(1, 3), 1),
                            (ln, col), (ln - 1, 4), (ln + 2, rng.randint(0, 5))):
                    assert fast.span(ln, col, *end) == general.span(ln, col, *end), (path, ln, col, end)


def test_spans_taken_over_from_the_last_run_equal_a_cold_parse_after_edits_that_move_lines():
    """Where the text maps to itself (no directives) a run takes over the last run's spans of the positions that
    kept their place (Preprocessed.reuse_spans): after edits that insert and remove lines and characters, one
    after another, the whole model, spans included, equals a cold parse's."""
    rng = random.Random(24)
    plain = [(f, src) for f, src in _effects() if not preprocess._DIRECTIVE_LINE.search(src)
             and not preprocess._PCPP_ONLY.search(src)]
    assert len(plain) >= 5
    for f, src in plain[:12]:
        pieces = Pieces()
        text = src
        for _ in range(5):
            assert _model(text, f, pieces) == _model(text, f), f
            text = _edited(text, rng)
        name, spans = pieces._spans
        assert name == f and spans  # spans were kept for the next run
