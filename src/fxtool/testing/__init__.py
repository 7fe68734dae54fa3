"""Shader tests in pytest (docs/testing.md): `assert_close`, hypothesis `strategies`, and the pytest plugin.

The plugin (`fxtool.testing.plugin`, registered as the `fxtool` pytest11 entry point) adds the fixtures
`fx_effect`, `fx_entry`, `fx_pass`, `fx_image_regression` and `fx_gpu_agree`. Importing this package stays
light (no numpy, no hypothesis): each part is imported where it is used.
"""
from __future__ import annotations

__all__ = ["assert_close", "entry_names", "pass_names"]


def assert_close(actual, expected, rtol=1e-5, atol=1e-6, ulp=None, inputs=None, worst=5):
    """`fxtool.testing.compare.assert_close`: outputs (arrays, or dicts by output) within tolerance, per lane."""
    __tracebackhide__ = True
    from .compare import assert_close as check
    check(actual, expected, rtol=rtol, atol=atol, ulp=ulp, inputs=inputs, worst=worst)


def entry_names(effect) -> list:
    """The entry points of an effect, each name once, in pass order: the shaders its passes bind, or, where it has
    no technique, the functions whose return value carries a semantic."""
    from ..proc.interface import interface
    names = []
    for t in effect.techniques:
        for p in t.passes:
            for b in (p.vertex_shader, p.pixel_shader):
                if b is not None and b.function.name not in names:
                    names.append(b.function.name)
    if names:
        return names
    out = []
    for f in effect.functions:
        if f.body is not None and (f.return_semantic is not None or
                                   any(s.sem is not None for s in interface(f, "pixel").outputs)):
            out.append(f.name)
    return list(dict.fromkeys(out))


def pass_names(effect) -> list:
    """Every pass of an effect as "technique/pass"."""
    return [f"{t.name}/{p.name}" for t in effect.techniques for p in t.passes]
