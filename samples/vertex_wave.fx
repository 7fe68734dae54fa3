// Vertex animation: a waving flag driven by an extern TIME uniform with sin, sincos, fmod and frac,
// swizzle writes (pos_object.xz += ...), an analytic normal, and UV scrolling.
extern float time : TIME < string UIWidget = "None"; >;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 object_to_world : WORLD;
float3 light_world = float3(0.0, 0.6, 0.8);
float wave_amplitude < float UIMin = 0; float UIMax = 1; > = 0.15;
float wave_frequency < float UIMin = 0; float UIMax = 10; > = 3.0;
float wave_speed = 2.5;
float2 sway_object = float2(0.05, 0.02);
float scroll_speed = 0.1;
float loop_period = 100.0;

texture flag_map;
sampler2D flag_sampler = sampler_state {
   Texture = <flag_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
   AddressU = Wrap; AddressV = Clamp;
};

struct vs_in {
   float4 pos_object : POSITION;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   // Wrap time so the phase keeps its precision in long sessions.
   float looped_time = fmod(time, loop_period);
   float4 pos_object = input.pos_object;
   // The flag is fixed at the pole (u = 0): the amplitude grows along u.
   float amplitude = wave_amplitude * input.uv_texture.x;
   float phase = pos_object.x * wave_frequency - looped_time * wave_speed;
   float wave_sin, wave_cos;
   sincos(phase, wave_sin, wave_cos);
   pos_object.z += wave_sin * amplitude;
   pos_object.xz += sway_object * sin(looped_time * 0.7);
   // The flag faces -z; d(z)/d(x) of the wave tilts its normal.
   float slope = wave_cos * amplitude * wave_frequency;
   float3 normal_object = normalize(float3(slope, 0, -1));

   output.pos_clip = mul(pos_object, object_to_clip);
   output.normal_world = mul(normal_object, (float3x3)object_to_world);
   output.uv_texture = input.uv_texture;
   output.uv_texture.y += frac(looped_time * scroll_speed);
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   // A flag is lit from both sides.
   float n_dot_l = abs(dot(normal_world, normalize(light_world)));
   float4 albedo = tex2D(flag_sampler, input.uv_texture);
   return float4(albedo.rgb * (0.25 + 0.75 * n_dot_l), albedo.a);
}

technique waving_flag
{
   pass p0
   {
      CullMode = None;
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main();
   }
}
