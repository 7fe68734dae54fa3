"""NumPy backend: textures as values (struct fields, arguments, copies) and float4 intrinsics given scalars.

Shapes from vkd3d's conformance suite (cast-componentwise-*, distance, sampler arrays); values worked out by hand."""
from __future__ import annotations

import numpy as np

import fxtool


def run(src: str, uniforms=None, textures=None, n=1, inputs=None):
    """The float4 the pixel shader `main` returns, one row per lane."""
    shader = fxtool.loads(src).compile_numpy("main", dtype="float64")
    out = shader(inputs or {}, uniforms or {}, textures or {}, n=n)
    return np.asarray(out["COLOR0"]).reshape(n, 4).tolist()


STRUCTS = """Texture2D tex;
struct apple { int2 aa; Texture2D bb; float cc; };
struct banana { float aa[2]; Texture2D bb; int cc; };
struct cherry { int aa[2]; Texture2D bb; float cc; };
"""


def test_a_struct_with_a_texture_field_is_initialized_and_cast_field_by_field():
    src = STRUCTS + """float4 main() : COLOR {
        struct apple a = {1, 2, tex, 7.2};
        struct banana b;
        b = (struct banana) a;
        return float4(b.aa[0], b.aa[1], b.cc, 0);
    }"""
    assert run(src) == [[1, 2, 7, 0]]  # 7.2 -> int truncates; the texture leaf takes one element of the list


def test_a_struct_with_a_texture_converts_implicitly_to_a_componentwise_equal_one_as_an_argument():
    src = STRUCTS + """float4 fun(struct cherry c) { return float4(c.aa[1], c.cc, 0, 0); }
    float4 main() : COLOR {
        struct apple a = {1, 2, tex, 5};
        return fun(a);
    }"""
    assert run(src) == [[2, 5, 0, 0]]


def test_a_texture_passes_through_a_parameter_and_a_struct_with_one_is_copied_and_chosen_per_lane():
    src = STRUCTS + """sampler2D s = sampler_state { Texture = <tex>; };
    float pick(Texture2D t, float x) { return x * 2; }
    float4 main(float2 uv : TEXCOORD0) : COLOR {
        struct apple a = {1, 2, tex, 3};
        struct apple b = a;           // a copy: the texture is shared, the numbers are the copy's
        b.cc = 4;
        struct apple c = a;
        if (uv.x > 0.5)               // a varying branch: the struct is selected per lane
            c = b;
        return float4(a.cc, c.cc, pick(c.bb, uv.x), tex2D(s, uv).r);
    }"""
    texture = np.full((2, 2, 4), 0.25)
    uv = np.array([[0.25, 0.5], [0.75, 0.5]])
    got = run(src, textures={"s": texture}, n=2, inputs={"TEXCOORD0": uv})
    assert got == [[3, 3, 0.5, 0.25], [3, 4, 1.5, 0.25]]


def test_dst_and_d3dcolor_to_ubyte4_of_scalars_take_the_splat_as_their_float4():
    src = """float k;
    float4 main() : COLOR { return dst(76.0, 4.0) + dst(k, 2.0); }"""
    # dst(a, b) = (1, a.y * b.y, a.z, b.w): (1, 304, 76, 4) + (1, 1, 0.5, 2)
    assert run(src, {"k": 0.5}) == [[2, 305, 76.5, 6]]
    src = """float k;
    float4 main() : COLOR { return D3DCOLORtoUBYTE4(k); }"""
    assert run(src, {"k": 0.5}) == [[127, 127, 127, 127]]  # trunc(0.5 * 255.001953)
