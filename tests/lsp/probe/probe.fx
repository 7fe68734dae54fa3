#include "probe.fxh"
#define GAIN 2.0
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_dir_world < string UIName = "Light"; float UIMin = -1; float UIMax = 1; > = float3(0, 0, 1);
texture albedo_map;
sampler2D albedo_sampler = sampler_state { Texture = <albedo_map>; MinFilter = Linear; };
struct vs_out { float4 pos_clip : POSITION; float3 normal_world : TEXCOORD0; };
float shade(float3 normal_world) { return saturate(dot(normal_world, light_dir_world)) * GAIN; }
float shade(float x) { return x; }
vs_out vs_main(float4 pos_object : POSITION, float3 normal_world : NORMAL)
{
    vs_out o;
    o.pos_clip = mul(pos_object, object_to_clip);
    o.normal_world = normal_world;
    return o;
}
float4 ps_main(vs_out i) : COLOR0
{
    float k = shade(normalize(i.normal_world));
    float3 n_world = normalize(i.normal_world);
    return tex2D(albedo_sampler, i.normal_world.xy) * k * tint * n_world.z;
}
technique main
{
    pass p0
    {
        VertexShader = compile vs_2_0 vs_main();
        PixelShader = compile ps_2_0 ps_main();
        CullMode = None;
    }
}
float4x4 wv : WORLDVIEW;
