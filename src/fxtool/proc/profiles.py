"""What a shader profile accepts beyond the shared language: SM 1-3 profiles have no integer (bitwise) operations."""
from __future__ import annotations

from ..diagnostics import FxError, error
from ..ir import nodes as N
from .reach import first_reachable
from ..codes import E_LEGACY_BITWISE


BITWISE_OPS = frozenset({"&", "|", "^", "~", "<<", ">>", "&=", "|=", "^=", "<<=", ">>="})


def legacy_profile(profile: str) -> bool:
    """SM 1-3 profiles, the 4_0_level_9_x ones included (they compile to SM 2 bytecode): integers are floats."""
    return profile.startswith(("vs_1_", "vs_2_", "vs_3_", "ps_1_", "ps_2_", "ps_3_")) or "_level_9_" in profile


def _bitwise(n) -> bool:
    return isinstance(n, (N.Binary, N.Unary, N.Assign)) and n.op in BITWISE_OPS


def profile_error(fn: N.Function, profile: str, args=()) -> FxError | None:
    """The error of entry `fn` (with its compile arguments) compiled for `profile`, or None: fxc rejects the
    bitwise operators for legacy targets (they need SM 4 integers)."""
    if not legacy_profile(profile):
        return None
    site = next((n for a in args for n in N.walk(a) if _bitwise(n)), None) or first_reachable(fn, _bitwise)
    if site is None:
        return None
    return error(E_LEGACY_BITWISE, f"bitwise operator '{site.op}' in '{fn.name}' compiled for {profile}: SM 1-3 "
                 "profiles have no integers (the bitwise operators need SM 4)", site.span)
