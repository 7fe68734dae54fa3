"""Diagnostic codes of the NumPy backend (docs/diagnostics.md)."""
from __future__ import annotations

E_UNSUPPORTED = "E0501"  # a construct the backend does not support
E_ENTRY = "E0502"  # no entry, technique or pass to compile; an entry input or output without a semantic
