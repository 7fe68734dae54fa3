"""Front end: every construct of the DX9 effect subset parses and lowers to the typed model (positive cases),
and malformed or ill-typed code is rejected with the right diagnostic (negative cases)."""
import pytest

import fxtool
from fxtool.ir import nodes as N
from fxtool.ir.types import ArrayType, NumericType, SamplerType, StructType

PS = "technique t { pass p { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps(); } }\n"
VS_PS = """
struct vs_out { float4 pos_clip : POSITION; float2 uv : TEXCOORD0; };
vs_out vs(float4 pos_object : POSITION) { vs_out output; output.pos_clip = pos_object; output.uv = 0; return output; }
"""


def load(src, **kw):
    return fxtool.loads(src, "t.fx", **kw)


def body_of(src, fn="f"):
    """Lower `src` holding function `f` and return its body statements."""
    e = load(src)
    return e.function(fn).body.stmts


def errors(src, **kw):
    with pytest.raises(fxtool.FxError) as ei:
        load(src, **kw)
    return [(d.code, d.line, d.column, d.message) for d in ei.value.diagnostics]


# ---------------------------------------------------------------------------------------------- globals
def test_global_storage_semantics_register_annotations_initializers():
    e = load("""
uniform extern float4x4 object_to_clip : WORLDVIEWPROJECTION : register(c0);
static const float pi = 3.14159;
shared float time_s : TIME < string UIName = "Time"; float UIMin = -1; float UIMax = 1.5e1; int UIStep = 0x10;
                              bool Visible = true; float3 Def = {1, 2, 3}; string W = "a" "b"; >;
volatile float v = 2;
row_major float4x3 bones[26] : BONES;
column_major float3x4 cm;
float3 light_dir_world = normalize(float3(1, 1, 0));
float4x4 object_to_world : WORLD;
float3x3 object_to_world3x3 = (float3x3)object_to_world;
technique t { pass { } }  // an effect: a plain shader's uniform default may not read a variable (fx_2_0: unknown)
""")
    g = {v.name: v for v in e.globals}
    assert g["object_to_clip"].semantic == N.Semantic("WORLDVIEWPROJECTION", 0, "WORLDVIEWPROJECTION")
    assert g["object_to_clip"].register == "c0"
    assert g["object_to_clip"].is_uniform and {"uniform", "extern"} <= g["object_to_clip"].storage
    assert not g["pi"].is_uniform and g["pi"].is_const
    ann = {a.name: a.value for a in g["time_s"].annotations}
    assert ann == {"UIName": "Time", "UIMin": -1, "UIMax": 15.0, "UIStep": 16, "Visible": True,
                   "Def": (1, 2, 3), "W": "ab"}
    assert g["bones"].type == ArrayType(NumericType("float", 4, 3), 26)
    assert "row_major" in g["bones"].storage
    assert str(g["cm"].type) == "float3x4"
    pre = g["object_to_world3x3"].init
    assert isinstance(pre, N.Convert) and pre.kind == "truncate" and pre.explicit
    assert pre.expr.var is g["object_to_world"]


def test_all_scalar_vector_matrix_types_and_generic_forms():
    e = load("""
bool a; int b; uint c; half d; float e; double f; fixed g; float1 h; int2 i; uint3 j; half4 k; bool2x3 l;
vector<float, 3> m; matrix<half, 2, 4> n; vector o; matrix p; dword q;
""")
    types = [str(v.type) for v in e.globals]
    assert types == ["bool", "int", "uint", "half", "float", "double", "half", "float", "int2", "uint3", "half4",
                     "bool2x3", "float3", "half2x4", "float4", "float4x4", "uint"]


