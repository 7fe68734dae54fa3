// C010: implicit truncation (explicit casts and swizzles are fine).
float4x4 object_to_world : WORLD;

float2 take2(float2 uv_texture)
{
   return uv_texture;
}

float4 ps_main(float4 pos_object : TEXCOORD0) : COLOR
{
   float3 pos_world = mul(pos_object, object_to_world);   // expect: C010
   float3 a = pos_object.xyz;
   float3 b = (float3)pos_object;
   float2 c = take2(pos_world);                            // expect: C010
   float2 d = take2(pos_world.xy);
   return float4(pos_world + a + b, c.x + d.y);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
