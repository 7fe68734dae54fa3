// C100: suppressions that suppress nothing (run with C003 and C100 enabled).
float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   float unused_a = 1;   // noqa: C003
   float unused_b = 2;   // noqa
   float c = 3;   // noqa: C003                                expect: C100
   float d = 4;   // noqa                                      expect: C100
   float unused_e = 5;   // noqa: C003, N001                   expect: C100
   float unused_f = 6;                                         // expect: C003
   return float4(uv_texture, c, d);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