def test_struct_typedef_array_texture_sampler_types():
    e = load("""
struct light { float3 pos_world; float3 color; };
typedef float3 color3, rgb_t[2];
typedef light light_t;
light_t lights[4];
color3 tint = {1, 0.5, 0.25};
rgb_t pair;
texture diffuse_tex < string ResourceName = "a.png"; >;
texture2D t2; texture3D t3; textureCUBE tc;
sampler s0; sampler1D s1; sampler3D s3; samplerCUBE sc;
sampler2D diffuse_sampler = sampler_state {
    Texture = <diffuse_tex>; MinFilter = Linear; MagFilter = POINT; MipFilter = None;
    AddressU = Wrap; AddressV = CLAMP; BorderColor = 0xFF00FF00; MaxAnisotropy = 4;
};
sampler2D lower_case = sampler_state { texture = (diffuse_tex); addressu = mirror; };
""")
    g = {v.name: v for v in e.globals}
    assert isinstance(g["lights"].type, ArrayType) and isinstance(g["lights"].type.elem, StructType)
    assert str(g["tint"].type) == "float3"
    assert g["pair"].type == ArrayType(NumericType("float", 0, 3), 2)
    s = g["diffuse_sampler"]
    assert isinstance(s.type, SamplerType) and s.texture is g["diffuse_tex"]
    st = {x.key: x.value for x in s.states}
    assert st["minfilter"] == "Linear" and st["addressv"] == "Clamp" and st["bordercolor"] == 0xFF00FF00
    assert st["maxanisotropy"] == 4
    assert g["lower_case"].texture is g["diffuse_tex"]
    assert [str(v.type) for v in (g["s0"], g["s1"], g["s3"], g["sc"])] == ["sampler", "sampler1D", "sampler3D",
                                                                        "samplerCUBE"]


# ---------------------------------------------------------------------------------------------- functions
def test_parameters_directions_semantics_overloads_forward_decls():
    e = load("""
float3 shade(float3 n, float3 l);
float helper(float x) { return x * 2; }
float helper(float2 x) { return x.x; }
void split(in float4 v, out float3 a, inout float b, uniform bool flag) { a = v.xyz; b += v.w; }
inline float3 shade(float3 n, float3 l) { return n * saturate(dot(n, l)); }
float4 ps(float2 uv : TEXCOORD0, uniform float scale = 2) : COLOR0 {
    float3 a; float b = 0;
    split(float4(uv, 0, 1), a, b, true);
    return float4(shade(a, a) * helper(uv.x) * helper(uv) * scale, b);
}
""")
    helpers = e.overloads("helper")
    assert [str(f.params[0].type) for f in helpers] == ["float", "float2"]
    split = e.function("split")
    assert [p.direction for p in split.params] == ["in", "out", "inout", "in"]
    assert "uniform" in split.params[3].storage
    assert len(e.overloads("shade")) == 1 and e.function("shade").body is not None
    ps = e.function("ps")
    assert ps.return_semantic == N.Semantic("COLOR", 0, "COLOR0")
    ret = ps.body.stmts[-1].value
    calls = [n for n in N.walk(ret) if isinstance(n, N.Call)]
    assert {c.function.params[0].type.hlsl for c in calls if c.function.name == "helper"} == {"float", "float2"}


def test_struct_parameters_and_returns_and_void_params():
    e = load("""
struct vs_in { float4 pos_object : POSITION; float3 normal_object : NORMAL; };
struct vs_out { float4 pos_clip : POSITION; float3 normal_world : TEXCOORD0; };
float4x4 object_to_clip;
vs_out vs(vs_in input) { vs_out output = (vs_out)0; output.pos_clip = mul(input.pos_object, object_to_clip);
  output.normal_world = input.normal_object; return output; }
float4 ps(vs_out input) : COLOR { return float4(input.normal_world, 1); }
float k(void) { return 1; }
""" + PS)
    vs = e.function("vs")
    assert isinstance(vs.return_type, StructType)
    assert vs.return_type.fields[1].semantic == N.Semantic("TEXCOORD", 0, "TEXCOORD0")
    p = e.techniques[0].passes[0]
    assert p.vertex_shader.function is vs and p.pixel_shader.function is e.function("ps")
    assert e.function("k").params == []


