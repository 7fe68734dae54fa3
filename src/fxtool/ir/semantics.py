"""Semantics: parsing and normalising (`texcoord1` → TEXCOORD1, D3D10 `SV_*` aliases) and their per-stage meaning."""
from __future__ import annotations

from . import nodes as N

# D3D10 system-value names accepted in DX9 effects, with the DX9 semantic they stand for.
SV_SEMANTICS = {"SV_TARGET": "COLOR", "SV_POSITION": "POSITION", "SV_DEPTH": "DEPTH", "SV_ISFRONTFACE": "VFACE"}


def parse_semantic(text: str) -> N.Semantic:
    """`texcoord1` → TEXCOORD1, `COLOR` → COLOR0, `SV_Target2` → COLOR2 (raw text kept)."""
    up = text.upper()
    i = len(up)
    while i > 0 and up[i - 1].isdigit():
        i -= 1
    name, index = up[:i], int(up[i:]) if i < len(up) else 0
    name = SV_SEMANTICS.get(name, name)
    return N.Semantic(name, index, text)


def stage_semantic(sem: N.Semantic, stage: str, direction: str) -> N.Semantic:
    """The DX9 meaning of a semantic at a use: `SV_Position` read by a pixel shader is VPOS."""
    if sem.name == "POSITION" and stage == "pixel" and direction == "in" and sem.raw.upper().startswith("SV_"):
        return N.Semantic("VPOS", sem.index, sem.raw)
    return sem
