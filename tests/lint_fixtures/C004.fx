// C004: parameters a helper's body never uses (shader entry signatures are set by the linkage).
float diffuse(float3 normal_world, float3 light_world, float roughness)   // expect: C004
{
   return saturate(dot(normal_world, light_world));
}

void split(float4 color, out float3 rgb, out float alpha, out float spare)   // expect: C004
{
   rgb = color.rgb;
   alpha = color.a;
}

float4 ps_main(float3 normal_world : TEXCOORD0, float3 light_world : TEXCOORD1, float2 uv_texture : TEXCOORD2,
               uniform float unused_bound) : COLOR
{
   float3 rgb;
   float alpha;
   float spare_value;
   split(float4(1, 1, 1, 1), rgb, alpha, spare_value);
   return float4(rgb * diffuse(normal_world, light_world, 0.5), alpha + spare_value);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main(1.0);
   }
}
