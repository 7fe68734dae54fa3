"""NumPy backend: textures as values (struct fields, arguments, copies) and float4 intrinsics given scalars.

Shapes from vkd3d's conformance suite (cast-componentwise-*, distance, sampler arrays); values worked out by hand."""
from __future__ import annotations

import numpy as np

import fxtool
from fxtool.proc.reflect import d3d9_sampler_registers, effect_to_dict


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


# ---------------------------------------------------------------- sampler arrays, as fxc allocates them
def one_texel(value):
    """A 1x1 texture of (value, value, value, 1), as the suite's `[srv N]` of one texel."""
    return np.array([[[value, value, value, 1.0]]])


def test_sampler_array_registers_by_decreasing_used_size_and_each_element_its_own_texture():
    # vkd3d's sampler.shader_test, SM 1-3: samC (3 used) s0-s2, samA s3, samB (only [0] used) s4
    src = """sampler samA; sampler samB[2]; sampler samC[3];
    float4 main() : COLOR {
        return 100 * tex2D(samC[2], float2(0, 0)) + 10 * tex2D(samB[0], float2(0, 0)) + tex2D(samA, float2(0, 0));
    }"""
    effect = fxtool.loads(src)
    regs = d3d9_sampler_registers(effect, effect.function("main"))
    assert regs == {"samC[0]": 0, "samC[1]": 1, "samC[2]": 2, "samA": 3, "samB[0]": 4}
    textures = {name: one_texel(k) for name, k in regs.items()}  # texture k at register sk: its number
    got = run(src, textures=textures)[0]
    assert got == [243, 243, 243, 111]
    d = effect_to_dict(effect)
    listed = {r["name"]: r["d3d9_registers"] for r in d["uniforms"] + d["samplers"]}
    assert listed["samC"] == [{"entry": "main", "register": "s0", "count": 3}]  # reflection: first register, count
    assert listed["samB"] == [{"entry": "main", "register": "s4", "count": 1}]
    assert run(src, textures={"samC[2]": one_texel(1), "samB[0]": one_texel(2), "samA": one_texel(3)})[0][0] == 123


def test_an_element_of_a_sampler_array_pairs_with_a_texture_and_a_texture_array_pairs_element_by_element():
    # vkd3d's combined-samplers.shader_test, SM 1-3: (samB, texB) pairs are an array (s0-s1), samA s2-s3,
    # the (samA[0], texA) pair s4, samB s5
    src = """Texture2D texA; sampler samA[2]; Texture2D texB[2]; sampler samB;
    float4 main() : COLOR {
        return 1000 * texA.Sample(samA[0], float2(0, 0)) + 100 * tex2D(samA[1], float2(0, 0))
             + 10 * tex2D(samB, float2(0, 0)) + texB[1].Sample(samB, float2(0, 0));
    }"""
    effect = fxtool.loads(src)
    regs = d3d9_sampler_registers(effect, effect.function("main"))
    assert sorted(regs.values()) == [0, 1, 2, 3, 4, 5]
    assert regs["samA[0]"] == 2 and regs["samA[1]"] == 3 and regs["samB"] == 5
    pair_b = next(n for n in regs if n.endswith("_texB[1]"))
    pair_a = next(n for n in regs if n.endswith("_texA"))
    assert (regs[pair_b], regs[pair_a]) == (1, 4)
    textures = {name: one_texel(k) for name, k in regs.items()}
    assert run(src, textures=textures)[0] == [4351, 4351, 4351, 1111]
    # the pair's texture is found by the texture's name too: texB[1] and texA
    by_texture = {"texA": one_texel(1), "samA[1]": one_texel(2), "samB": one_texel(3), "texB[1]": one_texel(4)}
    assert run(src, textures=by_texture)[0][0] == 1234


def test_a_sampler_array_with_elements_of_two_dimensions_reads_each_as_its_lookup_does():
    src = """sampler sam[2];
    float4 main() : COLOR { return 10 * tex2D(sam[0], float2(0, 0)) + tex1D(sam[1], 0); }"""
    texture_1d = np.array([[1.0, 1.0, 1.0, 1.0]])  # a 1D texture: (W, 4)
    assert run(src, textures={"sam[0]": one_texel(0.5), "sam[1]": texture_1d})[0] == [6, 6, 6, 11]
