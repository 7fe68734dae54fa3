"""The requests on an analysed document: hover, navigation, symbols, folding, completion, help, actions, rename."""
from __future__ import annotations

import os
import re

from lsprotocol import types as T

from ..ir import nodes as N
from ..ir.types import StructField
from . import complete, hover
from .convert import Converter, uri_of
from .index import folding_ranges
from .text import Lines

_KIND = {"field": T.CompletionItemKind.Field, "function": T.CompletionItemKind.Function,
         "variable": T.CompletionItemKind.Variable, "keyword": T.CompletionItemKind.Keyword,
         "value": T.CompletionItemKind.EnumMember, "property": T.CompletionItemKind.Property,
         "struct": T.CompletionItemKind.Struct, "snippet": T.CompletionItemKind.Snippet}


def _name_of(target) -> str:
    return target[1] if isinstance(target, tuple) else target.name


def _occ_location(conv: Converter, o) -> T.Location:
    return conv.location(o.file, o.line, o.col, o.line, o.end_col)


def _state_at(effect, path, line, col):
    for owner in [g for g in effect.globals] + [p for t in effect.techniques for p in t.passes]:
        for st in owner.states:
            sp = st.span
            if sp.file == path and sp.line == line and sp.col <= col <= sp.col + len(st.name):
                return st
    return None


def hover_at(a, path, line, col, conv: Converter):
    idx = a.index
    macro = idx.macro_at(path, line, col)
    occ = idx.at(path, line, col)
    text = None
    if macro is not None and (occ is None or not occ.declaration):
        text, where = hover.macro_hover(macro), None
    elif occ is not None:
        text = hover.hover_text(occ, a)
        where = conv.range(path, occ.line, occ.col, occ.line, occ.end_col)
    elif a.effect is not None:
        st = _state_at(a.effect, path, line, col)
        if st is not None:
            text = hover.state_hover(st)
            where = conv.range(path, st.span.line, st.span.col, st.span.line, st.span.col + len(st.name))
    if text is None:
        w = idx.lines[path].word_at(line, col) if path in idx.lines else None
        if w and w[0] in hover.intrinsic_docs.DOCS:
            text, where = hover.intrinsic_hover(w[0]), conv.range(path, line, w[1], line, w[2])
        elif w and w[0].upper().rstrip("0123456789") in hover.SEMANTICS:
            from ..ir.semantics import parse_semantic
            text, where = hover.semantic_text(parse_semantic(w[0])), conv.range(path, line, w[1], line, w[2])
    if text is None:
        return None
    return T.Hover(T.MarkupContent(T.MarkupKind.Markdown, text), where)


def definition(a, path, line, col, conv: Converter):
    idx = a.index
    occ = idx.at(path, line, col)
    macro = idx.macro_at(path, line, col)
    if macro is not None and (occ is None or not occ.declaration):
        return [conv.location(macro.file, macro.line, macro.col, macro.line, macro.col + len(macro.name))]
    if occ is None or isinstance(occ.target, tuple):
        return None
    decl = idx.declaration(occ.target)
    if decl is None:
        return None
    if isinstance(occ.target, N.Function):  # every overload's definition
        return [_occ_location(conv, o) for o in idx.occurrences if o.declaration and isinstance(o.target, N.Function)
                and o.target.name == occ.target.name]
    return [_occ_location(conv, decl)]


def references(a, path, line, col, conv: Converter, include_declaration: bool = True):
    idx = a.index
    occ = idx.at(path, line, col)
    macro = idx.macro_at(path, line, col)
    if macro is not None and (occ is None or not occ.declaration):
        return [_occ_location(conv, o) for o in idx.macro_references(macro.name)]
    if occ is None:
        return None
    out = [o for o in idx.references(occ.target) if include_declaration or not o.declaration]
    return [_occ_location(conv, o) for o in sorted(set(out), key=lambda o: (o.file, o.line, o.col))]


def highlights(a, path, line, col, conv: Converter):
    locs = references(a, path, line, col, conv) or []
    doc = uri_of(path)
    occ = a.index.at(path, line, col)
    out = []
    for loc in locs:
        if loc.uri != doc:
            continue
        kind = T.DocumentHighlightKind.Text
        if occ is not None and isinstance(occ.target, N.Variable):
            kind = T.DocumentHighlightKind.Read
        out.append(T.DocumentHighlight(loc.range, kind))
    return out


