// S003: arithmetic mixing two spaces.
float3 light_pos_world;
float3 light_view;

float4 ps_main(float3 pos_world : TEXCOORD0, float3 pos_view : TEXCOORD1, float3 normal_world : TEXCOORD2,
               float3 normal_view : TEXCOORD3) : COLOR
{
   float3 d = pos_world - pos_view;                                // expect: S003
   float3 to_light_world = light_pos_world - pos_world;
   float x = dot(normal_world, light_view);                        // expect: S003
   float y = dot(normal_world, normalize(to_light_world));
   float3 f = normal_world;
   f += light_view;                                                // expect: S003
   float3 h = lerp(normal_world, normal_view, 0.5);                // expect: S003
   float3 k = pos_world * 0.5 + 0.5;
   float3 m = x > 0 ? normal_world : normal_view;                  // expect: S003
   return float4(d + f + h + k + m + x + y, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
