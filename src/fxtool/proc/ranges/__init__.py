"""Value-range analysis over the typed model: intervals plus vector-length facts, to find numerical hazards.

Each value is a `Range`: an interval holding every component, bounds on the vector's length, and `top` when
nothing is known (inputs, uniforms, parameters, texture reads). Intervals flow through `saturate`, `dot` of
unit vectors, `normalize`, `length`, `max`/`min`/`clamp`, arithmetic, swizzles, constructors and locals. The
length bounds are what make `normalize(l - n * dot(n, l))` visible: with unit `l`, `n` and a factor that
reaches 1, the triangle inequality only bounds the length below by 0 (it is 0 when `l == n`).

Hazards are recorded only where the analysis shows them: the operand is not `top` and its range contains the
bad value. One pass per function in statement order; loop-carried variables are widened to top before the
loop body, so the cost stays linear in the size of the function.

Calls are analysed in context: at each call of a user function whose arguments have known ranges, the callee
is analysed again with its parameters bound to them (to MAX_CALL_DEPTH nested calls; a context seen before is
not analysed twice), and a hazard found only there is recorded with the chain of calls that reaches it
(`Hazard.via`). Facts on `dot(a, b)` of two locals or parameters (from a condition such as `dot(n, l) < 0.99`,
also through a local `d = dot(n, l)`) travel with the arguments, so a caller's guard reaches the helper.
"""
from __future__ import annotations

from .analysis import MAX_CALL_DEPTH, MAX_CONTEXTS, Hazard, RangeResult, _Analyzer, analyze, analyze_function
from .interval import BOOLS, INF, TOP, Range, scalar, vec
from .shapes import same_expr

__all__ = ["analyze", "analyze_function", "Hazard", "RangeResult", "Range", "TOP", "BOOLS", "INF", "scalar", "vec",
           "same_expr", "MAX_CALL_DEPTH", "MAX_CONTEXTS", "_Analyzer"]
