// C013: code after return, discard, break or continue.
float pick(float x)
{
   if (x > 0)
   {
      return 1;
      x = 2;                                               // expect: C013
   }
   else
      return 0;
   return 3;                                               // expect: C013
}

float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   float alpha = uv_texture.x;
   if (alpha < 0.5)
   {
      discard;
      alpha = 0;                                           // expect: C013
   }
   for (int i = 0; i < 4; i++)
   {
      if (alpha > 0.9)
         break;
      alpha += 0.1;
      continue;
      alpha -= 0.1;                                        // expect: C013
   }
   return float4(alpha, pick(alpha), 0, 1);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
