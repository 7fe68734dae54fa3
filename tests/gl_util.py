"""Shared helpers for GL tests: an EGL moderngl context fixture and a driver that draws a pass through its reflection."""
from __future__ import annotations

import numpy as np
import pytest

def egl_context():
    """The library's shared headless EGL context (Mesa llvmpipe on CI); skip only when EGL is missing."""
    from fxtool.run import mesa
    from fxtool.diagnostics import FxError
    try:
        return mesa.context()
    except FxError as e:  # pragma: no cover - CI installs moderngl and Mesa
        pytest.skip(e.diagnostics[0].message)


@pytest.fixture(scope="session")
def gl_ctx():
    return egl_context()


def bind_samplers(ctx, prog, reflection: dict, textures: dict) -> list:
    """fxtool.run.mesa.bind_samplers, with a mid-grey 2x2 texture for samplers the test gives none."""
    from fxtool.run import mesa
    full = dict(textures)
    for s in reflection["samplers"]:
        if s["name"] not in full and s.get("texture") not in full:
            shape = {"samplerCube": (6, 2, 2), "sampler3D": (2, 2, 2), "sampler1D": (2,)}.get(s.get("type"), (2, 2))
            full[s["name"]] = np.full(shape + (4,), 0.5)
    return mesa.bind_samplers(ctx, prog, reflection, full)


def draw(ctx, program, attributes: dict, uniforms: dict, textures=None, size=(8, 8), clear=-1000.0,
         mode=None) -> list:
    """Link `program` (a GlslProgram), build attribute buffers from the reflection's attribute list
    (`attributes[semantic]` is an (N, k) array), upload uniforms and samplers through the reflection, draw
    triangles into float render targets (one per output COLORn) and return each as an (H, W, 4) array
    (row 0 is the bottom row, as GL reads it)."""
    import moderngl

    from fxtool.run import mesa
    refl = program.reflection
    prog = ctx.program(vertex_shader=program.vertex, fragment_shader=program.fragment)
    mesa.upload_uniforms(prog, refl, uniforms, strict=True)
    keep = bind_samplers(ctx, prog, refl, textures or {})
    content = []
    n = None
    for a in refl["attributes"]:
        data = np.asarray(attributes[a["semantic"]], dtype=np.float32)
        if data.ndim == 1:
            data = data[:, None]
        n = len(data)
        if a["name"] in prog:
            content.append((ctx.buffer(np.ascontiguousarray(data).tobytes()), f"{data.shape[1]}f", a["name"]))
    vao = ctx.vertex_array(prog, content) if content else ctx.vertex_array(prog, [])
    colors = [o for o in refl["outputs"] if o["semantic"].startswith("COLOR")]
    targets = [ctx.texture(size, 4, dtype="f4") for _ in colors] or [ctx.texture(size, 4, dtype="f4")]
    fbo = ctx.framebuffer(color_attachments=targets)
    fbo.use()
    ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
    for i in range(len(targets)):
        fbo.clear(clear, clear, clear, clear)
    vao.render(mode if mode is not None else moderngl.TRIANGLES, vertices=n or 3)
    out = [np.frombuffer(t.read(), dtype=np.float32).reshape(size[1], size[0], 4).copy() for t in targets]
    for obj in [vao, fbo, prog, *targets, *keep, *(c[0] for c in content)]:
        obj.release()
    return out


def quad(lo=-1.0, hi=1.0) -> np.ndarray:
    """Two triangles covering [lo, hi]^2 (z = 0), as float4 positions."""
    p = [(lo, lo), (hi, lo), (hi, hi), (lo, lo), (hi, hi), (lo, hi)]
    return np.array([(x, y, 0.0, 1.0) for x, y in p], dtype=np.float32)


def pixel_centres_ndc(width: int, height: int) -> tuple:
    """NDC x, y of every pixel centre, shaped (H, W), row 0 at the bottom (GL order)."""
    xs = (np.arange(width) + 0.5) / width * 2 - 1
    ys = (np.arange(height) + 0.5) / height * 2 - 1
    return np.meshgrid(xs, ys)
