"""Runs emitted GLSL in a real driver (moderngl over EGL: Mesa llvmpipe, headless) through the reflection
JSON only: attributes by semantic, uniforms as HLSL rows with transpose = false, textures with the effect's
sampler states. Used by `fxtool render --backend gl`, the bench's gl backend and the test suite."""
from __future__ import annotations

import ctypes

from ..diagnostics import Span, error
from ..codes import G_NO_CONTEXT


_CTX = None
_GL = None  # libOpenGL, for the few calls moderngl does not wrap (mirrored addressing, 1D textures)

# GL enums
_TEXTURE_1D, _TEXTURE_WRAP_S, _TEXTURE_MIN_FILTER, _TEXTURE_MAG_FILTER = 0x0DE0, 0x2802, 0x2801, 0x2800
_NEAREST, _LINEAR, _REPEAT, _CLAMP_TO_EDGE, _CLAMP_TO_BORDER, _MIRRORED_REPEAT = (
    0x2600, 0x2601, 0x2901, 0x812F, 0x812D, 0x8370)
_TEXTURE_WRAP = (0x2802, 0x2803, 0x8072)  # S, T, R
_TEXTURE_BORDER_COLOR, _RGBA, _RGBA32F, _FLOAT, _TEXTURE0 = 0x1004, 0x1908, 0x8814, 0x1406, 0x84C0
_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F
_WRAP_MODES = {"wrap": _REPEAT, "clamp": _CLAMP_TO_EDGE, "border": _CLAMP_TO_BORDER, "mirror": _MIRRORED_REPEAT,
               "mirroronce": _MIRRORED_REPEAT}


def context():
    """The shared headless GL 3.3+ context; FxError G0200 when moderngl or EGL/Mesa is missing."""
    global _CTX
    if _CTX is None:
        try:
            import moderngl
            _CTX = moderngl.create_standalone_context(backend="egl", require=330)
        except Exception as e:
            raise error(G_NO_CONTEXT, f"cannot create a headless GL context (install moderngl and Mesa's "
                                            f"libegl-mesa0 libgl1-mesa-dri): {e}", Span("<gl>", 1, 1)) from None
    return _CTX


def _gl():
    global _GL
    if _GL is None:
        _GL = ctypes.CDLL("libOpenGL.so.0")
    return _GL


def _int_type(glsl_type: str) -> bool:
    return glsl_type.startswith(("int", "ivec", "uint", "uvec", "bool", "bvec"))


def upload_uniforms(prog, reflection: dict, values: dict, strict: bool = False) -> None:
    """Set every uniform the reflection says to upload, from `values[hlsl name]` or the reflection's default.
    Matrices are HLSL (rows, cols) arrays uploaded row after row with transpose = false, as the reflection's
    convention says (a non-square one with layout "columns", on 110/100es, column after column); arrays have
    a leading count axis. `strict`: a uniform with no value is a KeyError."""
    import numpy as np
    for u in reflection["uniforms"]:
        if not u.get("upload", u.get("used", True)):
            continue
        v = values.get(u["name"], u.get("default"))
        if v is None and strict:
            raise KeyError(f"no value for uniform '{u['name']}' ({u.get('hlsl_type', u['type'])})")
        if v is not None and "fields" in u:  # a struct (or an array of them): field by field
            _upload_struct(prog, u["glsl_name"], u["fields"], v)
            continue
        if v is None or u["glsl_name"] not in prog:
            continue  # no value to give, or the linker dropped it
        arr = np.asarray(v, dtype=np.int32 if _int_type(u["type"]) else np.float32)
        if u.get("layout") == "columns":  # non-square matrices on 110/100es: each matrix's columns in order
            from ..ir.types import parse_builtin
            mt = parse_builtin(u["hlsl_type"].split("[")[0].strip())
            rows, cols = mt.rows, mt.cols
            arr = np.swapaxes(arr.reshape(-1, rows, cols), -1, -2)
        arr = np.ascontiguousarray(arr)
        target = prog[u["glsl_name"]]
        data = arr.tobytes()
        size = target.array_length * target.dimension * 4  # the linker may shorten an array to its last used element
        target.write(data[:size])


