"""tex2Dlod / texCUBElod / tex2Dgrad in a vertex shader on GLSL 110 and 120: the emitted extension line
(GL_ARB_shader_texture_lod, `enable` for *Lod, which 1.10/1.20 list for vertex shaders, `require` for *GradARB)
is what glslangValidator needs, and Mesa draws the texels a hand-built texture holds at the coordinates read;
the NumPy backend draws the same."""
import shutil
import subprocess

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad

GLSLANG = shutil.which("glslangValidator")
LOD_FX = """
sampler2D s = sampler_state { MinFilter = Point; MagFilter = Point; MipFilter = None; };
samplerCUBE c = sampler_state { MinFilter = Point; MagFilter = Point; MipFilter = None; };
float2 at;
float4 vs_lod(float4 p : POSITION, out float4 col : COLOR0) : POSITION
{
    col = float4(tex2Dlod(s, float4(at, 0, 0)).rg, texCUBElod(c, float4(1, 0, 0, 0)).ba);
    return p;
}
float4 vs_grad(float4 p : POSITION, out float4 col : COLOR0) : POSITION
{
    col = tex2Dgrad(s, at, float2(0, 0), float2(0, 0)) * 0.5 + tex2Dlod(s, float4(at.yx, 0, 0)) * 0.5;
    return p;
}
float4 ps_main(float4 col : COLOR0) : COLOR { return col; }
technique lod { pass p0 { VertexShader = compile vs_3_0 vs_lod(); PixelShader = compile ps_3_0 ps_main(); } }
technique grad { pass p0 { VertexShader = compile vs_3_0 vs_grad(); PixelShader = compile ps_3_0 ps_main(); } }
"""
# 2x2 texture, row 0 at v = 0: texel (row r, column c) is at uv ((c + 0.5) / 2, (r + 0.5) / 2)
TEX = np.array([[[0.1, 0.2, 0.3, 1.0], [0.4, 0.5, 0.6, 1.0]],
                [[0.7, 0.8, 0.9, 1.0], [0.25, 0.5, 0.75, 1.0]]])
CUBE = np.stack([np.full((2, 2, 4), [0.0, 0.0, f / 8, 1 - f / 8]) for f in range(6)])  # face f, D3D order
AT = (0.75, 0.25)  # row 0, column 1; AT.yx: row 1, column 0
LOD_EXPECTED = [0.4, 0.5, 0.0, 1.0]  # texel (0, 1).rg, face +X (0).ba
GRAD_EXPECTED = (TEX[0, 1] + TEX[1, 0]) / 2
EXPECTED = {"lod": LOD_EXPECTED, "grad": GRAD_EXPECTED}
EXTENSION = {"lod": "#extension GL_ARB_shader_texture_lod : enable",
             "grad": "#extension GL_ARB_shader_texture_lod : require"}


@pytest.fixture(scope="module")
def effect():
    return fxtool.loads(LOD_FX, "vertex_lod.fx")


def _glslang(tmp_path, text):
    f = tmp_path / "s.vert"
    f.write_text(text)
    r = subprocess.run([GLSLANG, str(f)], capture_output=True, text=True)
    return r.returncode, r.stdout


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
@pytest.mark.parametrize("target", ["110", "120"])
@pytest.mark.parametrize("technique", ["lod", "grad"])
def test_extension_line_is_what_glslang_needs(effect, tmp_path, target, technique):
    vert = emit_pass(effect, technique, "p0", target).vertex
    lines = vert.splitlines()
    assert lines[0] == f"#version {target}" and lines[1] == EXTENSION[technique]
    assert sum("GL_ARB_shader_texture_lod" in ln for ln in lines) == 1  # grad's require replaces lod's enable
    assert _glslang(tmp_path, vert)[0] == 0
    rc, out = _glslang(tmp_path, "\n".join(ln for ln in lines if not ln.startswith("#extension")))
    assert rc != 0 and "GL_ARB_shader_texture_lod" in out  # without it glslang rejects the shader


@pytest.mark.parametrize("target", ["110", "120"])
@pytest.mark.parametrize("technique", ["lod", "grad"])
def test_mesa_draws_the_texels_read(effect, gl_ctx, target, technique):
    program = emit_pass(effect, technique, "p0", target)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"at": AT}, {"s": TEX, "c": CUBE}, size=(4, 4))[0]
    np.testing.assert_allclose(out, np.broadcast_to(EXPECTED[technique], out.shape), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("technique", ["lod", "grad"])
def test_numpy_backend_draws_the_same(effect, technique):
    from fxtool.run.render import render
    img = render(effect, technique, "p0", size=(4, 4), mesh="quad", sets={"at": AT}, textures={"s": TEX, "c": CUBE})
    np.testing.assert_allclose(img[1:3, 1:3], np.broadcast_to(EXPECTED[technique], (2, 2, 4)), rtol=1e-6, atol=1e-6)


def test_es_vertex_shader_lod_needs_no_extension_and_grad_is_diagnosed(effect):
    from fxtool.diagnostics import FxError
    vert = emit_pass(effect, "lod", "p0", "100es").vertex
    assert "#extension" not in vert and "texture2DLod(" in vert and "textureCubeLod(" in vert
    with pytest.raises(FxError) as err:
        emit_pass(effect, "grad", "p0", "100es")
    d = err.value.diagnostics[0]
    assert d.code == "G0102" and d.span.line == 12 and "vertex shader" in d.message
