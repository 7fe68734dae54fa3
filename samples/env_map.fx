// Environment mapping: textureCUBE / samplerCUBE with AddressW, texCUBE, reflect and refract, mixed by
// Schlick's Fresnel from the shared header.
#include "common.fxh"

float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 eye_pos_world : CAMERAPOSITION;
float refraction_ratio < string UIName = "Eta (air / material)"; float UIMin = 0.5; float UIMax = 1; > = 0.75;
float3 reflectance_0 < string UIWidget = "Color"; > = float3(0.04, 0.04, 0.04);
float3 tint_color = float3(0.9, 0.95, 1.0);

textureCUBE env_map < string ResourceName = "sky_cube.dds"; string ResourceType = "CUBE"; >;
samplerCUBE env_sampler = sampler_state {
   Texture = <env_map>;
   MinFilter = Linear;
   MagFilter = Linear;
   MipFilter = Linear;
   AddressU = Clamp;
   AddressV = Clamp;
   AddressW = Clamp;
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float3 view_world : TEXCOORD1;
};

struct ps_in {
   float3 normal_world : TEXCOORD0;
   float3 view_world : TEXCOORD1;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 view_world = normalize(input.view_world);
   float3 reflected_world = reflect(-view_world, normal_world);
   float3 refracted_world = refract(-view_world, normal_world, refraction_ratio);
   float3 reflection = texCUBE(env_sampler, reflected_world).rgb;
   float3 refraction = texCUBE(env_sampler, refracted_world).rgb * tint_color;
   float3 fresnel = fresnel_schlick(reflectance_0, saturate(dot(normal_world, view_world)));
   return float4(lerp(refraction, reflection, fresnel), 1);
}

technique environment_mapped
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main();
   }
}