def _upload_struct(prog, glsl_name: str, fields: list, value) -> None:
    """Set a struct uniform's members (`value`: field name -> value, a list of them for an array) through the
    names moderngl lists (`s.a`, `s[1].a`); a padded matrix field (matN, back/glsl/matrices.py) gets its HLSL
    rows in its top-left corner."""
    import numpy as np
    if isinstance(value, (list, tuple)):
        for i, element in enumerate(value):
            _upload_struct(prog, f"{glsl_name}[{i}]", fields, element)
        return
    for f in fields:
        v = value.get(f["name"])
        name = f"{glsl_name}.{f['glsl_name']}"
        if v is None:
            continue
        if "fields" in f:
            _upload_struct(prog, name, f["fields"], v)
            continue
        arr = np.asarray(v, dtype=np.int32 if _int_type(f["type"]) else np.float32)
        side = f["type"].split("[")[0]
        if side.startswith("mat") and "x" not in side and arr.ndim >= 2 and arr.shape[-1] != arr.shape[-2]:
            n = int(side[3:])
            padded = np.zeros(arr.shape[:-2] + (n, n), arr.dtype)
            padded[..., :arr.shape[-2], :arr.shape[-1]] = arr
            arr = padded
        if name in prog:  # else the linker dropped it
            target = prog[name]
            target.write(np.ascontiguousarray(arr).tobytes()[:target.array_length * target.dimension * 4])


def _states(s: dict):
    """(linear filtering, wrap mode per axis, border RGBA) from a reflection sampler's D3D states, read as the
    NumPy backend reads them (one reading: D3D10's `Filter` where no Min/MagFilter is set, a vector BorderColor)."""
    from ..back.numpy.runtime import sampler_state
    linear, addresses, border = sampler_state(s.get("states", {}))
    return linear, tuple(_WRAP_MODES[a] for a in addresses), tuple(float(c) for c in border)


def bind_samplers(ctx, prog, reflection: dict, textures: dict) -> list:
    """Upload each sampler's texture (`textures[sampler name]` or `[texture name]`: (W, 4) 1D, (H, W, 4) 2D,
    (D, H, W, 4) 3D, (6, S, S, 4) cube in D3D face order; row 0 = v 0; for a 2D texture a MipChain of such
    levels, uploaded as its mipmaps) and bind it to its unit with the effect's filter and addressing. Returns
    the GL objects to release."""
    import numpy as np

    from ..back.numpy.sampling import MipChain
    keep = []
    for s in reflection["samplers"]:
        img = textures.get(s["name"])
        if img is None and s.get("texture"):
            img = textures.get(s["texture"])
        if img is None or _sampler_uniform(prog, s["glsl_name"]) is None:
            continue
        mips = [np.ascontiguousarray(np.asarray(m, dtype=np.float32)) for m in img[1:]] \
            if isinstance(img, MipChain) else []
        img = np.ascontiguousarray(np.asarray(img[0] if isinstance(img, MipChain) else img, dtype=np.float32))
        linear, wraps, border = _states(s)
        unit = s["unit"]
        kind = s.get("type", "")
        if kind == "sampler1D":
            row = img if img.ndim == 2 else img.reshape((-1,) + img.shape[-2:])[0]  # (H, W, 4): row 0, as NumPy
            keep.append(_texture_1d(np.ascontiguousarray(row), unit, linear, wraps[0]))
        else:
            if kind == "samplerCube":
                tex = ctx.texture_cube((img.shape[2], img.shape[1]), 4, img.tobytes(), dtype="f4")
                _gl().glDisable(_TEXTURE_CUBE_MAP_SEAMLESS)  # D3D9 filters each cube face on its own
            elif kind == "sampler3D":
                tex = ctx.texture3d((img.shape[2], img.shape[1], img.shape[0]), 4, img.tobytes(), dtype="f4")
            else:
                if img.ndim == 2:  # a 1D texture bound as N x 1 2D on targets without 1D textures
                    img = img[None]
                tex = ctx.texture((img.shape[1], img.shape[0]), 4, img.tobytes(), dtype="f4")
                if mips:
                    tex.build_mipmaps(0, len(mips))  # allocates the levels, each then written as given
                    for level, m in enumerate(mips, 1):
                        tex.write(m.tobytes(), level=level)
            tex.use(unit)
            sampler = ctx.sampler(texture=tex)
            import moderngl
            f = moderngl.LINEAR if linear else moderngl.NEAREST
            sampler.filter = (_min_filter(s, mips), f)
            glo = sampler._glo  # moderngl exposes no public GL name for samplers
            for axis, mode in zip(_TEXTURE_WRAP, wraps):
                _gl().glSamplerParameteri(glo, axis, mode)
            _gl().glSamplerParameterfv(glo, _TEXTURE_BORDER_COLOR, (ctypes.c_float * 4)(*border))
            sampler.use(unit)
            keep += [tex, sampler]
        _set_unit(prog, s["glsl_name"], unit)
    return keep


