// C002: functions no technique pass reaches (forward declarations count as the same function).
float helper_used(float x);

float helper_unused(float x)                               // expect: C002
{
   return x;
}

float helper_only_from_dead(float x)                       // expect: C002
{
   return x * 3;
}

float helper_dead(float x)                                 // expect: C002
{
   return helper_only_from_dead(x);
}

float4 ps_main() : COLOR
{
   return float4(helper_used(0.5), 0, 0, 1);
}

float4 ps_unbound() : COLOR                                // expect: C002
{
   return float4(1, 0, 0, 1);
}

float helper_used(float x)
{
   return x * 2;
}

technique main
{
   pass p0
   {
      PixelShader = compile ps_3_0 ps_main();
   }
}
