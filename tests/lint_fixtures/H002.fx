// H002: division by an expression whose range contains 0 (unknown divisors are not reported).
float4 ps_main(float3 normal_in : TEXCOORD0, float3 light_in : TEXCOORD1, float3 view_in : TEXCOORD2,
               float r : TEXCOORD3) : COLOR
{
   float3 n = normalize(normal_in);
   float3 l = normalize(light_in);
   float3 v = normalize(view_in);
   float2 cos_theta = saturate(float2(dot(n, l), dot(n, v)));
   float a = 1 / max(cos_theta.x, cos_theta.y);                     // expect: H002
   float b = 1 / max(max(cos_theta.x, cos_theta.y), 1e-6);
   float c = r / (1 + r * r);
   float d = 1 / r;
   float e = 1 / (r * r);
   float f = 2;
   f /= saturate(r);                                                // expect: H002
   float g = rcp(cos_theta.x);                                      // expect: H002
   float h = 0;
   if (cos_theta.x > 0)
      h = 1 / cos_theta.x;
   float k = cos_theta.y > 0.5 ? 1 / cos_theta.y : 0;
   float m = 1 / dot(n, l);                                         // expect: H002
   return float4(a + b + c, d + e + f, g + h + k + m, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
