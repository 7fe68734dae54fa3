"""Shared helpers for GL tests: the EGL moderngl context (conftest.py's gl_ctx fixture holds it), glslangValidator
on both stages of a program, a driver that draws a pass through its reflection, and the NumPy-vs-Mesa
cross-check's textures and pixel comparison (tests/run/test_crosscheck*.py)."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from fxtool.testing.images import interior  # the covered pixels whose neighbours are covered too


def assert_glslang_accepts(program, folder) -> None:
    """Both stages of an emitted GLSL program pass glslangValidator (each written to `folder` first)."""
    for stage, text in (("vert", program.vertex), ("frag", program.fragment)):
        path = Path(folder) / f"s.{stage}"
        path.write_text(text)
        r = subprocess.run(["glslangValidator", str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + text


def egl_context():
    """The library's shared headless EGL context (Mesa llvmpipe on CI); skip only when EGL is missing."""
    from fxtool.run import mesa
    from fxtool.diagnostics import FxError
    try:
        return mesa.context()
    except FxError as e:  # pragma: no cover - CI installs moderngl and Mesa
        pytest.skip(e.diagnostics[0].message)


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


# --------------------------------------------------------------------------- NumPy-vs-Mesa cross-check
# Textures are smooth functions (periodic in u and v, continuous across cube faces), so a lookup turns the
# last-bit differences of the two paths' texture coordinates into equally small colour differences; a
# point-sampled lookup (or a cube lookup near a face edge: D3D9 filters each face on its own) can still land on
# the neighbouring texel where a coordinate sits on a boundary, and is allowed that on a few pixels.
TEXELS = 32
POINT_FLIP_PIXELS = 0.02  # pixels (a fraction) where jumping lookups (env_map: two a pixel) differ, by <= a texel step
TEXEL_STEP = 2 * np.pi * 0.4 / TEXELS  # largest difference between neighbouring texels of the smooth textures
SAMPLER_DIMS = {"sampler1D": "1D", "sampler2D": "2D", "sampler3D": "3D", "samplerCube": "CUBE"}


def _smooth(u, v, w=0.0):
    """Four channels of smooth periodic functions of texture coordinates in [0, 1]."""
    k = 2 * np.pi
    return np.stack([0.5 + 0.4 * np.sin(k * u) * np.cos(k * v), 0.5 + 0.4 * np.cos(k * (u + w)),
                     0.5 + 0.4 * np.sin(k * (v + w)), 0.75 + 0.2 * np.cos(k * (u - v))], -1)


def smooth_textures(effect, dims=None):
    """A smooth texture per sampler of the effect, in the NumPy backend's layout (row 0 = v 0). `dims`: sampler
    name -> "1D"/"2D"/"3D"/"CUBE" where the declared type does not say (a generic `sampler` takes the dimension
    of its lookups; SAMPLER_DIMS maps a GLSL reflection's sampler types)."""
    from fxtool.ir.types import SamplerType
    c = (np.arange(TEXELS) + 0.5) / TEXELS
    out = {}
    for g in effect.globals:
        if not isinstance(g.type, SamplerType):
            continue
        dim = (dims or {}).get(g.name, g.type.dim)
        if dim == "1D":
            out[g.name] = _smooth(c, 0.25 * c)
        elif dim == "3D":
            w, v, u = np.meshgrid(c, c, c, indexing="ij")
            out[g.name] = _smooth(u, v, w)
        elif dim == "CUBE":
            # each texel holds a smooth function of its direction, so neighbouring faces meet continuously
            v, u = np.meshgrid(2 * c - 1, 2 * c - 1, indexing="ij")
            one = np.ones_like(u)
            dirs = [(one, -v, -u), (-one, -v, u), (u, one, v), (u, -one, -v), (u, -v, one), (-u, -v, -one)]
            faces = []
            for x, y, z in dirs:
                n = np.sqrt(x * x + y * y + z * z)
                faces.append(np.stack([0.5 + 0.4 * x / n, 0.5 + 0.4 * y / n, 0.5 + 0.4 * z / n, one], -1))
            out[g.name] = np.stack(faces)
        else:
            v, u = np.meshgrid(c, c, indexing="ij")
            out[g.name] = _smooth(u, v)
    return out


def discontinuous_lookups(reflection) -> bool:
    """Point filtering, and D3D9's per-face cube filtering, make a lookup jump where a coordinate crosses a
    texel boundary or a cube face edge."""
    return any(s["type"] == "samplerCube" or any(str(v).lower() in ("point", "none") for k, v in s["states"].items()
                                                  if k.lower() in ("magfilter", "minfilter"))
               for s in reflection["samplers"])




def drawn_pixels(a, b) -> int:
    """Interior pixels both images cover."""
    return int((interior(np.abs(a).sum(-1) > 0) & interior(np.abs(b).sum(-1) > 0)).sum())


def assert_same_pixels(a, b, reflection, bound=None, rtol=1e-5, atol=1e-6):
    """The NumPy image `a` and the Mesa image `b` of one pass agree: coverage apart from edges, NaN where the
    other has NaN, the rest within rtol/atol (or within the absolute `bound`); with discontinuous lookups a few
    pixels may differ by up to one texel step."""
    cov_a = np.abs(a).sum(-1) > 0
    cov_b = np.abs(b).sum(-1) > 0
    both = interior(cov_a) & interior(cov_b)
    assert both.sum() > 100, "the pass draws (almost) nothing"
    assert (cov_a != cov_b).sum() <= 0.05 * cov_a.sum()  # coverage differs only along edges
    x, y = a[both], b[both]
    finite = np.isfinite(x) & np.isfinite(y)
    assert np.array_equal(np.isnan(x), np.isnan(y))
    if bound is not None:
        assert np.abs(x - y)[finite].max() <= bound
        return
    if discontinuous_lookups(reflection):
        off = ~np.isclose(x, y, rtol=rtol, atol=atol).all(-1)
        assert off.mean() <= POINT_FLIP_PIXELS, f"{off.mean():.2%} of pixels differ"
        assert np.abs(x - y)[finite].max() <= TEXEL_STEP
        x, y = x[~off], y[~off]
        finite = np.isfinite(x) & np.isfinite(y)
    np.testing.assert_allclose(x[finite], y[finite], rtol=rtol, atol=atol)
