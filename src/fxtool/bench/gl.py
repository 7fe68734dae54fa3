"""The `gl` bench backend: an entry's GLSL 330 fragment shader (from fxtool.back.glsl) drawn full-screen in Mesa
(moderngl, EGL), its varyings replaced by exact per-pixel fetches from float textures, timed with glFinish."""
from __future__ import annotations

import re
import time

from ..diagnostics import FxError, Span, error
from .runners import Runner, lane_count
from ..codes import E_GL_RUN

_VS = """#version 330
in vec2 fxbench_pos;
void main() { gl_Position = vec4(fxbench_pos, 0.0, 1.0); }
"""
_SWIZZLE = {"float": ".x", "vec2": ".xy", "vec3": ".xyz", "vec4": ""}


def _fail(msg: str, span=None) -> FxError:
    return error(E_GL_RUN, f"gl backend: {msg}", span or Span("<gl>", 1, 1))


def shared_context():
    """The library's one headless Mesa context (fxtool.run.mesa), as a bench error when missing."""
    from ..run import mesa
    try:
        return mesa.context()
    except FxError as e:  # no moderngl, no EGL, no Mesa: the caller reports and skips
        raise _fail(e.diagnostics[0].message) from None


def pass_of_entry(effect, entry: str):
    for t in effect.techniques:
        for p in t.passes:
            if p.pixel_shader is not None and p.pixel_shader.function.name == entry:
                return t, p
    raise _fail(f"no technique pass uses '{entry}' as its pixel shader")


def fetching_fragment(fragment: str, varyings: list) -> str:
    """Replace each `in T v_SEM;` with a sampler and a macro that fetches this pixel's texel."""
    out = fragment
    for v in varyings:
        name, gtype = v["name"], v["type"]
        if gtype not in _SWIZZLE:
            raise _fail(f"varying {name} has type {gtype}, not float/vec2/vec3/vec4")
        pat = re.compile(r"^\s*(?:flat\s+|smooth\s+|noperspective\s+)?in\s+" + re.escape(gtype) + r"\s+"
                         + re.escape(name) + r"\s*;\s*$", re.M)
        if not pat.search(out):
            continue  # the fragment shader does not read it
        tex = "fxbench_in_" + v["semantic"]
        out = pat.sub(f"uniform sampler2D {tex};\n#define {name} (texelFetch({tex}, ivec2(gl_FragCoord.xy), 0)"
                      f"{_SWIZZLE[gtype]})", out, count=1)
    return out


class GLRunner(Runner):
    backend = "gl"
    dtype = "float32"

    def __init__(self, effect, entry, output="COLOR0", components=0, ports=None, size=2048, context=None):
        import numpy as np
        from ..back.glsl import emit_pass
        self.entry, self.output, self.components, self.size = entry, output, components, size
        self.ports = ports or []
        tech, p = pass_of_entry(effect, entry)
        try:
            prog = emit_pass(effect, tech.name, p.name, target="330")
        except FxError:
            raise
        except Exception as e:  # a GLSL backend bug must become a skipped row, not a traceback
            raise _fail(f"the GLSL backend failed on {tech.name}/{p.name}: {type(e).__name__}: {e}") from None
        refl = prog.reflection
        self.varyings = [v for v in refl.get("varyings", [])]
        outs = [o for o in refl.get("outputs", [])] if isinstance(refl.get("outputs"), list) else []
        self.out_index = 0
        for i, o in enumerate(outs):
            if str(o.get("semantic", "")).upper() == output:
                self.out_index = int(o.get("location", i))
        self.uniform_names = {u["name"]: u["glsl_name"] for u in refl.get("uniforms", []) if u.get("used", True)}
        self.fragment = fetching_fragment(prog.fragment, self.varyings)
        self.ctx = context or shared_context()
        try:
            self.program = self.ctx.program(vertex_shader=_VS, fragment_shader=self.fragment)
        except Exception as e:
            raise _fail(f"Mesa rejected the program for {entry}: {str(e)[:300]}") from None
        tri = np.array([-1, -1, 3, -1, -1, 3], dtype="f4")
        self.vbo = self.ctx.buffer(tri.tobytes())
        self.vao = self.ctx.vertex_array(self.program, [(self.vbo, "2f", "fxbench_pos")])
        self.device = self.ctx.info.get("GL_RENDERER", "gl")
        self._fbos = {}

    def _fbo(self, w, h):
        key = (w, h)
        if key not in self._fbos:
            tex = self.ctx.texture((w, h), 4, dtype="f4")
            self._fbos[key] = (self.ctx.framebuffer(color_attachments=[tex]), tex)
        return self._fbos[key]

    def _bind(self, inputs, uniforms, w, h):
        import numpy as np
        textures = []
        n = w * h
        for unit, v in enumerate(self.varyings):
            tname = "fxbench_in_" + v["semantic"]
            if tname not in self.program:
                continue
            a = inputs.get(v["semantic"])
            lanes = lane_count(inputs)
            if a is None:
                a = np.zeros((lanes, 4), np.float32)
            a = np.asarray(a, np.float32).reshape(lanes, -1)
            buf = np.zeros((n, 4), np.float32)
            buf[:, : a.shape[1]] = np.resize(a, (n, a.shape[1]))  # tiles the lanes over the full target
            tex = self.ctx.texture((w, h), 4, buf.tobytes(), dtype="f4")
            tex.use(location=unit)
            self.program[tname].value = unit
            textures.append(tex)
        for name, value in uniforms.items():
            g = self.uniform_names.get(name)
            if g and g in self.program:
                val = np.asarray(value, np.float64)
                self.program[g].value = float(val) if val.ndim == 0 else tuple(float(x) for x in val.reshape(-1))
        return textures

    def evaluate(self, inputs, uniforms):
        import numpy as np
        n = lane_count(inputs)
        w = min(max(n, 1), self.size)
        h = -(-n // w)
        fbo, tex = self._fbo(w, h)
        textures = self._bind(inputs, uniforms, w, h)
        fbo.use()
        self.ctx.viewport = (0, 0, w, h)
        self.vao.render(mode=self.ctx.TRIANGLES, vertices=3)
        data = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype=np.float32).reshape(-1, 4)[:n]
        for t in textures:
            t.release()
        return data[:, : self.components] if self.components else data

    def time(self, batches, runs):
        """Each run draws a full size x size target per batch (inputs tiled), then glFinish."""
        w = h = self.size
        fbo, _ = self._fbo(w, h)
        times = []
        for _ in range(runs):
            total = 0.0
            for inputs, u in batches:
                textures = self._bind(inputs, u, w, h)  # upload outside the timed region
                self.ctx.finish()
                fbo.use()
                self.ctx.viewport = (0, 0, w, h)
                t0 = time.perf_counter()
                self.vao.render(mode=self.ctx.TRIANGLES, vertices=3)
                self.ctx.finish()
                total += time.perf_counter() - t0
                for t in textures:
                    t.release()
            times.append(total)
        return times, w * h * len(batches)
