// N001: geometric vectors (by semantic or by the last word of the name) need a space suffix.
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos;                               // expect: N001
float3 light_pos_world;
float3 light_color;
float3 lightDir;                                // expect: N001
float4 tint;

struct vs_in {
   float4 position : POSITION;                  // expect: N001
   float3 nrm : NORMAL;                         // expect: N001
   float3 tangent_object : TANGENT;
   float2 uv_texture : TEXCOORD0;
   float2 uv : TEXCOORD1;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal : TEXCOORD0;                   // expect: N001
   float2 uv_texture : TEXCOORD1;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float3 view_dir = float3(0, 0, 1);           // expect: N001
   float3 eye = light_pos_world;                // expect: N001
   float n_dot_l = 1;
   float3 light_view2 = view_dir;
   output.pos_clip = mul(input.position, object_to_clip);
   output.normal = input.nrm + view_dir + eye + tint.xyz + light_pos + lightDir + light_color
                   + input.tangent_object + light_view2;
   output.uv_texture = input.uv_texture + input.uv * n_dot_l;
   return output;
}

float4 ps_main(vs_out input) : COLOR
{
   return float4(input.normal, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
