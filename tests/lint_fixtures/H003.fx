// H003: sqrt of a possibly negative value, rsqrt/log of a value that can be <= 0.
float4 ps_main(float c : TEXCOORD0, float3 v : TEXCOORD1) : COLOR
{
   float s = saturate(c);
   float a = sqrt(1 - c * c);                                       // expect: H003
   float b = sqrt(saturate(1 - c * c));
   float d = sqrt(1 - s * s);
   float e = rsqrt(dot(v, v));
   float f = log(saturate(c));                                      // expect: H003
   float g = log(1 + c * c);
   float h = rsqrt(1 + c * c);
   float k = log2(s - 0.5);                                         // expect: H003
   float m = sqrt(c);
   float q = rsqrt(s);                                              // expect: H003
   return float4(a + b, d + e, f + g + h, k + m + q);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
