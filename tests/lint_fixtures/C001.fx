// C001: uniforms nothing reads (statics are not uniforms; textures count, read through their sampler).
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 object_to_world : WORLD;                          // expect: C001
float unused_scale;                                        // expect: C001
static float helper_constant = 2;
float used_by_init = 0.5;
static float4 derived = float4(used_by_init, 0, 0, 1);
texture diffuse_map;
sampler2D diffuse_sampler = sampler_state { Texture = <diffuse_map>; };
texture unused_map;                                        // expect: C001
sampler2D unused_sampler = sampler_state { Texture = <unused_map>; };   // expect: C001

float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   return mul(pos_object, object_to_clip);
}

float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   return tex2D(diffuse_sampler, uv_texture) * derived;
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