def _symbol(conv, path, name, kind, line, col, end, detail=None, children=None):
    sel = conv.range(path, line, col, line, col + len(name))
    full = conv.range(path, line, 1, end[0], end[1]) if end else sel
    if (full.start.line, full.start.character) > (sel.start.line, sel.start.character):
        full = T.Range(sel.start, full.end)
    return T.DocumentSymbol(name or "(anonymous)", kind, full, sel, detail=detail, children=children or None)


def document_symbols(a, path, conv: Converter) -> list:
    e, idx = a.effect, a.index
    if e is None:
        return []
    lines = idx.lines.get(path) or Lines("")
    out = []
    for t in e.techniques:
        if t.span.file != path:
            continue
        passes = []
        for p in t.passes:
            shaders = [_symbol(conv, path, b.function.name, T.SymbolKind.Function, b.span.line, b.span.col, None,
                               f"{b.stage} shader, {b.profile}")
                       for b in (p.vertex_shader, p.pixel_shader) if b is not None and b.span.file == path]
            pl, pc = idx.pass_names.get(id(p), (p.span.line, p.span.col))
            passes.append(_symbol(conv, path, p.name, T.SymbolKind.Module, pl, pc,
                                  lines.block_end(p.span.line, p.span.col), "pass", shaders))
        tl, tc = idx.technique_names.get(id(t), (t.span.line, t.span.col))
        out.append(_symbol(conv, path, t.name, T.SymbolKind.Class, tl, tc, lines.block_end(t.span.line, t.span.col),
                           "technique", passes))
    for fn in e.functions:
        if fn.span.file == path and fn.body is not None:
            end = (fn.body.span.end_line, fn.body.span.end_col)
            out.append(_symbol(conv, path, fn.name, T.SymbolKind.Function, fn.span.line, fn.span.col, end,
                               hover.signature(fn)))
    for s in e.structs:
        if s.span.file == path:
            fields = [_symbol(conv, path, f.name, T.SymbolKind.Field, f.span.line, f.span.col, None, str(f.type))
                      for f in s.fields if f.span.file == path]
            out.append(_symbol(conv, path, s.name, T.SymbolKind.Struct, s.span.line, s.span.col,
                               lines.block_end(s.span.line, s.span.col, ";"), "struct", fields))
    for g in e.globals:
        if g.span.file != path or g.synthetic:
            continue
        ty = str(g.type).lower()
        kind = T.SymbolKind.Variable if ty.startswith(("sampler", "texture")) else \
            (T.SymbolKind.Constant if not g.is_uniform else T.SymbolKind.Property)
        what = "sampler" if ty.startswith("sampler") else ("texture" if ty.startswith("texture") else
                                                            ("uniform" if g.is_uniform else "static"))
        out.append(_symbol(conv, path, g.name, kind, g.span.line, g.span.col, None, f"{what} {g.type}"))
    out.sort(key=lambda s: (s.range.start.line, s.range.start.character))
    return out


def folding(text: str) -> list:
    return [T.FoldingRange(a - 1, b - 1, kind=T.FoldingRangeKind.Region) for a, b in folding_ranges(Lines(text))]


def completion(a, text, path, line, col) -> T.CompletionList:
    items = complete.completions(text, line, col, a.effect if a else None, path)
    seen, out = set(), []
    for it in items:
        if it.label in seen:
            continue
        seen.add(it.label)
        out.append(T.CompletionItem(it.label, kind=_KIND.get(it.kind), detail=it.detail or None,
                                    documentation=it.doc or None))
    return T.CompletionList(is_incomplete=False, items=out)


def signature_help(a, text, path, line, col):
    call = complete.call_at(text, line, col)
    if call is None:
        return None
    name, arg = call
    sigs = complete.signatures_for(name, a.effect if a else None)
    if not sigs:
        return None
    out = [T.SignatureInformation(label, documentation=doc or None,
                                  parameters=[T.ParameterInformation(p) for p in params])
           for label, params, doc in sigs]
    active = next((i for i, (_, params, _) in enumerate(sigs) if len(params) > arg), 0)
    return T.SignatureHelp(out, active_signature=active, active_parameter=arg)


