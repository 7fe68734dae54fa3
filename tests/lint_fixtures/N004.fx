// N004: matrices are named <from>_to_<to> (abbreviations and semantic names are N003/N002's).
float4x4 object_to_world : WORLD;
float4x4 shadow_matrix;                         // expect: N004
float4x4 object_to_light_clip;
float4x3 bones[4];                              // expect: N004
float4x3 bone_to_object[4];
float4x4 color_matrix;
float4x4 wvp;
float3 tangent_object;
float3 binormal_object;

float4 vs_main(float4 pos_object : POSITION, float3 normal_object : NORMAL) : POSITION
{
   float3x3 tbn = float3x3(tangent_object, binormal_object, normal_object);   // expect: N004
   float3x3 tangent_to_object = tbn;
   float4 pos_world = mul(pos_object, object_to_world) + mul(pos_object, shadow_matrix)
                      + mul(pos_object, object_to_light_clip) + mul(pos_object, color_matrix)
                      + mul(pos_object, wvp);
   float3 skinned_object = mul(pos_object, bones[0]) + mul(pos_object, bone_to_object[1]);
   return pos_world + float4(mul(skinned_object, tangent_to_object), 0);
}

float4 ps_main() : COLOR
{
   return float4(1, 1, 1, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
