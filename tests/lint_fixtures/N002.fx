// N002: matrices with a standard semantic carry the implied name (a size suffix is fine).
float4x4 wvp : WORLDVIEWPROJECTION;             // expect: N002
float4x4 object_to_world : WORLD;
float4x4 world_matrix : WORLD;                  // expect: N002
float4x4 view : VIEW;                           // expect: N002
float4x4 world_to_view4x4 : VIEW;
float4x4 view_to_world : VIEWINVERSE;
float4x4 inv_projection : PROJECTIONINVERSE;    // expect: N002
float4x4 object_to_world_it : WORLDINVERSETRANSPOSE;
float4x3 object_to_world4x3 : World;

float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   float4 pos_world = mul(pos_object, object_to_world) + mul(pos_object, world_matrix)
                      + mul(pos_object, object_to_world_it) + float4(mul(pos_object, object_to_world4x3), 1);
   float4 pos_view = mul(pos_world, view) + mul(pos_world, world_to_view4x4);
   float4 back_world = mul(mul(pos_view, view_to_world), inv_projection);
   return mul(pos_object, wvp) + back_world;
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
