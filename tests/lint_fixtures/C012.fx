// C012: locals and parameters that hide a global or an enclosing variable.
float3 light_world;
float strength;

float scale(float strength)                                // expect: C012
{
   return strength * 2;
}

float4 ps_main(float3 normal_world : TEXCOORD0) : COLOR
{
   float3 light_world = normalize(normal_world);           // expect: C012
   float sum = 0;
   for (int i = 0; i < 2; i++)
   {
      float sum = i;                                       // expect: C012
      light_world += sum;
   }
   for (int i = 0; i < 2; i++)
      light_world += i;
   if (sum > 0)
   {
      float inner = 1;
      light_world += inner;
   }
   {
      float inner = 2;
      light_world += inner;
   }
   return float4(light_world * scale(sum), 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
