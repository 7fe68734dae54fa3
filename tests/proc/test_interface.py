"""proc/interface: an entry point's parameters and return value as semantic slots, and its uniform parameters."""
import pytest

import fxtool
from fxtool.diagnostics import FxError
from fxtool.proc.interface import interface, of_binding

TEXT = """
struct inner { float2 uv : TEXCOORD3; float fog : FOG; };
struct ps_in { float4 color : COLOR1; inner nested; };
struct ps_out { float4 color : COLOR0; float depth : DEPTH; };
// a parameter with a default value is followed by defaulted ones only (fxc; E0208)
ps_out ps_main(ps_in input, float4 pos : SV_Position, inout float4 extra : TEXCOORD0,
               uniform float scale, out float4 second : COLOR1, uniform int count = 3)
{
   ps_out output;
   output.color = input.color * scale + extra;
   output.depth = input.nested.fog;
   second = pos;
   extra = count;
   return output;
}
float4 vs_main(float4 pos : SV_Position) : SV_Position { return pos; }
float4 no_semantic(float4 x) : COLOR { return x; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(2.0); } }
"""


@pytest.fixture(scope="module")
def effect():
    return fxtool.loads(TEXT, filename="iface.fx")


def test_inputs_flatten_nested_structs_in_declaration_order(effect):
    iface = interface(effect.function("ps_main"), "pixel")
    assert [(s.semantic, s.path) for s in iface.inputs] == [
        ("COLOR1", "input.color"), ("TEXCOORD3", "input.nested.uv"), ("FOG0", "input.nested.fog"),
        ("VPOS0", "pos"), ("TEXCOORD0", "extra")]
    assert [f.name for f in iface.inputs[1].fields] == ["nested", "uv"]
    assert iface.inputs[3].what == "parameter 'pos'" and iface.inputs[2].what == "field 'fog'"


def test_outputs_are_out_parameters_then_the_return_value(effect):
    iface = interface(effect.function("ps_main"), "pixel")
    assert [(s.semantic, s.path) for s in iface.outputs] == [
        ("TEXCOORD0", "extra"), ("COLOR1", "second"), ("COLOR0", "return value.color"),
        ("DEPTH0", "return value.depth")]
    assert iface.outputs[2].param is None and iface.outputs[3].what == "field 'depth'"


def test_sv_position_means_vpos_only_when_a_pixel_shader_reads_it(effect):
    vs = interface(effect.function("vs_main"), "vertex")
    assert [s.semantic for s in vs.inputs + vs.outputs] == ["POSITION0", "POSITION0"]
    assert interface(effect.function("ps_main"), "pixel").inputs[3].name == "VPOS"


def test_uniform_parameters_pair_with_the_compile_arguments(effect):
    p = effect.techniques[0].passes[0]
    iface = of_binding(p.pixel_shader)
    (scale, bound_scale), (count, bound_count) = iface.uniforms
    assert (scale.name, count.name) == ("scale", "count")
    assert bound_scale.value == 2.0 and bound_count is None and count.init is not None


def test_a_missing_semantic_is_kept_or_reported(effect):
    fn = effect.function("no_semantic")
    assert [s.sem for s in interface(fn, "pixel").inputs] == [None]
    with pytest.raises(FxError) as err:
        interface(fn, "pixel", require="G0103")
    d = err.value.diagnostics[0]
    assert d.code == "G0103" and d.message == "parameter 'x' of the pixel shader entry needs a semantic"
