// H004: acos/asin of a value whose range leaves [-1, 1].
float4 ps_main(float3 normal_in : TEXCOORD0, float3 light_in : TEXCOORD1, float x : TEXCOORD2) : COLOR
{
   float3 n = normalize(normal_in);
   float3 l = normalize(light_in);
   float a = acos(dot(n, l));
   float b = acos(dot(normal_in, light_in));
   float c = acos(dot(n, l) * 1.5);                                 // expect: H004
   float d = asin(saturate(x) * 2 - 1);
   float e = asin(saturate(x) * 2);                                 // expect: H004
   float f = acos(clamp(dot(n, l) * 1.5, -1, 1));
   return float4(a + b, c + d, e + f, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
