"""The forms of DX9 HLSL and the effect format that fxc accepts (docs/syntax.md lists each with its test): each a
minimal effect whose typed model (types, registers, states, shader choices) is checked, and the corpus effects that
use them load."""
import json
import pathlib

import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.cli import main
from fxtool.ir import nodes as N
from fxtool.ir.types import ArrayType, NumericType, SamplerType, StructType, TextureType, vector
from fxtool.proc.select import select_shaders

CORPUS = pathlib.Path(__file__).resolve().parents[1] / "corpus"
MONOGAME_DEFINES = {"MGFX": "1", "GLSL": "1", "OPENGL": "1"}
PS = ("float4 ps(float2 uv : TEXCOORD0) : COLOR { return %s; }\n"
      "technique t { pass p { PixelShader = compile ps_3_0 ps(); } }\n")


def load(src):
    return fxtool.loads(src, "t.fx")


def codes(src):
    with pytest.raises(fxtool.FxError) as ei:
        load(src)
    return [d.code for d in ei.value.diagnostics]


def glsl(effect) -> str:
    """The fragment shader of pass t.p at 330 (what was declared made it to GLSL)."""
    return emit_pass(effect, "t", "p", "330").fragment


# ---------------------------------------------------------------------------------------------- registers
@pytest.mark.parametrize("decl, text, registers", [
    ("float4 a : register(c4);", "c4", [(None, "c", 4)]),
    ("float4 a : register(c[4]);", "c4", [(None, "c", 4)]),
    ("#define BASE 3\nfloat4 a : register(c[BASE + 2]);", "c5", [(None, "c", 5)]),
    ("static const int K = 2;\nfloat4 a : register(c[K * 3]);", "c6", [(None, "c", 6)]),
    ("float4 a : register(vs_3_0, c4);", "vs_3_0,c4", [("vs_3_0", "c", 4)]),
    ("float4 a : register(vs, c4) : register(ps, c[7]);", "vs,c4 ps,c7", [("vs", "c", 4), ("ps", "c", 7)]),
    ("bool a : register(b2);", "b2", [(None, "b", 2)]),
    ("int a : register(i1);", "i1", [(None, "i", 1)]),
    ("sampler2D a : register(ps_3_0, s3);", "ps_3_0,s3", [("ps_3_0", "s", 3)]),
    ("sampler2D a : register(S1);", "S1", [(None, "s", 1)]),
])
def test_register_forms(decl, text, registers):
    e = load(decl + "\n" + PS % "1")
    a = e.global_("a")
    assert a.register == text
    assert [(r.stage, r.cls, r.number) for r in a.registers] == registers
    letter = registers[-1][1]
    assert a.register_number(letter) == registers[-1][2]


def test_register_in_the_reflection(tmp_path, capsys):
    src = tmp_path / "r.fx"
    src.write_text("#define BASE 8\nfloat4 tint : register(c[BASE + 2]);\nsampler2D s : register(ps_3_0, s2);\n"
                   + PS % "tex2D(s, uv) * tint")
    assert main(["reflect", "--output-format", "json", str(src)]) == 0
    out = json.loads(capsys.readouterr().out)
    regs = {u["name"]: u["register"] for u in out["uniforms"] + out["samplers"]}
    assert regs == {"tint": "c10", "s": "ps_3_0,s2"}


@pytest.mark.parametrize("decl, code", [
    ("float4 a : register(x3);", "E0215"),  # not a class of SM 2/3
    ("float4 a : register(t0);", "E0215"),  # D3D10 texture register
    ("float4 a : register(gs_4_0, c1);", "E0215"),  # not a stage of an SM 2/3 effect
    ("float4 a : register(c[-1]);", "E0212"),
    ("float k = 2;\nfloat4 a : register(c[k]);", "E0212"),  # a uniform is not a constant
    ("float4 a : packoffset(c0);", "E0215"),
    ("cbuffer cb { float4 a : packoffset(c1.y); };", "E0215"),
])
def test_register_errors(decl, code):
    assert code in codes(decl + "\n" + PS % "1")


# ---------------------------------------------------------------------------------------------- textures, samplers
def test_texture_and_sampler_named_like_keywords():
    """`texture Texture;`: the type word after a type is the declared name, and a name from there on."""
    e = load("texture Texture; float4 Color; sampler2D s = sampler_state { Texture = <Texture>; };\n"
             + PS % "tex2D(s, uv) * Color")
    assert isinstance(e.global_("Texture").type, TextureType)
    assert e.global_("s").texture is e.global_("Texture")
    assert e.global_("Color").type == vector("float", 4)