# ---------------------------------------------------------------------------------------------- statements
def test_all_statements_and_attributes():
    stmts = body_of("""
float f(float x) {
    float acc = 0;
    [unroll] for (int i = 0; i < 4; i++) { if (i == 2) continue; acc += i; }
    [loop] while (acc > 10) { acc -= 1; if (acc < 3) break; }
    do { acc *= 0.5; } while (acc > 1);
    [branch] if (x > 0) acc = 1; else if (x < 0) acc = -1; else { acc = 0; }
    [flatten] if (x) { discard; }
    for (;;) { break; }
    ;
    { float inner = acc; acc = inner; }
    return acc;
}""")
    kinds = [type(s).__name__ for s in stmts]
    assert kinds == ["DeclStmt", "For", "While", "DoWhile", "If", "If", "For", "Block", "Return"]
    assert stmts[1].attributes == ("unroll",) and stmts[2].attributes == ("loop",)
    assert stmts[4].attributes == ("branch",) and isinstance(stmts[4].otherwise, N.If)
    assert isinstance(stmts[5].then.stmts[0], N.Discard)
    assert stmts[6].cond is None


def test_for_loop_with_comma_and_multiple_declarators():
    stmts = body_of("float f() { float s = 0; for (int i = 0, j = 3; i < j; i++, j--) s += i * j; return s; }")
    loop = stmts[1]
    assert [v.name for v in loop.init.vars] == ["i", "j"]
    assert isinstance(loop.step, N.Binary) and loop.step.op == ","


# ---------------------------------------------------------------------------------------------- expressions
def test_literal_forms():
    stmts = body_of("""float f() {
        float a = 1.f; half b = 0.5h; float c = 1e-3; int d = 0x1F; uint e = 3u; bool g = true; float h = .5;
        float i = 2.; float j = 1.5e+2f; int k = 017; bool l = FALSE; return a; }""")
    vals = [(v.name, v.init) for s in stmts[:-1] for v in s.vars]
    lit = {n: (e.value, str(e.type)) for n, e in vals if isinstance(e, N.Literal)}
    assert lit["a"] == (1.0, "float") and lit["b"] == (0.5, "half") and lit["c"] == (0.001, "float")
    assert lit["d"] == (31, "int") and lit["e"] == (3, "uint") and lit["g"] == (True, "bool")
    assert lit["h"] == (0.5, "float") and lit["i"] == (2.0, "float") and lit["j"] == (150.0, "float")
    assert lit["k"] == (15, "int") and lit["l"] == (False, "bool")


def test_swizzles_reads_writes_and_matrix_elements():
    stmts = body_of("""float4 f(float4 v, float4x4 m) {
        float3 a = v.zyx; float4 b = v.rgba; float2 c = v.x.xx; v.xz = float2(1, 2);
        float d = m._m01; float e = m._12; float2 g = m._m00_m33; float4 row = m[1]; float h = m[1][2];
        return float4(a, d + e + g.x + h) + b + row + c.xyxy; }""")
    decl = {v.name: v.init for s in stmts if isinstance(s, N.DeclStmt) for v in s.vars}
    assert decl["a"].indices == (2, 1, 0) and decl["b"].indices == (0, 1, 2, 3)
    assert isinstance(decl["c"].base, N.Swizzle) and decl["c"].indices == (0, 0)
    assert decl["d"].elements == ((0, 1),) and decl["e"].elements == ((0, 1),)
    assert decl["g"].elements == ((0, 0), (3, 3)) and str(decl["g"].type) == "float2"
    assert isinstance(decl["row"], N.Index) and str(decl["row"].type) == "float4"
    assert str(decl["h"].type) == "float"
    write = stmts[3].expr
    assert isinstance(write, N.Assign) and write.target.indices == (0, 2)


