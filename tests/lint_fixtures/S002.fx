// S002: a value stored under (or passed as) a name of another space.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float3 normal_view : TEXCOORD1;
};

float3 shade(float3 pos_world)
{
   return pos_world;
}

vs_out vs_main(float4 pos_object : POSITION, float3 normal_object : NORMAL)
{
   vs_out output;
   float4 pos_view = mul(pos_object, object_to_clip);             // expect: S002
   float4 pos_clip = mul(pos_object, object_to_clip);
   output.pos_clip = pos_view;                                     // expect: S002
   output.normal_world = mul(normal_object, (float3x3)object_to_world);
   float3 n = output.normal_world;
   output.normal_view = n;                                         // expect: S002
   float4x4 world_to_clip = object_to_world;                      // expect: S002
   float4x4 object_to_world2 = object_to_world;
   output.normal_world += shade(pos_clip.xyz);                     // expect: S002
   output.normal_world += shade(mul(pos_object, object_to_world).xyz);
   float2 uv_texture = pos_clip.xy * float2(0.5, -0.5) + 0.5;
   output.pos_clip += mul(pos_object, world_to_clip) + mul(pos_object, object_to_world2) + uv_texture.x;
   return output;
}

float4 ps_main(vs_out input) : COLOR
{
   return float4(input.normal_world + input.normal_view, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
