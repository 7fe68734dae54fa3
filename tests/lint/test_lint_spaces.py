"""Tests of the space data-flow analysis (proc/spaces.py): name parsing, flow through locals, fields, swizzles,
casts and returns, the column-vector convention, and the seed listings."""
from __future__ import annotations

from pathlib import Path

import fxtool
from fxtool.ir import nodes as N
from fxtool.proc import spaces
from helpers import REPO

SAMPLES = REPO / "samples"


def test_name_parsing():
    assert spaces.name_space("pos_world") == "world"
    assert spaces.name_space("light_view2") == "view"
    assert spaces.name_space("world") is None
    assert spaces.name_space("pos_worldly") is None
    assert spaces.matrix_transform("object_to_world") == ("object", "world")
    assert spaces.matrix_transform("object_to_world3x3") == ("object", "world")
    assert spaces.matrix_transform("bone_to_object") == (None, "object")
    assert spaces.matrix_transform("wvp") is None
    assert spaces.name_space("pos_light", ("light",)) == "light"


def local_spaces(src: str, fn_name: str = "vs_main") -> dict:
    effect = fxtool.loads(src, "spaces.fx")
    res = spaces.analyze(effect)
    fn = effect.function(fn_name)
    return {v.name: res.space_of.get(id(v.init)) for v in fn.locals if v.init is not None}, res


def test_seed_part3_flows_and_is_consistent():
    effect = fxtool.load(str(SAMPLES / "seed" / "part3_diffuse.fx"))
    res = spaces.analyze(effect)
    assert res.findings == [] and not res.column_vectors
    vs = effect.function("vs_main")
    by_line = {}
    for n in N.walk(vs.body):
        if isinstance(n, N.IntrinsicCall) and n.name == "mul":
            by_line[n.span.line] = res.space_of.get(id(n))
    assert sorted(by_line.values()) == ["clip", "world", "world"]


def test_flow_through_locals_fields_swizzles_casts_returns():
    src = """
float4x4 object_to_world : WORLD;
float4x4 wvp : WORLDVIEWPROJECTION;
struct carrier { float4 value; };
float4 to_world(float4 pos_object) { return mul(pos_object, object_to_world); }
float4 vs_main(float4 pos_object : POSITION) : POSITION {
   float4 a = to_world(pos_object);
   carrier c;
   c.value = a;
   float3 b = c.value.xyz;
   float3 d = (float3)a;
   float4 e = mul(pos_object, wvp);
   float4 f = float4(b, 1);
   float4 g = f * 2;
   float2 h = e.xy * 0.5 + 0.5;
   float2 k = e.xy / e.w;
   return e;
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }
"""
    got, res = local_spaces(src)
    assert got == {"a": "world", "b": "world", "d": "world", "e": "clip", "f": "world", "g": "world",
                   "h": None, "k": None}
    assert res.findings == []


def test_column_vector_files():
    src = """
float4x4 object_to_world;
float4x4 world_to_view;
float4 vs_main(float4 pos_object : POSITION) : POSITION {
   float4 pos_world = mul(object_to_world, pos_object);
   float4 wrong = mul(object_to_world, pos_world);
   float4x4 object_to_view = mul(world_to_view, object_to_world);
   return mul(object_to_view, pos_object);
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }
"""
    got, res = local_spaces(src)
    assert res.column_vectors
    assert got["pos_world"] == "world"
    assert [(f.kind, f.node.span.line) for f in res.findings] == [("matrix", 6)]
    # in a row-vector file mul(M, v) is not interpreted and mul(A, B) applies A first
    row = """
float4x4 object_to_world;
float4x4 world_to_view;
float4 vs_main(float4 pos_object : POSITION) : POSITION {
   float4 pos_world = mul(pos_object, object_to_world);
   float4 other = mul(object_to_world, pos_world);
   float4x4 object_to_view = mul(world_to_view, object_to_world);
   return mul(pos_object, object_to_view) + mul(mul(pos_object, object_to_world), world_to_view);
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }
"""
    got, res = local_spaces(row)
    assert not res.column_vectors and got == {"pos_world": "world", "other": None, "object_to_view": None}
    assert [(f.kind, f.node.span.line) for f in res.findings] == [("matrix", 7)]


# ---------------------------------------------------------------------------- N001 from inferred spaces
INFERRED = Path(__file__).resolve().parent / "fixtures" / "spaces" / "inferred.fx"


def test_n001_names_the_inferred_space_in_a_vs_and_the_ps_that_reads_it():
    from fxtool.lint import engine
    from fxtool.lint.config import Config
    from test_lint_recovery import expected_markers
    res = engine.lint_file(str(INFERRED), Config(), engine.Options(select=["N001"]))
    assert sorted((d.span.line, d.code) for d in res.diagnostics) == expected_markers(INFERRED)
    by_name = {d.message.split("'")[1]: d for d in res.diagnostics}
    # locals (P through a function's return, L, H), struct fields (N, LightDir), a helper's parameter (p, from
    # its one call) and the pixel shader's inputs that read the vertex shader's outputs (n, light)
    assert {k: d.message.split("'")[3] for k, d in by_name.items()} == {
        "N": "N_world", "LightDir": "LightDir_world", "p": "p_object", "P": "P_world", "n": "n_world",
        "light": "light_world", "L": "L_world", "H": "H_world"}
    assert by_name["LightDir"].message == "'LightDir' holds a world-space vector: name it 'LightDir_world'"
    assert all(d.fix is not None for d in res.diagnostics)
    # the fixes rename every use; the renamed effect compiles and has no N001 left
    text = INFERRED.read_text()
    fixed, n = engine.fix_text(text, str(INFERRED), Config(), engine.Options(select=["N001"]))
    assert n == len(res.diagnostics)
    assert "output.LightDir_world = light_pos_world - P_world;" in fixed
    assert "float3 L_world = normalize(light_world);" in fixed
    effect = fxtool.loads(fixed, "fixed.fx")
    assert engine.lint_text(fixed, "fixed.fx", Config(), engine.Options(select=["N001"])).diagnostics == []
    assert [f.name for f in effect.structs[1].fields] == ["pos_clip", "N_world", "LightDir_world", "to_eye_world", "uv"]


def test_n001_keeps_the_name_heuristics_when_the_space_is_not_one():
    src = """float4x4 object_to_world : WORLD;
float4x4 world_to_view : VIEW;
float3 dir_world;
float3 f(float3 light_dir, float4 p_object, bool b)
{
   float3 v = mul(p_object, object_to_world).xyz;      // world here ...
   if (b) v = mul(float4(v, 1), world_to_view).xyz;    // ... and view there: no single space
   float3 tint = float3(1, 1, 1);
   return v + tint + light_dir;
}
float4 ps_main() : COLOR0 { return float4(f(dir_world, float4(0, 0, 0, 1), true), 1); }
technique t { pass p { PixelShader = compile ps_2_0 ps_main(); } }
"""
    from fxtool.lint import engine
    from fxtool.lint.config import Config
    res = engine.lint_text(src, "h.fx", Config(), engine.Options(select=["N001"]))
    # light_dir: world from its one call; v: two spaces, and 'v' is no stem: nothing; tint: no space
    assert [d.message for d in res.diagnostics] == ["'light_dir' holds a world-space vector: name it "
                                                    "'light_dir_world'"]
