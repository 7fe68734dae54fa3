"""The effect `fxtool.load` and `fxtool.loads` return: the typed model's Effect with the NumPy backend's entry points.

It sits above every floor, so the model (`ir.nodes.Effect`) stays a plain model class that imports no backend.
"""
from __future__ import annotations

from .ir import nodes


class Effect(nodes.Effect):
    """An effect as users hold it: every field and method of `fxtool.ir.nodes.Effect`, plus `compile_numpy` and
    `compile_pass`. The NumPy backend is imported on first use, so loading an effect stays light. Copies made
    by `proc.specialize` (`--set`, `select.set_values`) keep the class."""
    __slots__ = ()

    def compile_numpy(self, entry: str, args=(), dtype: str = "float32", **kw):
        """An entry point compiled to a vectorized NumPy shader (`fxtool.back.numpy.compile_entry`, docs/numpy.md)."""
        from .back.numpy import compile_entry
        return compile_entry(self, entry, args=args, dtype=dtype, **kw)

    def compile_pass(self, technique=None, pass_=None, dtype: str = "float32", nan_checks: bool = False):
        """(vertex shader, pixel shader) of a technique pass (`fxtool.back.numpy.compile_pass`)."""
        from .back.numpy import compile_pass
        return compile_pass(self, technique, pass_, dtype=dtype, nan_checks=nan_checks)


def as_user_effect(effect: nodes.Effect) -> Effect:
    """`effect` as an Effect of this module, in place: the subclass adds methods only (no fields, no slots), so
    the object keeps its identity and every field."""
    effect.__class__ = Effect
    return effect