def test_sampler_named_texture_used_in_calls():
    """MonoGame's DX9 `DECLARE_TEXTURE(Texture, 0)`: `sampler2D Texture : register(s0);`, then tex2D(Texture, uv)."""
    e = load("sampler2D Texture : register(s0);\n" + PS % "tex2D(Texture, uv)")
    s = e.global_("Texture")
    assert s.type == SamplerType("sampler2D") and s.register == "s0"
    assert "texture(Texture" in glsl(e)


def test_texture_and_sampler_type_names():
    """The DX9 keywords in any case and the D3D10 texture names (`Texture2D`) are textures and samplers for SM 2/3."""
    e = load("Texture2D t2; TextureCube tc; texture1D t1; TEXTURE3D t3;\n"
             "SAMPLER2D s = sampler_state { Texture = <t2>; }; samplerCUBE c { Texture = (tc); };\n"
             "float4 ps(float3 uv : TEXCOORD0) : COLOR { return tex2D(s, uv.xy) + texCUBE(c, uv); }\n"
             "technique t { pass p { PixelShader = compile ps_3_0 ps(); } }")
    assert [e.global_(n).type.kind for n in ("t2", "tc", "t1", "t3")] == ["Texture2D", "TextureCube", "texture1D",
                                                                           "texture3D"]
    assert e.global_("s").type == SamplerType("sampler2D") and e.global_("s").texture is e.global_("t2")
    assert e.global_("c").texture is e.global_("tc")


def test_state_value_keyword_stays_a_keyword_beside_a_variable_of_that_name():
    e = load("texture Texture;\ntechnique t { pass p { Texture[0] = <Texture>; ColorArg1[0] = Texture; } }")
    states = {s.name: s for s in e.techniques[0].passes[0].states}
    assert states["Texture"].value is e.global_("Texture")
    assert states["ColorArg1"].value == "Texture" and states["ColorArg1"].index == 0


def test_sampler_state_block_without_sampler_state_keyword():
    e = load("texture t; sampler2D s { Texture = <t>; MinFilter = Linear; };\n" + PS % "tex2D(s, uv)")
    s = e.global_("s")
    assert s.texture is e.global_("t")
    assert [(st.name, st.value) for st in s.states][1] == ("MinFilter", "Linear")


def test_state_block_on_a_non_sampler_is_an_error():
    assert codes("float4 c { MinFilter = Linear; };\n" + PS % "c") == ["E0204"]


def test_sampler_state_object_in_an_sm3_effect():
    """`SamplerState s;` and `SamplerState s = sampler_state { ... };` are samplers for SM 2/3."""
    e = load("texture t; SamplerState s = sampler_state { Texture = <t>; }; SamplerState plain;\n"
             + PS % "tex2D(s, uv) + tex2D(plain, uv)")
    assert e.global_("s").type == SamplerType("sampler") and e.global_("s").texture is e.global_("t")
    assert e.global_("plain").type == SamplerType("sampler")
    assert "uniform sampler2D s;" in glsl(e)


def test_d3d10_state_objects_are_skipped_with_a_warning():
    e = load("RasterizerState rs { CullMode = NONE; };\nBlendState bs { BlendEnable[0] = FALSE; };\n"
             "DepthStencilState ds { DepthEnable = FALSE; DepthWriteMask = ZERO; };\n" + PS % "1")
    assert [w.code for w in e.warnings] == ["W0005"] * 3
    assert "RasterizerState 'rs' skipped" in e.warnings[0].message
    assert e.global_("rs") is None and e.global_("bs") is None
    # their use in a DX9 technique is D3D10 pass syntax
    assert codes("RasterizerState rs { CullMode = NONE; };\n"
                 "technique t { pass p { SetRasterizerState(rs); } }") == ["E0214"]


# ---------------------------------------------------------------------------------------------- state assignments
def test_state_assignments_with_index_references_and_expressions():
    e = load("texture tex; float ref = 0.5;\ntechnique t { pass p { Texture[0] = <tex>; Texture[1] = (tex);"
             " ColorOp[0] = Modulate; ZEnable = true; AlphaRef = 0x40 + 1; FogDensity = (ref); } }")
    states = [(s.name, s.index, s.value) for s in e.techniques[0].passes[0].states]
    tex, ref = e.global_("tex"), e.global_("ref")
    assert states == [("Texture", 0, tex), ("Texture", 1, tex), ("ColorOp", 0, "Modulate"), ("ZEnable", None, True),
                      ("AlphaRef", None, 65), ("FogDensity", None, ref)]


