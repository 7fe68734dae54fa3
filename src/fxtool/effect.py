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
        """An entry point compiled to a vectorized NumPy shader (`fxtool.back.numpy.compile_entry`, docs/numpy.md):
        `shader(inputs, uniforms=None, textures=None)`, every argument by name (docs/testing.md)."""
        from .back.numpy import compile_entry
        return compile_entry(self, entry, args=args, dtype=dtype, **kw)

    def compile_pass(self, technique=None, pass_=None, dtype: str = "float32", nan_checks: bool = False):
        """A technique pass, callable (`CompiledPass`): it draws the pass and returns its images by output
        semantic. It also unpacks as the (vertex shader, pixel shader) pair of `fxtool.back.numpy.compile_pass`."""
        return CompiledPass(self, technique, pass_, dtype, nan_checks)


class CompiledPass:
    """A pass compiled to NumPy: `pass_(mesh="sphere", uniforms=None, textures=None, size=(64, 64))` draws it
    as `fxtool render` draws (fxtool.run.render.render_numpy, with its default uniforms and textures under the
    ones given) and returns {output semantic: image}: `COLOR0`..`COLOR3` as float32 (H, W, 4), row 0 the top,
    background 0; `DEPTH0` (a pixel shader that writes depth) as (H, W). `mesh` is "sphere", "quad" or vertex
    arrays by semantic ({"POSITION0": (N, 4), ...}; `indices`: (T, 3) triangles, default every three vertices
    one triangle; the transforms default to the sphere's camera)."""

    def __init__(self, effect, technique, pass_, dtype="float32", nan_checks=False):
        from .back.numpy import compile_pass, find_pass
        from .proc.interface import interface
        p = find_pass(effect, technique, pass_)
        self.effect = effect
        self.technique = next(t.name for t in effect.techniques if p in t.passes)
        self.pass_name = p.name
        self.vertex, self.pixel = compile_pass(effect, self.technique, p.name, dtype=dtype, nan_checks=nan_checks)
        self.outputs = []  # the pixel shader's output semantics, COLOR0 first
        if self.pixel is not None:
            fn = effect.function(self.pixel.entry)
            sems = [s.semantic for s in interface(fn, "pixel").outputs if s.semantic]
            self.outputs = sorted(set(sems), key=lambda k: (k != "COLOR0", k))

    def __iter__(self):  # `vs, ps = effect.compile_pass(...)`
        return iter((self.vertex, self.pixel))

    def __repr__(self):
        return f"<CompiledPass {self.technique}/{self.pass_name}>"

    def __call__(self, mesh="sphere", uniforms=None, textures=None, size=(64, 64), indices=None) -> dict:
        import numpy as np

        from .run.render import default_textures, default_uniforms, render_numpy
        if isinstance(mesh, dict):
            attrs = {k: np.asarray(v, np.float64) for k, v in mesh.items()}
            if "POSITION0" not in attrs and "POSITION" in attrs:
                attrs["POSITION0"] = attrs.pop("POSITION")
            if "POSITION0" not in attrs:
                raise ValueError(f"vertex arrays need POSITION0 (given: {', '.join(sorted(attrs)) or 'none'})")
            count = len(attrs["POSITION0"])
            tris = np.arange(count - count % 3).reshape(-1, 3) if indices is None else np.asarray(indices, np.int64)
            if tris.ndim != 2 or tris.shape[1] != 3 or (tris.size and (tris.min() < 0 or tris.max() >= count)):
                raise ValueError(f"indices must be (T, 3) vertex numbers below {count}, not shape {tris.shape}")
            drawn, camera = (attrs, tris), "sphere"
        elif mesh in ("sphere", "quad"):
            drawn = camera = mesh
        else:
            raise ValueError(f"mesh must be 'sphere', 'quad' or vertex arrays by semantic, not {mesh!r}")
        width, height = size
        uniforms = {**default_uniforms(self.effect, camera, width, height), **(uniforms or {})}
        textures = {**default_textures(self.effect), **(textures or {})}
        images = {}
        for sem in self.outputs or ["COLOR0"]:
            ps = self.pixel if sem == "COLOR0" or self.pixel is None else _Retargeted(self.pixel, sem)
            image = render_numpy(self.effect, (self.vertex, ps), drawn, (width, height), uniforms, textures)
            images[sem] = image[..., 0].copy() if sem.startswith("DEPTH") else image
        return images


class _Retargeted:
    """A pixel shader whose output `semantic` is drawn as if it were COLOR0: the renderer draws one render
    target, so each further output of a pass is one more draw of it."""

    def __init__(self, shader, semantic):
        self.shader = shader
        self.semantic = semantic
        self.entry = shader.entry

    def __call__(self, *args, **kw):
        import numpy as np
        out = dict(self.shader(*args, **kw))
        v = np.asarray(out[self.semantic], np.float32)
        v = v.reshape(len(v), -1)
        if v.shape[1] == 1:  # a scalar (depth): in every channel
            v = np.repeat(v, 4, 1)
        elif v.shape[1] < 4:  # the missing components as D3D9 fills them: (0, 0, 0, 1)
            v = np.concatenate([v, np.tile(np.float32([0, 0, 0, 1])[v.shape[1]:], (len(v), 1))], 1)
        out["COLOR0"] = v
        return out


def as_user_effect(effect: nodes.Effect) -> Effect:
    """`effect` as an Effect of this module, in place: the subclass adds methods only (no fields, no slots), so
    the object keeps its identity and every field."""
    effect.__class__ = Effect
    return effect
