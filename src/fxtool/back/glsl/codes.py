"""Diagnostic codes of the GLSL backend (G01xx) and `fail`, the FxError each of them raises."""
from __future__ import annotations

from ...diagnostics import FxError, Span, UNKNOWN_SPAN, error

# Diagnostic codes of the GLSL backend.
G_TARGET = "G0100"  # unknown target
G_SELECT = "G0101"  # unknown technique or pass
G_UNSUPPORTED = "G0102"  # the target cannot express a construct
G_SEMANTIC = "G0103"  # missing or unusable semantic on a shader input/output
G_STAGE = "G0104"  # construct not allowed in this stage (discard in a vertex shader...)
G_ASM = "G0106"  # shader assembly (asm blocks, vs.1.1 files)
G_FIXED = "G0107"  # a pass with no programmable stage (fixed function only)


def fail(code: str, message: str, span: Span = UNKNOWN_SPAN) -> FxError:
    return error(code, message, span or UNKNOWN_SPAN)