def test_line_splices_between_tokens():
    """NVIDIA's NebulaLight.fx ends a pass-block line with `\\`: a splice joins the lines, in a pass or anywhere."""
    e = load("float4 ps() : COLOR { return \\\n 1; }\n"
             "technique t { pass p { ZEnable = true; \\\n CullMode = None; \\\r\n"
             " PixelShader = compile ps_3_0 ps(); } }\n")
    p = e.techniques[0].passes[0]
    assert [s.name for s in p.states] == ["ZEnable", "CullMode", "PixelShader"]
    assert p.states[1].span.line == 4  # positions stay those of the text as written
    assert "E0002" in codes("float x = 1; \\ float y;\n" + PS % "1")  # a backslash elsewhere is still an error


# ---------------------------------------------------------------------------------------------- declarations
def test_storage_classes_and_modifiers_in_any_order():
    e = load("static const float k1 = 2; const static float k2 = 3; uniform extern float u1; extern uniform float u2;"
             " shared volatile float u3; column_major uniform float4x4 m1; uniform row_major float4x4 m2;\n"
             "inline float twice(float x) { return 2 * x; }\n" + PS % "twice(k1 + k2 + u1 + u2 + u3) + m1[0] + m2[0]")
    storage = {v.name: v.storage for v in e.globals}
    assert storage["k1"] == storage["k2"] == {"static", "const"}
    assert storage["u1"] == storage["u2"] == {"uniform", "extern"}
    assert storage["u3"] == {"shared", "volatile"}
    assert storage["m1"] == {"column_major", "uniform"} and storage["m2"] == {"row_major", "uniform"}
    assert e.function("twice").storage == {"inline"}
    # locals
    e = load("float4 ps() : COLOR { const static float k = 2; static const float k2 = 3; const row_major float2x2 m"
             " = 1; return k + k2 + m[0][0]; }\ntechnique t { pass p { PixelShader = compile ps_3_0 ps(); } }")
    assert [v.storage for v in e.function("ps").locals] == [{"static", "const"}] * 2 + [{"const", "row_major"}]
    # parameters: direction and the other modifiers in any order
    e = load("float4 ps(in const float2 uv : TEXCOORD0, uniform row_major float4x4 m, const in uniform float k)"
             " : COLOR { return m[0] * uv.x * k; }\n"
             "technique t { pass p { PixelShader = compile ps_3_0 ps(float4x4(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,"
             " 0, 0, 0, 1), 2); } }")
    uv, m, k = e.function("ps").params
    assert uv.direction == "in" and uv.storage == {"const"}
    assert m.storage == {"uniform"} and m.type == NumericType("float", 4, 4)
    assert k.storage == {"uniform", "const"}


def test_arrays_of_arrays_unsized_and_constant_sizes():
    e = load("float4 grid[2][3];\nstatic const float w[] = { 1, 2, 3 };\nstatic const int N = 2 * 3;\n"
             "float4 a[N + 1];\nstatic const int R = (int)floor(sqrt(17.0)); float4 b[R];\n"
             "static const float M = max(2.0, pow(2.0, 3.0)); float c[M - 5][R / 2];\n"
             + PS % "grid[1][2] + w[2] + a[6] + b[3] + c[2][1]")
    float4 = vector("float", 4)
    assert e.global_("grid").type == ArrayType(ArrayType(float4, 3), 2)
    assert e.global_("w").type == ArrayType(NumericType("float"), 3)
    assert e.global_("a").type == ArrayType(float4, 7)
    assert e.global_("b").type == ArrayType(float4, 4)
    assert e.global_("c").type == ArrayType(ArrayType(NumericType("float"), 2), 3)


def test_array_size_that_is_not_constant():
    assert set(codes("float n = 3; float4 a[n];\n" + PS % "1")) == {"E0212"}
    assert set(codes("static const float q = sqrt(-1.0); float4 a[q];\n" + PS % "1")) == {"E0212"}


