"""The rule registry: maps codes (N naming, S spaces, C correctness, H hazards) to rule checks and their docs."""
from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from dataclasses import dataclass

# Rule modules, one per rule (fxtool.lint.rules.<module>); imported on first use of the registry.
RULE_MODULES = (
    "n001_vector_space_suffix", "n002_matrix_semantic_name", "n003_matrix_abbreviation", "n004_matrix_from_to",
    "n005_input_output_names",
    "s001_matrix_space_mismatch", "s002_store_space_mismatch", "s003_mixed_spaces",
    "c001_unused_uniform", "c002_unused_function", "c003_unused_local", "c004_unused_parameter",
    "c005_read_before_assign", "c006_unread_vs_output", "c007_unwritten_ps_input", "c008_vs_without_position",
    "c009_ps_without_color", "c010_implicit_truncation", "c011_integer_division", "c012_shadowed_name",
    "c013_unreachable_code", "c014_loop_variable_after_loop", "c100_unused_noqa",
    "h001_normalize_zero", "h002_division_by_zero", "h003_sqrt_log_domain", "h004_acos_asin_domain",
    "h005_pow_negative_base",
)

CATEGORIES = {"N": "naming", "S": "spaces", "C": "correctness", "H": "numerical hazards"}

# The safety of a rename fix (lint.context.Context.rename_fix decides per finding).
RENAME_FIX_SAFETY = ("The fix is safe when it renames a local, a parameter or a struct field (one bound by "
                     "semantics); it is unsafe, applied only with `--fix --unsafe-fixes`, when it renames a name the "
                     "host application looks up: a uniform, texture or sampler, a field of a uniform's struct, or a "
                     "uniform parameter of a plain shader file's entry point.")


@dataclass
class Rule:
    code: str
    name: str
    summary: str  # one line: what the rule reports
    check: Callable  # check(ctx) -> iterable of Diagnostic
    fixable: bool
    doc: str  # the rule module's docstring (markdown)
    fix_safety: str = ""  # when its fixes are safe and when --unsafe-fixes is needed

    @property
    def category(self) -> str:
        return CATEGORIES.get(self.code[0], "other")


_RULES: dict = {}
_LOADED = False


def rule(code: str, name: str, fixable: bool = False, fix_safety: str = ""):
    """Decorator for a rule's check function; the docs come from the rule module's docstring."""
    def deco(fn):
        doc = (sys.modules[fn.__module__].__doc__ or "").strip()
        summary = doc.splitlines()[0] if doc else name
        prefix = f"{code} {name}: "
        if summary.startswith(prefix):
            summary = summary[len(prefix):]
        summary = summary[:1].upper() + summary[1:]
        _RULES[code] = Rule(code, name, summary, fn, fixable, doc, fix_safety)
        return fn
    return deco


def all_rules() -> dict:
    """code -> Rule for every rule, in code order."""
    global _LOADED
    if not _LOADED:
        for m in RULE_MODULES:
            importlib.import_module(f"fxtool.lint.rules.{m}")
        _LOADED = True
    return dict(sorted(_RULES.items()))


def get(code: str):
    return all_rules().get(code.upper())


def matches(code: str, selector: str) -> bool:
    """`ALL`, a category letter, a prefix (`C0`) or an exact code."""
    s = selector.strip().upper()
    return s == "ALL" or code.startswith(s)


def select(codes, select=("ALL",), ignore=(), extend_select=()) -> set:
    """The enabled codes: most specific selector wins, as in ruff (`--select C --ignore C003`)."""
    out = set()
    for code in codes:
        best, on = -1, False
        for sel, enabled in [(s, True) for s in list(select) + list(extend_select)] + [(s, False) for s in ignore]:
            if matches(code, sel):
                spec = 0 if sel.strip().upper() == "ALL" else len(sel.strip())
                if spec > best or (spec == best and not enabled):
                    best, on = spec, enabled
        if on:
            out.add(code)
    return out
