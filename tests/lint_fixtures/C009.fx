// C009: pixel shaders must output COLOR (SV_Target, COLORn in a struct or an out parameter count).
struct ps_out {
   float4 color : COLOR0;
   float depth : DEPTH;
};

struct ps_depth_only {
   float depth : DEPTH;
};

float4 ps_no_semantic(float2 uv_texture : TEXCOORD0)      // expect: C009
{
   return float4(uv_texture, 0, 1);
}

ps_depth_only ps_depth(float2 uv_texture : TEXCOORD0)      // expect: C009
{
   ps_depth_only output;
   output.depth = uv_texture.x;
   return output;
}

ps_out ps_struct(float2 uv_texture : TEXCOORD0)
{
   ps_out output;
   output.color = 1;
   output.depth = uv_texture.x;
   return output;
}

float4 ps_target(float2 uv_texture : TEXCOORD0) : SV_Target
{
   return float4(uv_texture, 0, 1);
}

void ps_out_param(float2 uv_texture : TEXCOORD0, out float4 color : COLOR1)
{
   color = float4(uv_texture, 0, 1);
}

technique main
{
   pass p0 { PixelShader = compile ps_3_0 ps_no_semantic(); }
   pass p1 { PixelShader = compile ps_3_0 ps_depth(); }
   pass p2 { PixelShader = compile ps_3_0 ps_struct(); }
   pass p3 { PixelShader = compile ps_3_0 ps_target(); }
   pass p4 { PixelShader = compile ps_3_0 ps_out_param(); }
}