def test_structs_declared_inside_declarations():
    e = load("uniform struct Light { float4 color; } light;\nstatic struct { float2 p; } point = { 1, 2 };\n"
             "typedef struct { float3 n; } Normal;\nNormal nrm;\n"
             "float4 f() { struct { float v; } local = { 4 }; return local.v; }\n"
             + PS % "light.color + point.p.x + nrm.n.x + f()")
    light, point, nrm = e.global_("light"), e.global_("point"), e.global_("nrm")
    assert isinstance(light.type, StructType) and light.type.name == "Light" and light.storage == {"uniform"}
    assert isinstance(point.type, StructType) and [f.name for f in point.type.fields] == ["p"]
    assert point.storage == {"static"}
    assert isinstance(nrm.type, StructType) and [f.name for f in nrm.type.fields] == ["n"]
    assert len({s.name for s in e.structs}) == 4
    assert f"struct {point.type.name} {{" in glsl(e)


# ---------------------------------------------------------------------------------------------- shaders
SHADER_ARRAY = ("int ShaderIndex = 0; int VSIndices[3] = { 2, 0, 1 };\n"
                "float4 vs(uniform int k) : POSITION { return k; }\n"
                "VertexShader VSArray[3] = { compile vs_2_0 vs(0), compile vs_2_0 vs(1), compile vs_2_0 vs(2) };\n"
                "technique t { pass p { VertexShader = (VSArray[VSIndices[ShaderIndex]]); } }")


def test_shader_array_indexed_by_an_element_of_a_uniform_array():
    e = load(SHADER_ARRAY)
    p = e.techniques[0].passes[0]
    choice = p.choices["vertex"]
    assert isinstance(choice, N.ShaderChoice) and choice.value == 2 and choice.chosen_by == "initial value"
    assert p.vertex_shader is choice.choices[2]
    select_shaders(e, {"ShaderIndex": 1})  # VSIndices[1] = 0
    assert p.vertex_shader is choice.choices[0] and choice.chosen_by == "set"


def test_shader_variables_uniform_indices_and_asm():
    e = load("int bones = 1;\nfloat4 vs(uniform int k, float4 p : POSITION) : POSITION { return p * k; }\n"
             "float4 ps() : COLOR { return 1; }\nPixelShader shade = compile ps_2_0 ps();\n"
             "VertexShader skin[2] = { compile vs_2_0 vs(1), compile vs_2_0 vs(2) };\n"
             "technique t { pass p { VertexShader = (skin[bones]); PixelShader = (shade); }\n"
             " pass q { vertexshader = compile vs_3_0 vs(3); pixelshader = shade; }\n"
             " pass r { VertexShader = asm { vs.1.1 mov oPos, v0 }; PixelShader = NULL; } }")
    p, q, r = e.techniques[0].passes
    assert p.choices["vertex"].value == 1 and p.choices["vertex"].chosen_by == "initial value"
    assert p.vertex_shader is e.global_("skin").shaders[1] and p.pixel_shader is e.global_("shade").shaders[0]
    assert q.vertex_shader.profile == "vs_3_0" and q.pixel_shader is p.pixel_shader
    assert isinstance(r.asm["vertex"], N.AsmShader) and r.pixel_shader is None


# ---------------------------------------------------------------------------------------------- corpora
def _monogame_effects():
    return sorted((CORPUS / "monogame").rglob("*.fx"))


def test_every_monogame_effect_loads_for_opengl():
    """All 23 (16 before: `DECLARE_TEXTURE(Texture, 0)` was E0001)."""
    files = _monogame_effects()
    assert len(files) == 23
    for f in files:
        defines = dict(MONOGAME_DEFINES, **({"MACRO_DEFINE_TEST": "3"} if f.name == "DefinesTest.fx" else {}))
        fxtool.load(str(f), defines=defines)
    sprite = fxtool.load(str(CORPUS / "monogame/MonoGame.Framework/Platform/Graphics/Effect/Resources/"
                             "SpriteEffect.fx"), defines=MONOGAME_DEFINES)
    assert sprite.global_("Texture").type == SamplerType("sampler2D") and sprite.global_("Texture").register == "s0"


def test_nvidia_post_glow_skips_its_d3d10_state_objects():
    e = fxtool.load(str(CORPUS / "nvidia" / "post_glow.fx"))
    skipped = [w.message for w in e.warnings if w.code == "W0005"]
    assert any("RasterizerState 'DisableCulling' skipped" in m for m in skipped)
    assert any("technique10" in m for m in skipped)
    assert e.techniques
