"""Every entry callable by one convention (issue 26 item 1): inputs by semantic or by parameter/field name,
uniforms by name with a pass's compile arguments and initializers as defaults, textures by sampler, texture or
sampler-parameter name in the documented shapes; errors that name the value, its shape and dtype and the names
accepted; and a pass callable as `effect.compile_pass(...)(mesh, uniforms, textures)`."""
import numpy as np
import pytest

import fxtool
from fxtool.run.render import quad_mesh, render

from helpers import REPO

PHONG = REPO / "tests/corpus/nvidia/phong.fx"


def _unit(rng, count):
    v = rng.normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def phong_reference(light, view, normal, lamp, ambient, ks, spec_expon, texel):
    """phong_PS in float64: lit() by its definition (D3D9 docs), the texture a constant colour."""
    ln, vn, nn = (x / np.linalg.norm(x, axis=1, keepdims=True) for x in (light, view, normal))
    hn = (vn + ln) / np.linalg.norm(vn + ln, axis=1, keepdims=True)
    n_dot_l, n_dot_h = (ln * nn).sum(1), (hn * nn).sum(1)
    diffuse = np.maximum(n_dot_l, 0)
    spec = np.where((n_dot_l < 0) | (n_dot_h < 0), 0, np.maximum(n_dot_h, 0) ** spec_expon)
    rgb = (diffuse * spec * ks)[:, None] * lamp + texel[:3] * (diffuse[:, None] * lamp + ambient)
    return np.concatenate([rgb, np.ones((len(rgb), 1))], 1)


@pytest.fixture(scope="module")
def phong():
    return fxtool.load(str(PHONG))


@pytest.fixture(scope="module")
def phong_batch():
    rng = np.random.default_rng(7)
    count = 64
    fields = {"UV": rng.uniform(0, 1, (count, 2)), "LightVec": _unit(rng, count), "WorldNormal": _unit(rng, count),
              "WorldView": _unit(rng, count), "WorldTangent": _unit(rng, count), "WorldBinormal": _unit(rng, count)}
    return fields


