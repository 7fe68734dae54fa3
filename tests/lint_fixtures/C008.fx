// C008: vertex shaders must output POSITION (SV_Position counts).
struct vs_out_bad {
   float4 pos_clip : TEXCOORD0;
   float4 color : COLOR0;
};

struct vs_out_sv {
   float4 pos_clip : SV_Position;
};

vs_out_bad vs_bad(float4 pos_object : POSITION)            // expect: C008
{
   vs_out_bad output;
   output.pos_clip = pos_object;
   output.color = 1;
   return output;
}

vs_out_sv vs_sv(float4 pos_object : POSITION)
{
   vs_out_sv output;
   output.pos_clip = pos_object;
   return output;
}

float4 vs_return(float4 pos_object : POSITION) : POSITION
{
   return pos_object;
}

void vs_out_param(float4 pos_object : POSITION, out float4 pos_clip : POSITION)
{
   pos_clip = pos_object;
}

technique main
{
   pass p0 { VertexShader = compile vs_3_0 vs_bad(); }
   pass p1 { VertexShader = compile vs_3_0 vs_sv(); }
   pass p2 { VertexShader = compile vs_3_0 vs_return(); }
   pass p3 { VertexShader = compile vs_3_0 vs_out_param(); }
}
