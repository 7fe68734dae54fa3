"""proc/reach: what an entry point needs, checked against a small effect whose answer is worked out by hand."""
import fxtool
from fxtool.proc.reach import pass_entries, reach

SRC = """
struct Inner { float3 v; };
struct Outer { Inner inner; float w; };
struct Unused { float u; };

float scale = 2;
float unused_uniform;
static const float k = 0.5;
static float derived = k * 4;            // read through its initializer: k is needed too
texture tex_diffuse;
sampler2D diffuse_sampler = sampler_state { Texture = <tex_diffuse>; };
sampler2D unused_sampler;

float leaf(float x) { return x * scale; }
float middle(float x) { return leaf(x) + derived; }
float never_called(float x) { return x + unused_uniform; }

Outer make(float x) { Outer o; o.inner.v = float3(x, x, x); o.w = middle(x); return o; }

float4 vs_main(float4 p : POSITION) : POSITION { return p * leaf(1); }
float4 ps_main(float2 uv : TEXCOORD0) : COLOR {
    Outer o = make(uv.x);
    clip(o.w - 0.1);
    return tex2D(diffuse_sampler, uv) * saturate(o.inner.v.x);
}
float4 ps_plain() : COLOR { return 1; }

technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }
"""


def load():
    return fxtool.loads(SRC, filename="reach.fx")


def names(xs):
    return [x.name for x in xs]


def test_pixel_entry():
    e = load()
    r = reach(e, [e.function("ps_main")])
    # callees before callers, the entry last; never_called and vs_main are not reached
    assert names(r.functions) == ["leaf", "middle", "make", "ps_main"]
    # declaration order; k through derived's initializer, the texture through the sampler
    assert names(r.globals) == ["scale", "k", "derived", "tex_diffuse", "diffuse_sampler"]
    assert names(r.samplers) == ["diffuse_sampler"]
    assert [s.name for s in r.structs] == ["Inner", "Outer"]  # dependencies first, Unused left out
    assert {"clip", "tex2D", "saturate"} <= r.intrinsics and "mul" not in r.intrinsics
    assert r.discards  # clip discards


def test_vertex_entry():
    e = load()
    r = reach(e, [e.function("vs_main")])
    assert names(r.functions) == ["leaf", "vs_main"]
    assert names(r.globals) == ["scale"]
    assert r.samplers == [] and r.structs == [] and not r.discards


def test_entry_that_needs_nothing():
    e = load()
    r = reach(e, [e.function("ps_plain")])
    assert names(r.functions) == ["ps_plain"] and r.globals == [] and r.intrinsics == set()


def test_a_pass_reaches_the_union_each_function_once():
    e = load()
    entries = pass_entries(e.techniques[0].passes[0])
    assert names(entries) == ["vs_main", "ps_main"]
    r = reach(e, entries)
    assert names(r.functions) == ["leaf", "vs_main", "middle", "make", "ps_main"]
    assert "unused_uniform" not in names(r.globals) and "unused_sampler" not in names(r.globals)


def test_discard_statement():
    e = fxtool.loads("float4 ps(float a : TEXCOORD0) : COLOR { if (a < 0) discard; return a; }", filename="d.fx")
    assert reach(e, [e.function("ps")]).discards
