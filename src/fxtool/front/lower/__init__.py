"""Lowers the parse tree to the typed effect model: names, types, conversions, overloads, intrinsics, errors."""
# One mixin per construct seam (decls, stmts, exprs, calls, intrinsics, effect), assembled in program.py; the
# parse-tree handlers dispatch by rule name: `top_<rule>`, `stmt_<rule>`, `expr_<rule>`. Its diagnostic codes are
# in fxtool/codes.py.
from .calls import conversion_cost
from .effect import PS_PROFILES, VS_PROFILES
from .program import Lowerer, lower

__all__ = ["PS_PROFILES", "VS_PROFILES", "Lowerer", "conversion_cost", "lower"]
