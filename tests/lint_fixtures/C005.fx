// C005: reads of a variable no assignment can have reached yet.
float3 light_color;

void make(out float value, out float other)
{
   float t = value;                                        // expect: C005
   value = 1;
   other = value + t;
}

float4 ps_main(float3 normal_world : TEXCOORD0, float3 light_world : TEXCOORD1) : COLOR
{
   float3 result;
   result *= saturate(dot(normal_world, light_world));     // expect: C005
   float3 fine = light_color;
   fine *= 2;
   float x;
   if (normal_world.x > 0)
      x = 1;
   float y;
   for (int k = 0; k < 2; k++)
   {
      if (k > 0)
         fine += y;
      y = k;
   }
   float z;
   float w = z + 1;                                        // expect: C005
   float u;
   float v = (u = 2) + u;
   float a;
   float b;
   make(a, b);
   float partial_value;
   float4 partial;
   partial.xy = float2(1, 2);
   partial_value = partial.x;
   return float4(result + fine + x + w + v + a + b + partial_value, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
