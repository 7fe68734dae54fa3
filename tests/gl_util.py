"""Shared helpers for GL tests: an EGL moderngl context fixture and a driver that draws a pass through its reflection."""
from __future__ import annotations

import numpy as np
import pytest

_CTX = None
_CTX_ERROR = None


def egl_context():
    """One headless EGL context (Mesa llvmpipe on CI) for the whole session; skip only when EGL is missing."""
    global _CTX, _CTX_ERROR
    if _CTX is None and _CTX_ERROR is None:
        try:
            import moderngl
        except ImportError as e:  # pragma: no cover - CI installs moderngl
            _CTX_ERROR = f"moderngl is not installed ({e})"
        else:
            try:
                _CTX = moderngl.create_standalone_context(backend="egl", require=330)
            except Exception as e:  # pragma: no cover - CI installs Mesa
                _CTX_ERROR = f"no EGL/OpenGL 3.3 context (install libegl-mesa0 libgl1-mesa-dri): {e}"
    if _CTX is None:
        pytest.skip(_CTX_ERROR)
    return _CTX


@pytest.fixture(scope="session")
def gl_ctx():
    return egl_context()


def _dtype_of(glsl_type: str):
    return np.int32 if glsl_type.startswith(("int", "ivec", "uint", "uvec", "bool", "bvec")) else np.float32


def upload_uniforms(prog, reflection: dict, values: dict) -> None:
    """Set every uniform the reflection says to upload. Matrices are given as HLSL (rows x cols) arrays and
    uploaded as their rows in order with transpose = false, exactly as the reflection's convention states."""
    for u in reflection["uniforms"]:
        if not u["upload"]:
            continue
        v = values.get(u["name"], u["default"])
        if v is None:
            raise KeyError(f"no value for uniform '{u['name']}' ({u['hlsl_type']})")
        if u["glsl_name"] not in prog:  # the linker dropped it
            continue
        arr = np.asarray(v, dtype=_dtype_of(u["type"]))
        gl_uniform = prog[u["glsl_name"]]
        data = np.ascontiguousarray(arr).tobytes()
        # the linker may shorten an array to its last used element
        size = gl_uniform.array_length * gl_uniform.dimension * 4
        gl_uniform.write(data[:size])


_FILTERS = {"point": "NEAREST", "none": "NEAREST", "linear": "LINEAR", "anisotropic": "LINEAR"}


def bind_samplers(ctx, prog, reflection: dict, textures: dict) -> list:
    """Create a float texture for each sampler from `textures[hlsl sampler name]` ((H, W, 4) array), apply the
    effect's AddressU/AddressV/MinFilter/MagFilter states from the reflection, and bind it to its unit."""
    import moderngl
    made = []
    for s in reflection["samplers"]:
        img = np.asarray(textures.get(s["name"], np.full((2, 2, 4), 0.5)), dtype=np.float32)
        if img.ndim == 2:
            img = img[None, :, :]
        h, w = img.shape[:2]
        tex = ctx.texture((w, h), 4, np.ascontiguousarray(img).tobytes(), dtype="f4")
        states = {k.lower(): str(v).lower() for k, v in s["states"].items()}
        tex.repeat_x = states.get("addressu", "wrap") == "wrap"
        tex.repeat_y = states.get("addressv", "wrap") == "wrap"
        mag = getattr(moderngl, _FILTERS.get(states.get("magfilter", "linear"), "LINEAR"))
        mn = getattr(moderngl, _FILTERS.get(states.get("minfilter", "linear"), "LINEAR"))
        tex.filter = (mn, mag)
        tex.use(s["unit"])
        if s["glsl_name"] in prog:
            prog[s["glsl_name"]].value = s["unit"]
        made.append(tex)
    return made


def draw(ctx, program, attributes: dict, uniforms: dict, textures=None, size=(8, 8), clear=-1000.0,
         mode=None) -> list:
    """Link `program` (a GlslProgram), build attribute buffers from the reflection's attribute list
    (`attributes[semantic]` is an (N, k) array), upload uniforms and samplers through the reflection, draw
    triangles into float render targets (one per output COLORn) and return each as an (H, W, 4) array
    (row 0 is the bottom row, as GL reads it)."""
    import moderngl
    refl = program.reflection
    prog = ctx.program(vertex_shader=program.vertex, fragment_shader=program.fragment)
    upload_uniforms(prog, refl, uniforms)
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