# ---------------------------------------------------------------------------- code actions
def code_actions(a, path, rng: T.Range, conv: Converter, uri: str) -> list:
    lines = conv.lines(path)
    start = lines.from_lsp(rng.start.line, rng.start.character)
    end = lines.from_lsp(rng.end.line, rng.end.character)
    out = []
    for d in a.result.diagnostics:
        if os.path.realpath(os.path.abspath(d.span.file)) != path:
            continue
        if (d.span.end_line, d.span.end_col) < start or (d.span.line, d.span.col) > end:
            continue
        diag = conv.diagnostic(d, path)
        if d.fix is not None:
            edits = [T.TextEdit(conv.span_range(sp), new) for sp, new in d.fix.edits]
            safe = d.fix.safe
            out.append(T.CodeAction(f"{d.fix.message} ({d.code})" + ("" if safe else " [unsafe]"),
                                    kind=T.CodeActionKind.QuickFix, diagnostics=[diag], is_preferred=safe,
                                    edit=T.WorkspaceEdit(changes={uri: edits})))
        if not d.code.startswith("E"):
            out.append(_noqa_action(d, diag, lines, uri))
    return out


_NOQA = re.compile(r"//\s*noqa(?::\s*([A-Za-z]+[0-9]+(?:[\s,]+[A-Za-z]+[0-9]+)*))?", re.I)


def _noqa_action(d, diag, lines: Lines, uri: str) -> T.CodeAction:
    """`// noqa: CODE` at the end of the diagnostic's line, or CODE added to the line's noqa list."""
    s = lines.line(d.span.line)
    m = _NOQA.search(s)
    if m and m.group(1) is None:  # a bare noqa already suppresses everything
        new = s
    elif m:
        new = s[:m.end(1)] + f", {d.code}" + s[m.end(1):]
    else:
        new = s.rstrip() + f"  // noqa: {d.code}"
    edit = T.TextEdit(T.Range(T.Position(*lines.to_lsp(d.span.line, 1)),
                              T.Position(*lines.to_lsp(d.span.line, len(s) + 1))), new)
    return T.CodeAction(f"Suppress {d.code} on this line (// noqa: {d.code})", kind=T.CodeActionKind.QuickFix,
                        diagnostics=[diag], edit=T.WorkspaceEdit(changes={uri: [edit]}))


# ---------------------------------------------------------------------------- rename
class RenameRefused(Exception):
    """Why a name cannot be renamed here (shown to the user)."""


def rename_target(a, path, line, col):
    """The variable or struct field at the position, or RenameRefused with the reason: what the host application
    sees by name (a uniform, texture or sampler, a uniform struct's field, a technique or pass) is renamed only
    by an unsafe fix, so not here."""
    occ = a.index.at(path, line, col)
    if occ is None or a.effect is None:
        raise RenameRefused("no variable or parameter here")
    t = occ.target
    if isinstance(t, N.Variable) and a.context.host_visible(t) or isinstance(t, (N.Technique, N.Pass)):
        raise RenameRefused(f"'{_name_of(t)}' is visible to the application (it sets or finds it by name): "
                            "renaming it is an unsafe fix (`fxtool lint --fix --unsafe-fixes`), not a rename")
    if isinstance(t, (N.Variable, StructField)):
        return occ
    raise RenameRefused(f"'{_name_of(t)}': rename changes variables, parameters and struct fields")


def rename(a, path, line, col, new_name: str, conv: Converter, uri: str) -> T.WorkspaceEdit:
    occ = rename_target(a, path, line, col)
    from ..proc.namer import RULES
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", new_name) or new_name in RULES["glsl"].words \
            or new_name in hover.intrinsic_docs.DOCS or new_name in complete.TYPES:
        raise RenameRefused(f"'{new_name}' is not a name a variable can take")
    t = occ.target
    if isinstance(t, StructField):
        struct = next((s for s in a.effect.structs if any(f is t for f in s.fields)), None)
        fix = a.context.field_rename_fix(struct, t, new_name, "rename") if struct is not None else None
    else:
        fix = a.context.rename_fix(t, new_name, "rename")
    if fix is None:
        raise RenameRefused(f"'{new_name}' is already in use, or '{t.name}' is written through a macro "
                            "or in another file")
    if not fix.safe:  # the lint engine's own judgement: as for its unsafe fixes
        raise RenameRefused(f"'{t.name}' is visible to the application: renaming it is an unsafe fix")
    return T.WorkspaceEdit(changes={uri: [T.TextEdit(conv.span_range(sp), new) for sp, new in fix.edits]})
