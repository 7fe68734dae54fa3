// C006: vertex shader outputs the pass's pixel shader does not read (POSITION/PSIZE/FOG are not varyings).
float4x4 object_to_clip : WORLDVIEWPROJECTION;

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;                        // expect: C006
   float3 view_world : TEXCOORD2;                          // expect: C006
   float psize : PSIZE;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

vs_out vs_main(float4 pos_object : POSITION)
{
   vs_out output;
   output.pos_clip = mul(pos_object, object_to_clip);
   output.uv_texture = pos_object.xy;
   output.normal_world = pos_object.xyz;
   output.view_world = pos_object.xyz;
   output.psize = 1;
   return output;
}

void vs_out_params(float4 pos_object : POSITION, out float4 pos_clip : POSITION, out float2 uv_texture : TEXCOORD0,
                   out float fog_amount : TEXCOORD5)       // expect: C006
{
   pos_clip = mul(pos_object, object_to_clip);
   uv_texture = pos_object.xy;
   fog_amount = 0;
}

float4 ps_main(ps_in input) : COLOR
{
   return float4(input.uv_texture, 0, 1);
}

float4 shade(vs_out v)
{
   return float4(v.normal_world + v.view_world, 1);
}

float4 ps_whole(vs_out input) : COLOR
{
   return shade(input);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
   pass p1
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_whole();
   }
   pass p2
   {
      VertexShader = compile vs_3_0 vs_out_params();
      PixelShader = compile ps_3_0 ps_main();
   }
}
