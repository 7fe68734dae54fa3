"""GLSL backend: every technique pass as a GLSL vertex + fragment program with reflection JSON (110 … 300es)."""
from __future__ import annotations

from .program import GlslProgram, emit_effect, emit_pass, emit_stages
from .targets import TARGET_NAMES

__all__ = ["GlslProgram", "emit_pass", "emit_effect", "emit_stages", "TARGET_NAMES"]
