"""Scene builds: compile only the passes a scene uses, specialised, in parallel, from a content-hash cache.

manifest (TOML) -> plan (define combinations, merged by a text scan) -> jobs (one parse per effect file and
define set; specialise, emit) -> cache (two levels) -> outputs, report (`fxtool.scene/1`), depfile. Jobs run
in this process, a local pool, a Dask cluster or any Executor (dispatch); a no-op rebuild is answered from file
metadata (uptodate), which is why the names below are imported on first use: that check loads no planner.
"""
from __future__ import annotations

import sys
import types

__all__ = ["Manifest", "Plan", "load", "parse", "plan"]


class _Package(types.ModuleType):
    """`fxtool.scene.plan` is the planning function, as it was when this package imported it eagerly: importing
    the submodule of that name (which binds it on the package) binds its function instead."""

    def __setattr__(self, name, value):
        if name == "plan" and isinstance(value, types.ModuleType):
            value = value.plan
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str):
    if name in ("Manifest", "load", "parse"):
        from . import manifest
        return getattr(manifest, name)
    if name in ("Plan", "plan"):
        from .plan import Plan  # binds `plan` (the function) on the package
        return Plan if name == "Plan" else globals()["plan"]
    raise AttributeError(f"module 'fxtool.scene' has no attribute '{name}'")
