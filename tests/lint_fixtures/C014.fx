// C014: a for-init variable used after its loop (fxc's legacy scope); a hoisted declaration is fine.
float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   return pos_object;
}

float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   float sum = 0;
   for (int i = 0; i < 4; i++) { sum += uv_texture.x; }   // expect: C014
   int j;
   for (j = 0; j < 4; j++) { sum += uv_texture.y; }
   for (int k = 0; k < 2; k++) { sum *= 0.5; }
   return float4(sum, i, j, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
