// H001: normalize of a vector whose length the range analysis shows can be 0.
float4 ps_main(float3 normal_in : TEXCOORD0, float3 light_in : TEXCOORD1, float3 view_in : TEXCOORD2) : COLOR
{
   float3 n = normalize(normal_in);
   float3 l = normalize(light_in);
   float3 v = normalize(view_in);
   float3 light_plane = normalize(l - n * dot(n, l));              // expect: H001
   float2 cos_theta = saturate(float2(dot(n, l), dot(n, v)));
   float3 view_plane = normalize(v - cos_theta.y * n);             // expect: H001
   float3 halfway = normalize(l + v);                              // expect: H001
   float3 offset = normalize(n * 0.5 + float3(2, 0, 0));
   float3 unknown = normalize(cross(normal_in, light_in));
   float3 shifted = normalize(l - n * 0.5);
   float3 scaled = normalize(l * saturate(view_in.x));             // expect: H001
   return float4(light_plane + view_plane + halfway + offset + unknown + shifted + scaled, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
