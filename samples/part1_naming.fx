// Seed Part 1's unconventional names (wvp, world, pos, IN/OUT, lightDir, no space suffixes): valid HLSL
// on which a naming linter must report findings. seed/part2_white.fx has the conventional spelling.
float4x4 wvp : WORLDVIEWPROJECTION;
float4x4 world : WORLD;
float3 lightDir = float3(0.0, 1.0, 0.0);

struct VS_INPUT {
   float4 pos : POSITION;
   float3 normal : NORMAL;
};

struct VS_OUTPUT {
   float4 pos : POSITION;
   float3 normal : TEXCOORD0;
};

VS_OUTPUT vs_main(VS_INPUT IN)
{
   VS_OUTPUT OUT;
   OUT.pos = mul(IN.pos, wvp);
   OUT.normal = mul(IN.normal, (float3x3)world);
   return OUT;
}

float4 ps_main(float3 normal : TEXCOORD0) : COLOR
{
   float d = saturate(dot(normalize(normal), lightDir));
   return float4(d, d, d, 1.f);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main();
   }
}
