// H005: pow of a base that can be negative.
float specular_power = 32;

float4 ps_main(float3 normal_in : TEXCOORD0, float3 halfway_in : TEXCOORD1, float x : TEXCOORD2) : COLOR
{
   float3 n = normalize(normal_in);
   float3 h = normalize(halfway_in);
   float a = pow(dot(n, h), specular_power);                        // expect: H005
   float b = pow(saturate(dot(n, h)), specular_power);
   float c = pow(x, 2);
   float d = pow(saturate(x) - 1, 2);                               // expect: H005
   float e = pow(max(dot(n, h), 0), specular_power);
   float n_dot_h = dot(n, h);
   float f = n_dot_h > 0 ? pow(n_dot_h, specular_power) : 0;
   return float4(a + b, c + d, e + f, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
