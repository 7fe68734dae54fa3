// N005: shader inputs/outputs are `input`/`output`; integer counters named `i` are fine.
float4x4 object_to_clip : WORLDVIEWPROJECTION;

struct vs_in {
   float4 pos_object : POSITION;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float4 color : COLOR0;
};

float4 shade(vs_out o)                          // expect: N005
{
   return o.color;
}

vs_out vs_main(vs_in IN)                        // expect: N005
{
   vs_out OUT;                                  // expect: N005
   OUT.pos_clip = mul(IN.pos_object, object_to_clip);
   OUT.color = 0;
   for (int i = 0; i < 2; i++)
      OUT.color += 0.25;
   return OUT;
}

float4 ps_main(vs_out i) : COLOR                // expect: N005
{
   return shade(i);
}

float4 ps_scaled(vs_out i, uniform float input) : COLOR   // expect: N005
{
   return i.color * input;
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
      PixelShader = compile ps_3_0 ps_scaled(2.0);
   }
}
