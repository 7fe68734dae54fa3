"""The fxtool linter: a registry of rules over the typed effect model, configuration, suppression, fixes, output."""
from __future__ import annotations


def check(effect, select=("ALL",), ignore=()) -> list:
    """Lint findings for an already loaded Effect with the default configuration (no noqa handling):
    `select`/`ignore` take codes or prefixes (`"H"` for the numerical hazards). Sorted by location."""
    from . import registry
    from .config import Config
    from .engine import run_rules
    codes = registry.select(list(registry.all_rules()), list(select), list(ignore))
    diags = run_rules(effect, effect.filename, Config(), codes)
    return sorted(diags, key=lambda d: (d.span.file, d.span.line, d.span.col, d.code))
