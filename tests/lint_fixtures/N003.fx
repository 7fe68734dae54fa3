// N003: abbreviated matrix names get the convention's name (matrices with a standard semantic are N002's).
float4x4 mvp;                                   // expect: N003
float4x4 worldViewProj;                         // expect: N003
float4x4 proj;                                  // expect: N003
float4x4 object_to_world;
float4x4 world_to_view;
float4x4 wvp2;
float4 wvp_vector;
float4x4 world : WORLD;

float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   float4x4 mv = mul(object_to_world, world_to_view);   // expect: N003
   float4 pos_view = mul(pos_object, mv);
   return mul(pos_object, mvp) + mul(pos_object, worldViewProj) + mul(pos_view, proj)
          + mul(pos_object, wvp2) + wvp_vector + mul(pos_object, world);
}

float4 ps_main() : COLOR
{
   return float4(1, 1, 1, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
