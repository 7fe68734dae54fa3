"""NumPy backend: texture filtering and addressing, cube faces, derivatives in pixel quads, against hand-written
references."""
import numpy as np
import pytest

import fxtool
from fxtool.back.numpy import compile_entry


TEX_FX = r"""
texture tex0;
sampler2D s_point = sampler_state { Texture = <tex0>; MinFilter = Point; MagFilter = Point;
                                    AddressU = Wrap; AddressV = Wrap; };
sampler2D s_linear = sampler_state { Texture = <tex0>; MinFilter = Linear; MagFilter = Linear;
                                     AddressU = Clamp; AddressV = Clamp; };
sampler2D s_mirror = sampler_state { Texture = <tex0>; MagFilter = Point; AddressU = Mirror; AddressV = Mirror; };
sampler2D s_border = sampler_state { Texture = <tex0>; MagFilter = Point; AddressU = Border; AddressV = Border;
                                     BorderColor = 0xFF0000FF; };
struct vs_out { float4 a : TEXCOORD0; float4 b : TEXCOORD1; float4 c : TEXCOORD2; float4 d : TEXCOORD3;
                float4 p : POSITION; };
vs_out vs_main(float2 uv : TEXCOORD0)
{
   vs_out o;
   o.a = tex2D(s_point, uv);
   o.b = tex2Dlod(s_linear, float4(uv, 0, 0));
   o.c = tex2D(s_mirror, uv);
   o.d = tex2D(s_border, uv);
   o.p = 0;
   return o;
}
"""


def test_texture_filtering_and_addressing():
    sh = compile_entry(fxtool.loads(TEX_FX), "vs_main", stage="vertex")
    # 2 x 2 texture, row 0 = v 0: texel (row, col) has red = 10 * row + col
    tex = np.zeros((2, 2, 4))
    for r in range(2):
        for c in range(2):
            tex[r, c] = [10 * r + c, 0, 0, 1]
    uv = np.array([[0.25, 0.25], [0.75, 0.25], [0.25, 0.75], [1.25, 0.75], [0.5, 0.5], [-0.25, 0.25], [0.0, 0.0],
                   [1.6, 0.25]])
    out = sh({"TEXCOORD0": uv}, textures={"tex0": tex})

    def red(k):
        return out[k][:, 0].round(5).tolist()

    assert red("TEXCOORD0") == [0, 1, 10, 10, 11, 1, 0, 1]  # point + wrap: 1.25 -> 0.25, -0.25 -> 0.75
    # linear + clamp: at the centre (0.5, 0.5) the four texels average; at texel centres they are exact
    assert red("TEXCOORD1") == [0, 1, 10, 11, 5.5, 0, 0, 1]
    assert red("TEXCOORD2") == [0, 1, 10, 11, 11, 0, 0, 0]  # mirror: 1.25 -> 0.75, -0.25 -> 0.25, 1.6 -> 0.4
    # border: outside [0, 1) is the border colour 0xFF0000FF (blue, alpha 1)
    assert out["TEXCOORD3"][3].tolist() == [0.0, 0.0, 1.0, 1.0]
    assert out["TEXCOORD3"][0].tolist() == [0.0, 0.0, 0.0, 1.0]
    # textures may also be keyed by sampler name
    out2 = sh({"TEXCOORD0": uv}, textures={"s_point": tex * 2, "tex0": tex})
    assert out2["TEXCOORD0"][:, 0].tolist()[:4] == [0, 2, 20, 20]


def test_cube_texture_faces_in_d3d_order():
    fx = r"""
    textureCUBE env; samplerCUBE s = sampler_state { Texture = <env>; MagFilter = Point; };
    float4 ps_main(float3 dir : TEXCOORD0) : COLOR { return texCUBE(s, dir); }
    """
    sh = compile_entry(fxtool.loads(fx), "ps_main")
    cube = np.zeros((6, 4, 4, 4))
    for f in range(6):
        cube[f, ..., 0] = f
    dirs = np.array([[1, 0.1, 0.2], [-1, 0.1, 0.2], [0.1, 1, 0.2], [0.1, -1, 0.2], [0.1, 0.2, 1], [0.1, 0.2, -1]])
    assert sh({"TEXCOORD0": dirs}, textures={"env": cube})["COLOR0"][:, 0].tolist() == [0, 1, 2, 3, 4, 5]



DERIV = """float4 ps(float2 uv : TEXCOORD0, uniform float k) : COLOR {
    return float4(ddx(uv.x * uv.x), ddy(uv.y), ddx_fine(uv.x * uv.y), fwidth(uv.x + k) + ddx(k));
}"""


def test_derivatives_inside_pixel_quads():
    ps = fxtool.loads(DERIV, "deriv.fx").compile_numpy("ps", args=(2.0,))
    # one quad: lanes (x, y), (x+1, y), (x, y+1), (x+1, y+1)
    uv = np.array([[0.5, 1.0], [1.0, 1.0], [0.5, 3.0], [1.0, 3.0]])
    got = ps({"TEXCOORD0": uv}, quads=True)["COLOR0"]
    # coarse ddx of u^2 from the top row: 1 - 0.25; ddy of v from the left column: 3 - 1;
    # fine ddx of u*v per row: (1 - 0.5) * 1 on top, (3 - 1.5) below; fwidth(u + k) = |0.5| + |0|; ddx(k) = 0
    np.testing.assert_allclose(got, [[0.75, 2, 0.5, 0.5], [0.75, 2, 0.5, 0.5], [0.75, 2, 1.5, 0.5],
                                     [0.75, 2, 1.5, 0.5]])
    assert not ps({"TEXCOORD0": uv})["COLOR0"][:, :3].any()  # no pixel layout: no neighbours, 0
    with pytest.raises(ValueError):
        ps({"TEXCOORD0": uv[:3]}, quads=True)


def test_render_runs_pixel_quads_with_helper_lanes():
    """The renderer runs whole 2x2 quads: on a full-screen quad d(uv)/dpixel is exactly 1 / size."""
    from fxtool.run.render import render
    src = """float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4 vs(float4 pos : POSITION, inout float2 uv : TEXCOORD0) : POSITION { return pos; }
float4 ps(float2 uv : TEXCOORD0) : COLOR { return float4(ddx(uv.x) * 8, ddy(uv.y) * 6, 0, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps(); } }"""
    img = render(fxtool.loads(src, "q.fx"), size=(8, 6), mesh="quad")
    np.testing.assert_allclose(img[..., 0], 1.0, rtol=1e-6)
    np.testing.assert_allclose(img[..., 1], 1.0, rtol=1e-6)  # D3D: v and window y both grow downward