def test_casts_constructors_and_implicit_conversions_are_explicit_nodes():
    stmts = body_of("""float4 f(float3 v, int i, float4x4 m) {
        float4 a = float4(v.xy, 1, i); float3x3 r = (float3x3)m; float3 s = 2; float2 t = v;
        int k = 2.7; float u = i; float4 w = (float4)0; bool b = i;
        return a + float4(s, u) + t.xyxy + w + k + b; }""")
    decl = {v.name: v.init for s in stmts if isinstance(s, N.DeclStmt) for v in s.vars}
    a = decl["a"]
    assert isinstance(a, N.Construct) and [str(x.type) for x in a.args] == ["float2", "float", "float"]
    assert isinstance(a.args[2], N.Convert) and a.args[2].kind == "base"  # int -> float made explicit
    assert decl["r"].kind == "truncate" and decl["r"].explicit and str(decl["r"].type) == "float3x3"
    assert decl["s"].kind == "splat" and decl["s"].expr.type.hlsl in ("int", "float")
    assert decl["t"].kind == "truncate" and not decl["t"].explicit
    assert isinstance(decl["k"], N.Literal) and decl["k"].value == 2  # literal folded as the conversion
    assert decl["u"].kind == "base" and decl["b"].kind == "base"
    assert decl["w"].kind == "splat" and decl["w"].explicit


def test_operators_types_and_ternary_componentwise():
    stmts = body_of("""float4 f(float4 a, float4 b, int i, uint u) {
        bool4 lt = a < b; float4 m = lt ? a : b; float s = i > 0 ? 1.0 : 2;
        int sh = i << 2; uint bits = u & 0xF | 1u; float4 mixd = a * 2 + b / 3 - (a % 2);
        bool both = i && u; int neg = -i; bool no = !i;
        i += 1; a *= 0.5; i++; --i;
        return m + s + sh + mixd; }""")
    decl = {v.name: v.init for s in stmts if isinstance(s, N.DeclStmt) for v in s.vars}
    assert str(decl["lt"].type) == "bool4"
    t = decl["m"]
    assert isinstance(t, N.Ternary) and str(t.cond.type) == "bool4" and str(t.type) == "float4"
    assert str(decl["sh"].type) == "int" and str(decl["bits"].type) == "uint"
    assert str(decl["both"].type) == "bool" and str(decl["no"].type) == "bool"
    assert isinstance(stmts[-5].expr, N.Assign) and stmts[-5].expr.op == "+="
    assert isinstance(stmts[-3].expr, N.IncDec) and not stmts[-3].expr.prefix
    assert isinstance(stmts[-2].expr, N.IncDec) and stmts[-2].expr.prefix


def test_mul_forms_and_intrinsics_resolve_types():
    stmts = body_of("""float4 f(float4 v, float3 n, float4x4 m, float4x3 m43, float3x4 m34, float s) {
        float4 a = mul(v, m); float4 b = mul(m, v); float3 c = mul(v, m43); float4x4 d = mul(m, m);
        float e = mul(v, v); float4 g = mul(s, v); float3 h = mul(n, (float3x3)m); float3 k = mul(m34, v);
        float3 r = reflect(-n, n); float l = length(n); float3 nn = normalize(n); float dt = dot(n, n);
        float4 li = lit(dt, l, 8); float sn, cs; sincos(s, sn, cs); float ip; float fr = modf(s, ip);
        int4 col = D3DCOLORtoUBYTE4(v); float4x4 tr = transpose(m); float det = determinant(m);
        bool any_nan = any(isnan(v)); float at = atan2(s, 1); float fm = fmod(s, 2); float4 lp = lerp(v, v, 0.5);
        return a + b + g + float4(c, e) + d[0] + float4(k, 1) + li + lp; }""")
    decl = {v.name: v.init for s in stmts if isinstance(s, N.DeclStmt) for v in s.vars}
    types = {k: str(v.type) for k, v in decl.items() if v is not None}
    assert types["a"] == "float4" and types["b"] == "float4" and types["c"] == "float3"
    assert types["d"] == "float4x4" and types["e"] == "float" and types["g"] == "float4"
    assert types["h"] == "float3" and types["k"] == "float3"
    assert types["r"] == "float3" and types["l"] == "float" and types["dt"] == "float"
    assert types["li"] == "float4" and types["col"] == "int4" and types["tr"] == "float4x4"
    assert types["det"] == "float" and types["any_nan"] == "bool"
    names = {n.name for s in stmts for n in N.walk(s) if isinstance(n, N.IntrinsicCall)}
    assert {"mul", "sincos", "modf", "D3DCOLORtoUBYTE4", "lit", "fmod", "lerp", "atan2"} <= names


