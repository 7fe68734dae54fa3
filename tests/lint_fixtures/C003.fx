// C003: locals never read.
float4 ps_main(float2 uv_texture : TEXCOORD0) : COLOR
{
   float a = 1;
   float b = 2;                                            // expect: C003
   float c;                                                // expect: C003
   float d;                                                // expect: C003
   d = 3;
   float e;
   e = uv_texture.x;
   float2 f = 0;
   f.x = a;
   float s;
   float k;
   sincos(a, s, k);                                        // s, k are written here and read below
   float unused_cos;                                       // expect: C003
   sincos(a, s, unused_cos);
   return float4(a, e, f.x, s + k);
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
