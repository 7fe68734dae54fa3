"""Shared helpers of the naming rules: name tokens, matrix semantics and the names they imply."""
from __future__ import annotations

import re

from ..proc.spaces import SEMANTIC_TRANSFORMS, matrix_transform, name_space

# Semantics whose vectors are geometric (must carry a space suffix).
VECTOR_SEMANTICS = frozenset(["POSITION", "POSITIONT", "NORMAL", "TANGENT", "BINORMAL", "VPOS"])

IMPLIED_NAMES = {sem: f"{a}_to_{b}" for sem, (a, b) in SEMANTIC_TRANSFORMS.items()}

# Common abbreviations of matrix names and the convention's name for each.
ABBREVIATIONS = {
    "wvp": "object_to_clip", "mvp": "object_to_clip", "worldviewproj": "object_to_clip",
    "worldviewprojection": "object_to_clip", "modelviewprojection": "object_to_clip", "wvpmatrix": "object_to_clip",
    "wv": "object_to_view", "mv": "object_to_view", "worldview": "object_to_view", "modelview": "object_to_view",
    "vp": "world_to_clip", "viewproj": "world_to_clip", "viewprojection": "world_to_clip",
    "world": "object_to_world", "model": "object_to_world", "worldmatrix": "object_to_world",
    "view": "world_to_view", "viewmatrix": "world_to_view",
    "proj": "view_to_clip", "projection": "view_to_clip", "projmatrix": "view_to_clip",
    "worldinverse": "world_to_object", "viewinverse": "view_to_world", "invview": "view_to_world",
    "viewinv": "view_to_world", "worldinv": "world_to_object", "invworld": "world_to_object",
}


def tokens(name: str) -> list:
    """`lightDirWorld` / `light_dir_world` -> ['light', 'dir', 'world']."""
    out = []
    for part in name.split("_"):
        out.extend(t.lower() for t in re.findall(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|\d+", part))
    return [t for t in out if t]


def squash(name: str) -> str:
    return re.sub(r"[^a-z0-9]", "", name.lower())


def has_implied_name(name: str, implied: str) -> bool:
    """`object_to_world` and `object_to_world4x3` carry the implied name `object_to_world`."""
    return re.fullmatch(re.escape(implied) + r"(?:_?\d+(?:x\d+)?)?", name) is not None


__all__ = ["VECTOR_SEMANTICS", "IMPLIED_NAMES", "ABBREVIATIONS", "tokens", "squash", "has_implied_name",
           "matrix_transform", "name_space"]