def test_texture_intrinsics_all_forms():
    e = load("""
sampler1D s1; sampler2D s2; sampler3D s3; samplerCUBE sc;
float4 ps(float4 uv : TEXCOORD0) : COLOR {
    return tex1D(s1, uv.x) + tex1Dlod(s1, uv) + tex1Dbias(s1, uv) + tex1Dproj(s1, uv) + tex1Dgrad(s1, uv.x, 0, 0)
         + tex2D(s2, uv.xy) + tex2Dlod(s2, uv) + tex2Dbias(s2, uv) + tex2Dproj(s2, uv)
         + tex2Dgrad(s2, uv.xy, uv.xy, uv.zw)
         + tex2D(s2, uv.xy, uv.xy, uv.zw)
         + tex3D(s3, uv.xyz) + tex3Dlod(s3, uv) + tex3Dproj(s3, uv) + tex3Dgrad(s3, uv.xyz, uv.xyz, uv.xyz)
         + texCUBE(sc, uv.xyz) + texCUBElod(sc, uv) + texCUBEbias(sc, uv) + texCUBEproj(sc, uv);
}""")
    calls = [n.name for n in N.walk(e.function("ps").body) if isinstance(n, N.IntrinsicCall)]
    assert len(calls) == 19 and "tex2Dgrad" in calls and "texCUBEproj" in calls


def test_techniques_passes_annotations_states_compile_args_null():
    e = load(VS_PS + """
float4 ps(float2 uv : TEXCOORD0, uniform int mode, uniform bool fancy) : COLOR { return mode + fancy; }
technique main < string Desc = "x"; > {
    pass first < float Weight = 1; > {
        VertexShader = compile vs_2_0 vs();
        PixelShader = compile ps_2_0 ps(1, true);
        AlphaBlendEnable = TRUE; SrcBlend = SrcAlpha; DestBlend = InvSrcAlpha; CullMode = None;
        ZWriteEnable = false; ColorWriteEnable = 0x7; Texture[0] = NULL; alphablendenable = true;
    }
    pass { VertexShader = compile vs_3_0 vs(); PixelShader = NULL; }
}
technique10 other { pass p { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps(2, false); } }
""")
    t = e.techniques[0]
    assert t.name == "main" and t.annotations[0].value == "x"
    p = t.passes[0]
    assert p.name == "first" and p.annotations[0].value == 1
    assert p.pixel_shader.profile == "ps_2_0" and [a.value for a in p.pixel_shader.args] == [1, True]
    st = {s.key: s.value for s in p.states}
    assert st["alphablendenable"] is True and st["srcblend"] == "SrcAlpha" and st["cullmode"] == "None"
    assert st["zwriteenable"] is False and st["colorwriteenable"] == 7 and st["texture"] is None
    assert t.passes[1].name == "p1" and t.passes[1].pixel_shader is None
    # a technique10 block is skipped when building DX9, with warning W0005 (docs/diagnostics.md)
    assert [t.name for t in e.techniques] == ["main"] and any(w.code == "W0005" for w in e.warnings)


