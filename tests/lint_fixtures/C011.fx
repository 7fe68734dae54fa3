// C011: integer division whose result is used as a float.
float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   float weight = 1 / 9;                                   // expect: C011
   float weight_ok = 1.0 / 9;
   int half_count = 7 / 2;
   int count = 4;
   int total = 10;
   float ratio = count / total;                            // expect: C011
   float ratio_ok = (float)count / total;
   return float4(weight, weight_ok, half_count, ratio + ratio_ok);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
