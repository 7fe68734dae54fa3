"""GLSL backend: every technique pass as a GLSL vertex + fragment program with reflection JSON (110 … 300es)."""
from __future__ import annotations

from .codes import G_ASM, G_FIXED, G_SELECT, G_SEMANTIC, G_STAGE, G_TARGET, G_UNSUPPORTED
from .program import GlslProgram, emit_effect, emit_pass, emit_stages
from .targets import TARGET_NAMES

__all__ = ["GlslProgram", "emit_pass", "emit_effect", "emit_stages", "TARGET_NAMES",
           "G_TARGET", "G_SELECT", "G_UNSUPPORTED", "G_SEMANTIC", "G_STAGE", "G_ASM", "G_FIXED"]
