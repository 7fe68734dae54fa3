// C007: pixel shader inputs the pass's vertex shader does not write (VPOS/VFACE come from the rasterizer).
float4x4 object_to_clip : WORLDVIEWPROJECTION;

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float4 color : COLOR0;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;                        // expect: C007
   float4 color : COLOR0;
   float2 pos_screen : VPOS;
};

vs_out vs_main(float4 pos_object : POSITION)
{
   vs_out output;
   output.pos_clip = mul(pos_object, object_to_clip);
   output.uv_texture = pos_object.xy;
   output.color = 1;
   return output;
}

float4 ps_main(ps_in input, float face : VFACE, float3 view_world : TEXCOORD3) : COLOR   // expect: C007
{
   return float4(input.uv_texture + input.pos_screen, face, 1) * input.color
          + float4(input.normal_world + view_world, 0);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