def test_the_reported_phong_ps_runs_with_its_sampler_by_any_of_its_names(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    texel = np.array([0.25, 0.5, 0.75, 1.0])
    texture = np.broadcast_to(texel, (4, 4, 4)).astype(np.float32)
    uniforms = {"LampColor": [1.0, 0.9, 0.8], "AmbiColor": [0.1, 0.1, 0.2], "Ks": 0.4, "SpecExpon": 12.0}
    want = phong_reference(phong_batch["LightVec"], phong_batch["WorldView"], phong_batch["WorldNormal"],
                           np.array(uniforms["LampColor"]), np.array(uniforms["AmbiColor"]), 0.4, 12.0, texel)
    outs = [ps(phong_batch, uniforms, {name: texture})["COLOR0"]
            for name in ("ColorSampler", "gColorSampler", "gColorTexture")]
    for got in outs:
        assert got.dtype == np.float32 and got.shape == (64, 4)
        np.testing.assert_allclose(got, want, rtol=2e-5, atol=2e-6)


def test_uniform_parameters_default_to_the_pass_compile_arguments(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    texture = np.ones((2, 2, 4), np.float32)
    by_default = ps(phong_batch, None, {"ColorSampler": texture})["COLOR0"]
    # the pass binds LampColor to gLamp0Color: giving the global or the parameter changes the result alike
    via_global = ps(phong_batch, {"gLamp0Color": [0.5, 0.5, 0.5]}, {"ColorSampler": texture})["COLOR0"]
    via_param = ps(phong_batch, {"LampColor": [0.5, 0.5, 0.5]}, {"ColorSampler": texture})["COLOR0"]
    np.testing.assert_array_equal(via_global, via_param)
    assert not np.allclose(by_default, via_param)


def test_a_sampler_among_the_uniforms_is_an_error_that_says_where_it_goes(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    with pytest.raises(ValueError, match=r"'ColorSampler' is a sampler: pass its texture in textures="):
        ps(phong_batch, {"ColorSampler": np.ones((4, 4, 4))})


def test_a_missing_texture_names_the_shape_dtype_and_names_accepted(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    with pytest.raises(ValueError) as e:
        ps(phong_batch)
    msg = str(e.value)
    assert "missing texture for sampler" in msg and "(H, W, 4)" in msg and "float32" in msg
    for name in ("'ColorSampler'", "'gColorSampler'", "'gColorTexture'"):
        assert name in msg


@pytest.mark.parametrize("shape", [(4, 4, 4, 4), (4,), (0, 4, 4)])
def test_a_mis_shaped_texture_is_an_error_naming_the_expected_shape(phong, phong_batch, shape):
    ps = phong.compile_numpy("phong_PS")
    with pytest.raises(ValueError, match=r"texture 'ColorSampler' .*must have 2D texture: shape \(H, W, 4\)"):
        ps(phong_batch, None, {"ColorSampler": np.ones(shape)})


def test_inputs_by_semantic_and_by_name_give_the_same_outputs(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    tex = {"ColorSampler": np.full((2, 2, 4), 0.5)}
    by_sem = {"TEXCOORD0": phong_batch["UV"], "TEXCOORD1": phong_batch["LightVec"],
              "TEXCOORD2": phong_batch["WorldNormal"], "TEXCOORD3": phong_batch["WorldTangent"],
              "TEXCOORD4": phong_batch["WorldBinormal"], "TEXCOORD5": phong_batch["WorldView"]}
    by_path = {f"IN.{k}": v for k, v in phong_batch.items()}
    a = ps(by_sem, None, tex)["COLOR0"]
    np.testing.assert_array_equal(a, ps(phong_batch, None, tex)["COLOR0"])
    np.testing.assert_array_equal(a, ps(by_path, None, tex)["COLOR0"])
    with pytest.raises(ValueError, match=r"given twice, as 'TEXCOORD1' and as 'LightVec'"):
        ps({**phong_batch, "TEXCOORD1": phong_batch["WorldView"]}, None, tex)


def test_a_missing_input_names_its_shape_dtype_and_keys(phong, phong_batch):
    ps = phong.compile_numpy("phong_PS")
    partial = {k: v for k, v in phong_batch.items() if k != "WorldView"}
    with pytest.raises(ValueError) as e:
        ps(partial, None, {"ColorSampler": np.ones((2, 2, 4))})
    msg = str(e.value)
    assert msg.startswith("missing shader input 'TEXCOORD5'")
    assert "shape (N, 3), float32" in msg and "'IN.WorldView'" in msg and "'WorldView'" in msg
    with pytest.raises(ValueError, match=r"input 'LightVec' must have shape \(N, 3\), not \(64, 3, 1\)"):
        ps({**phong_batch, "LightVec": phong_batch["LightVec"][..., None]}, None, {"ColorSampler": np.ones((2, 2, 4))})


AMBIGUOUS = """
struct v2p { float2 TEXCOORD1 : TEXCOORD0; float3 normal : TEXCOORD1; };
float4 ps(v2p input) : COLOR { return float4(input.TEXCOORD1, input.normal.x, 1); }
"""


def test_a_key_naming_different_inputs_both_ways_is_an_error():
    ps = fxtool.loads(AMBIGUOUS, "ambiguous.fx").compile_numpy("ps")
    uv, normal = np.full((3, 2), 0.25), np.full((3, 3), 0.5)
    with pytest.raises(ValueError, match=r"input key 'TEXCOORD1' is ambiguous: it names the input named "
                                         r"input.TEXCOORD1 \(TEXCOORD0\); the input with semantic TEXCOORD1"):
        ps({"TEXCOORD1": normal, "TEXCOORD0": uv})
    out = ps({"input.TEXCOORD1": uv, "normal": normal})["COLOR0"]  # unambiguous names work
    np.testing.assert_array_equal(out, np.tile([0.25, 0.25, 0.5, 1.0], (3, 1)))


def test_a_uniform_only_a_compile_argument_reads_can_be_given_by_the_parameter_name(phong):
    vs = phong.compile_numpy("std_dp_VS")
    pos = np.array([[1.0, 2.0, 3.0], [0.0, -1.0, 0.5]])
    inputs = {"Position": pos, "UV": np.zeros((2, 4)), "Normal": np.zeros((2, 4)), "Tangent": np.zeros((2, 4)),
              "Binormal": np.zeros((2, 4))}
    eye = np.eye(4)
    wvp = np.diag([2.0, 3.0, 4.0, 1.0])
    base = {"WorldITXf": eye, "WorldXf": eye, "ViewIXf": eye, "LampDirPos": [0, 0, 1, 0]}
    out = vs(inputs, {**base, "WvpXf": wvp})
    np.testing.assert_allclose(out["POSITION0"], np.concatenate([pos, np.ones((2, 1))], 1) @ wvp)
    np.testing.assert_array_equal(out["POSITION0"], vs(inputs, {**base, "gWvpXf": wvp})["POSITION0"])
    with pytest.raises(ValueError, match=r"missing uniform 'WvpXf' .*accepted names: 'WvpXf', 'gWvpXf'"):
        vs(inputs, base)


def test_a_missing_uniform_names_its_type_shape_and_dtype():
    ps = fxtool.loads("float4 ps(uniform float3 tint) : COLOR { return float4(tint, 1); }", "u.fx").compile_numpy("ps")
    with pytest.raises(ValueError, match=r"missing uniform 'tint' \(float3: shape \(3,\), float32"):
        ps({}, n=1)
    with pytest.raises(ValueError, match=r"uniform 'tint' must have shape \(3,\), not \(2,\) \(float32\)"):
        ps({}, {"tint": [1, 2]}, n=1)


TEXTURES = """
samplerCUBE env;
sampler3D volume;
sampler2D image;
float4 cube_ps(float3 dir : TEXCOORD0) : COLOR { return texCUBE(env, dir); }
float4 volume_ps(float3 uvw : TEXCOORD0) : COLOR { return tex3D(volume, uvw); }
float4 image_ps(float2 uv : TEXCOORD0) : COLOR { return tex2D(image, uv); }
"""


@pytest.fixture(scope="module")
def textures_effect():
    return fxtool.loads(TEXTURES, "textures.fx")


def test_a_cube_texture_is_six_faces_in_d3d_order(textures_effect):
    faces = np.eye(6)[:, :4] * 0 + np.arange(1, 7)[:, None] / 10  # face k reads (k+1)/10 everywhere
    cube = np.broadcast_to(faces[:, None, None, :], (6, 4, 4, 4)).astype(np.float32)
    dirs = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], np.float64)
    out = textures_effect.compile_numpy("cube_ps")({"dir": dirs}, None, {"env": cube})["COLOR0"]
    np.testing.assert_allclose(out[:, 0], np.arange(1, 7) / 10, rtol=1e-6)
    with pytest.raises(ValueError, match=r"CUBE texture: shape \(6, S, S, 4\), faces \+X -X \+Y -Y \+Z -Z"):
        textures_effect.compile_numpy("cube_ps")({"dir": dirs}, None, {"env": cube[:5]})


def test_a_volume_is_depth_height_width_and_a_2d_texture_has_row_0_at_v_0(textures_effect):
    volume = np.zeros((4, 2, 2, 4), np.float32)
    volume[..., 0] = np.arange(4)[:, None, None]  # slice d holds d
    uvw = np.array([[0.5, 0.5, (d + 0.5) / 4] for d in range(4)])
    out = textures_effect.compile_numpy("volume_ps")({"uvw": uvw}, None, {"volume": volume})["COLOR0"]
    np.testing.assert_array_equal(out[:, 0], np.arange(4))
    image = np.zeros((4, 3, 4), np.float32)
    image[0] = [1, 0, 0, 1]  # row 0: red
    out = textures_effect.compile_numpy("image_ps")({"uv": [[0.5, 0.1], [0.5, 0.9]]}, None, {"image": image})
    np.testing.assert_array_equal(out["COLOR0"], [[1, 0, 0, 1], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"3D texture: shape \(D, H, W, 4\)"):
        textures_effect.compile_numpy("volume_ps")({"uvw": uvw}, None, {"volume": volume[0]})


def test_compile_pass_draws_as_render_does_and_unpacks_as_both_stages(phong):
    compiled = phong.compile_pass("Main", "p0")
    images = compiled("sphere", size=(24, 24))
    assert set(images) == {"COLOR0"} and images["COLOR0"].shape == (24, 24, 4)
    np.testing.assert_array_equal(images["COLOR0"], render(phong, "Main", "p0", size=(24, 24)))
    vs, ps = compiled
    assert (vs.entry, ps.entry) == ("std_dp_VS", "phong_PS")


def test_compile_pass_takes_vertex_arrays_by_semantic(phong):
    compiled = phong.compile_pass()
    attrs, tris = quad_mesh()
    by_arrays = compiled(attrs, size=(16, 16), indices=tris)["COLOR0"]
    with_quad = compiled("quad", size=(16, 16))["COLOR0"]
    assert (by_arrays[..., 3] > 0).sum() > 50  # drawn (the sphere's camera frames the quad)
    assert with_quad.shape == by_arrays.shape
    with pytest.raises(ValueError, match=r"indices must be \(T, 3\) vertex numbers below 4"):
        compiled(attrs, indices=[[0, 1, 7]])
    with pytest.raises(ValueError, match="mesh must be 'sphere', 'quad' or vertex arrays"):
        compiled("cube")


TWO_TARGETS = """
float4 vs(float4 pos : POSITION) : POSITION { return pos; }
void ps(out float4 color : COLOR0, out float2 glow : COLOR1, out float depth : DEPTH)
{ color = float4(1, 0, 0, 1); glow = float2(0, 0.5); depth = 0.75; }
technique t { pass p { VertexShader = compile vs_2_0 vs(); PixelShader = compile ps_2_0 ps(); } }
"""


def test_compile_pass_returns_every_render_target_and_the_depth_by_semantic():
    images = fxtool.loads(TWO_TARGETS, "mrt.fx").compile_pass()("quad", size=(8, 8))
    assert sorted(images) == ["COLOR0", "COLOR1", "DEPTH0"]
    np.testing.assert_array_equal(images["COLOR0"], np.broadcast_to([1, 0, 0, 1], (8, 8, 4)))
    np.testing.assert_array_equal(images["COLOR1"], np.broadcast_to([0, 0.5, 0, 1], (8, 8, 4)))  # z, w: 0, 1
    np.testing.assert_array_equal(images["DEPTH0"], np.full((8, 8), 0.75, np.float32))