def test_semantics_normalised_and_d3d10_names_accepted():
    e = load("""
struct ps_in { float4 p : SV_Position; float2 uv : texcoord; float4 c : Color1; };
float4 ps(ps_in input, bool front : SV_IsFrontFace) : SV_Target2 { return input.c; }
float ps_depth(float4 pos : SV_POSITION, out float d : SV_Depth) : SV_TARGET { d = 0; return 0; }
""")
    from fxtool.ir.semantics import stage_semantic
    st = e.structs[0]
    assert [str(f.semantic) for f in st.fields] == ["POSITION0", "TEXCOORD0", "COLOR1"]
    assert str(stage_semantic(st.fields[0].semantic, "pixel", "in")) == "VPOS0"
    ps = e.function("ps")
    assert str(ps.return_semantic) == "COLOR2" and str(ps.params[1].semantic) == "VFACE0"
    assert str(e.function("ps_depth").params[1].semantic) == "DEPTH0"


def test_pragma_pack_matrix_and_defines(tmp_path):
    src = "#pragma pack_matrix(row_major)\n#define SCALE 2\nfloat f() { return SCALE; }\n"
    e = load(src)
    assert e.pack_matrix == "row_major"
    r = e.function("f").body.stmts[0].value
    from fxtool.proc.constfold import const_value
    assert const_value(r) == 2


def test_include_and_defines_from_caller(tmp_path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc" / "common.fxh").write_text("#ifndef COMMON\n#define COMMON\n"
                                                 "float twice(float x) { return 2 * x; }\n#endif\n")
    (tmp_path / "main.fx").write_text('#include "common.fxh"\n#include <common.fxh>\n'
                                      "float f() { return twice(VALUE); }\n")
    e = fxtool.load(str(tmp_path / "main.fx"), defines={"VALUE": "21"}, include_dirs=[str(tmp_path / "inc")])
    assert e.function("twice") is not None
    assert e.function("twice").span.file.endswith("common.fxh") and e.function("twice").span.line == 3


# ---------------------------------------------------------------------------------------------- negative cases
@pytest.mark.parametrize("src, code, line, col", [
    ("float f( { return 1; }", "E0001", 1, 10),
    ("float4x4 m : WORLD\nfloat x;", "E0001", 2, 1),
    ("float f() { return 1 }", "E0001", 1, 22),
    ("struct s { float a; }\nfloat b;", "E0001", 2, 1),
    ("technique t { pass p { VertexShader = compile; } }", "E0001", 1, 46),
    ("float f() { float x = ; }", "E0001", 1, 23),
    ("float f() { return 1 +* 2; }", "E0001", 1, 23),
    ("float x = 1 $ 2;", "E0002", 1, 13),
    ('string s = "abc;\nfloat y;', "E0002", 1, 12),
    ("static int k = 081;", "E0002", 1, 16),  # octal (leading 0) with a digit 8: found by tools/fuzz.py
    ("float f() { return 1; }\n/* never closed", "E0104", 2, 1),
])
def test_syntax_errors(src, code, line, col):
    errs = errors(src)
    assert errs[0][:3] == (code, line, col), errs


