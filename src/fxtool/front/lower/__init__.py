"""Lowers the parse tree to the typed effect model: names, types, conversions, overloads, intrinsics, errors."""
# One mixin per construct seam (decls, stmts, exprs, calls, intrinsics, effect), assembled in program.py; the
# parse-tree handlers dispatch by rule name: `top_<rule>`, `stmt_<rule>`, `expr_<rule>`.
from .calls import conversion_cost
from .codes import (E_ARGS, E_BAD_STMT, E_CONST, E_DIV_ZERO, E_LVALUE, E_NO_FUNCTION, E_NO_OVERLOAD, E_NO_RETURN,
                    E_PROFILE, E_RECURSION, E_REDEFINED, E_STATE, E_SWIZZLE, E_TECH_FUNCTION, E_TYPE, E_UNDECLARED,
                    E_VS_DISCARD)
from .effect import PS_PROFILES, VS_PROFILES
from .program import Lowerer, lower

__all__ = ["E_ARGS", "E_BAD_STMT", "E_CONST", "E_DIV_ZERO", "E_LVALUE", "E_NO_FUNCTION", "E_NO_OVERLOAD",
           "E_NO_RETURN", "E_PROFILE", "E_RECURSION", "E_REDEFINED", "E_STATE", "E_SWIZZLE", "E_TECH_FUNCTION",
           "E_TYPE", "E_UNDECLARED", "E_VS_DISCARD", "PS_PROFILES", "VS_PROFILES", "Lowerer", "conversion_cost",
           "lower"]
