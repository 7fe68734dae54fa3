"""Scene builds: compile only the passes a scene uses, specialised, in parallel, from a content-hash cache.

manifest (TOML) -> plan (define combinations, merged by a text scan) -> jobs (one parse per effect file and
define set; specialise, emit) -> cache (two levels) -> outputs, report (`fxtool.scene/1`), depfile.
"""
from __future__ import annotations

from .manifest import Manifest, load, parse
from .plan import Plan, plan

__all__ = ["Manifest", "Plan", "load", "parse", "plan"]