@pytest.mark.parametrize("src, code, needle", [
    ("float f() { return y; }", "E0200", "undeclared identifier 'y'"),
    ("float f() { return g(1); }", "E0201", "undeclared function 'g'"),
    ("float g(float a, float b) { return a; } float f() { return g(1); }", "E0208", "takes 2 arguments, 1 given"),
    ("float g(float3x3 a) { return 1; } float f() { return g(true ? 1 : 2, 1); }", "E0208", "takes 1 argument"),
    ("float g(float a) { return a; } float g(int a) { return a; } float f(sampler2D s) { return g(s); }", "E0202",
     "no matching overload"),
    ("float f() { return dot(1); }", "E0208", "'dot' takes 2 arguments"),
    ("float f(float3 v) { return v.xw; }", "E0203", "invalid swizzle '.xw' on 'float3'"),
    ("float f(float4 v) { return v.xg; }", "E0203", "invalid swizzle"),
    ("float f(float4x4 m) { return m._m44; }", "E0203", "invalid matrix swizzle"),
    ("struct s { float a; }; float f(s v) { return v.b; }", "E0203", "has no field 'b'"),
    ("float f(float4 v) { v.xx = 1; return 1; }", "E0207", "repeats a component"),
    ("float f(float a) { (a + 1) = 2; return a; }", "E0207", "not an l-value"),
    ("static const float k = 1; float f() { k = 2; return k; }", "E0207", "it is a constant"),
    ("float f() { float a; float a; return 1; }", "E0205", "redefinition of 'a'"),
    ("float x; float x;", "E0205", "redefinition of 'x'"),
    ("struct s { float a; s inner; };", "E0200", "unknown type 's'"),  # a struct inside itself: tools/fuzz.py
    ("float f() { return 1; } float f() { return 2; }", "E0205", "redefinition of function"),
    ("float f(float a) { if (a > 0) return 1; }", "E0206", "must return a value on every path"),
    ("technique t { pass p { VertexShader = compile vs_3_0 nothing(); } }", "E0210",
     "'nothing' is not a defined function"),
    ("float4 v() : POSITION { return 0; } technique t { pass p { VertexShader = compile vs_9_9 v(); } }", "E0211",
     "unknown shader profile 'vs_9_9'"),
    ("float4 v() : POSITION { return 0; } technique t { pass p { PixelShader = compile vs_3_0 v(); } }", "E0211",
     "not a pixel shader profile"),
    ("float4 v(uniform int k) : POSITION { return k; } "
     "technique t { pass p { VertexShader = compile vs_3_0 v(1, 2); } }", "E0208",
     "1 uniform parameter, 2 compile arguments"),
    ("float2 f(float4x4 m) { float2 r = m; return r; }", "E0204", "cannot convert 'float4x4' to 'float2'"),
    ("float4 f(float2 a) { float4 r = a; return r; }", "E0204", "cannot convert 'float2' to 'float4'"),
    ("float f(sampler2D s) { return s + 1; }", "E0204", "cannot combine"),
    ("void f() { return 1; }", "E0204", "void function cannot return a value"),
    ("float f() { break; return 1; }", "E0213", "'break' outside a loop"),
    ("float4 f() { return float4(1, 2); }", "E0208", "'float4' needs 4 components, 2 given"),
    ("float f() { return tex2D(1, 2); }", "E0202", "must be a sampler"),
    ("float a[-1];", "E0212", "array size must be a positive integer constant"),
    ("float f() { float a[]; a[0] = 1; return a[0]; }", "E0212", "array size must be given"),  # tools/fuzz.py
])
def test_semantic_errors(src, code, needle):
    errs = errors(src)
    assert any(c == code and needle in m for c, _, _, m in errs), errs


def test_uniform_write_is_an_error_in_a_shader_file_and_a_warning_in_an_effect():
    src = "float u; float f() { u = 2; return u; }"
    with pytest.raises(fxtool.FxError) as ei:
        fxtool.loads(src, "t.hlsl")
    assert [d.code for d in ei.value.diagnostics] == ["E0207"]
    assert any(w.code == "W0004" for w in load(src).warnings)


def test_several_errors_reported_in_order_with_locations():
    errs = errors("float f() {\n  float a = b;\n  float c = d.x;\n  return e;\n}\n")
    assert [(c, line, col) for c, line, col, _ in errs] == [("E0200", 2, 13), ("E0200", 3, 13), ("E0200", 4, 10)]


def test_errors_do_not_cascade():
    errs = errors("float f() { float a = undefined_thing * 2 + 3; float3 b = a.xxx * undefined_thing.y; return b.x; }")
    assert [c for c, *_ in errs] == ["E0200", "E0200"]


def test_implicit_truncation_is_a_warning_not_an_error():
    e = load("float3 f(float4 v) { float3 t = v; return t; }")
    assert [w.code for w in e.warnings] == ["W0001"]
    assert "implicit truncation of 'float4' to 'float3'" in e.warnings[0].message