def _sampler_uniform(prog, glsl_name: str):
    """(moderngl uniform, element index or None) of a sampler or of one element of a sampler array (`samB[1]`:
    moderngl lists the array once, as `samB`); None where the linker dropped it (unused)."""
    base, _, rest = glsl_name.partition("[")
    if base not in prog:
        return None
    if not rest:
        return prog[base], None
    k = int(rest.rstrip("]"))
    return (prog[base], k) if k < prog[base].array_length else None


def _set_unit(prog, glsl_name: str, unit: int):
    """Set a sampler uniform, or one element of a sampler array, to texture unit `unit`."""
    uniform, k = _sampler_uniform(prog, glsl_name)
    if k is None:
        uniform.value = unit
        return
    units = uniform.value
    units = list(units) if isinstance(units, (list, tuple)) else [units]
    units[k] = unit
    uniform.value = units if uniform.array_length > 1 else units[0]


def _min_filter(s: dict, mips: list):
    """The GL minification filter of a reflection sampler: without mip levels the magnification filter (as the
    NumPy backend samples one level); with them (a MipChain) D3D9's MinFilter and MipFilter."""
    import moderngl

    from ..back.numpy.sampling import sampler_state
    state = sampler_state(s.get("states", {}))
    if not mips:
        return moderngl.LINEAR if state[0] else moderngl.NEAREST
    if state.mip == "none":
        return moderngl.LINEAR if state.min_linear else moderngl.NEAREST
    return {(True, "linear"): moderngl.LINEAR_MIPMAP_LINEAR, (True, "point"): moderngl.LINEAR_MIPMAP_NEAREST,
            (False, "linear"): moderngl.NEAREST_MIPMAP_LINEAR,
            (False, "point"): moderngl.NEAREST_MIPMAP_NEAREST}[(state.min_linear, state.mip)]


class _Texture1D:
    """A 1D float texture made with raw GL (moderngl has none); release() deletes it."""

    def __init__(self, name):
        self.name = name

    def release(self):
        _gl().glDeleteTextures(1, ctypes.byref(ctypes.c_uint(self.name)))


def _texture_1d(img, unit: int, linear: bool, wrap: int):
    gl = _gl()
    name = ctypes.c_uint()
    gl.glGenTextures(1, ctypes.byref(name))
    gl.glActiveTexture(_TEXTURE0 + unit)
    gl.glBindTexture(_TEXTURE_1D, name)
    gl.glTexImage1D(_TEXTURE_1D, 0, _RGBA32F, len(img), 0, _RGBA, _FLOAT, img.ctypes.data_as(ctypes.c_void_p))
    f = _LINEAR if linear else _NEAREST
    gl.glTexParameteri(_TEXTURE_1D, _TEXTURE_MIN_FILTER, f)
    gl.glTexParameteri(_TEXTURE_1D, _TEXTURE_MAG_FILTER, f)
    gl.glTexParameteri(_TEXTURE_1D, _TEXTURE_WRAP_S, wrap)
    return _Texture1D(name.value)