def test_missing_return_analysis_through_loops():
    # a do-while body runs at least once, so a return in it ends every path; a break does not
    load("float f(float a) { do { return a; } while (a > 0); }")
    errs = errors("float f(float a) { do { break; return a; } while (a > 0); }")
    assert [c for c, *_ in errs] == ["E0206"]
    errs = errors("float f(float a) { while (a > 0) { return a; } }")
    assert [c for c, *_ in errs] == ["E0206"]


@pytest.mark.parametrize("src, code", [
    ('float x < string a = ; >;', "E0001"),                                  # annotation without a value
    ('float x < string a = "s" >;', "E0001"),                                # annotation without ';'
    ("texture t; sampler s = sampler_state { Texture = <t> };", "E0001"),    # state without ';'
    ("sampler s = sampler_state { Texture = <1> ; };", "E0001"),             # reference must be a name
    ("technique t { pass p { VertexShader = compile vs_3_0; } }", "E0001"),  # compile without an entry
    ("technique t { pass p { } ", "E0001"),                                  # unclosed technique
    ("technique t { float x; }", "E0001"),                                   # only passes in a technique
    ("vector<float, 5> v;", "E0204"),                                        # vectors have 1..4 components
    ("matrix<float, 4> m;", "E0001"),                                        # matrix<> needs rows and cols
    ("typedef float;", "E0001"),                                             # typedef without a name
    ("float f() { [unroll( for (;;) {} return 1; }", "E0001"),               # broken attribute
    ("float3 v = {1, 2};", "E0208"),                                         # initializer component count
    ("float f(float x : ) { return x; }", "E0001"),                          # semantic without a name
    ("struct s { float a : POSITION };", "E0001"),                           # field without ';'
    ("float4 f(float4 v) { return v.; }", "E0001"),                          # member without a name
    ("float f() { return (float)); }", "E0001"),                             # unbalanced cast
    ("float f() { return 0x; }", "E0001"),                                   # hex literal without digits
])
def test_grammar_negative_cases(src, code):
    errs = errors(src)
    assert errs[0][0] == code, errs


def test_more_positive_forms():
    e = load("""
struct light { float3 color; };
struct light lights[2];
float f(in out float x, const float k) { [unroll(4)] for (int i = 0; i < 4; ++i) x += k; return x; }
float4 g(float4 v) { return (float4)(v.x) + -(v) + !v + (v ? 1 : 0); }
""")
    assert str(e.global_("lights").type) == "light[2]"
    assert e.function("f").params[0].direction == "inout"
    loop = e.function("f").body.stmts[0]
    assert loop.attributes == ("unroll",)


def test_for_init_variable_used_after_the_loop_is_hoisted():
    """fxc keeps a for-init variable visible after the loop; the model declares it before the loop instead."""
    e = load("""float f(float x) {
    for (int i = 0; i < 3; i++) { x += i; }
    for (int j = 0; j < 2; j++) { x -= j; }
    return x + i;
}""")
    stmts = e.function("f").body.stmts
    assert [type(s).__name__ for s in stmts] == ["DeclStmt", "For", "For", "Return"]
    assert stmts[0].vars[0].name == "i" and stmts[1].init is None
    assert isinstance(stmts[2].init, N.DeclStmt)  # j is not used after its loop: left as written
    ref = [n for n in N.walk(stmts[3]) if isinstance(n, N.VarRef) and n.var.name == "i"][0]
    assert ref.var is stmts[0].vars[0]
    assert [w.code for w in e.warnings] == ["W0002"]
    # an outer variable of the same name does not capture the use after the loop (the loop's is nearer)
    e = load("static int i = 7; float g() { float s = 0; for (int i = 0; i < 2; i++) s += i; return s + i; }")
    body = e.function("g").body.stmts
    assert isinstance(body[1], N.DeclStmt) and body[1].vars[0].kind == "local"
    # without a use after the loop nothing changes, and the name is not visible outside the block
    errs = errors("float h() { { for (int k = 0; k < 2; k++) {} } return k; }")
    assert [c for c, *_ in errs] == ["E0200"]
