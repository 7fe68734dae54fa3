// Matrix-palette skinning: a float4x3 bone array pinned with register(), BLENDINDICES decoded with
// D3DCOLORtoUBYTE4, BLENDWEIGHT with an implied last weight, an [unroll] loop over a compile-time
// bone count, and one technique per bone count.
#define MAX_BONES 26

float4x3 bones[MAX_BONES] : register(c20);
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 object_to_world : WORLD;
float3 light_world = float3(0.0, 0.7, 0.7);
float3 light_color = float3(1.0, 1.0, 1.0);
float3 ambient_color = float3(0.2, 0.2, 0.25);

texture skin_map;
sampler2D skin_sampler = sampler_state {
   Texture = <skin_map>;
   MinFilter = Linear;
   MagFilter = Linear;
   MipFilter = Linear;
   AddressU = Clamp;
   AddressV = Clamp;
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 blend_weights : BLENDWEIGHT;
   float4 blend_indices : BLENDINDICES;
   float3 normal_object : NORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

vs_out vs_skin(vs_in input, uniform int bone_count)
{
   vs_out output;
   // The indices arrive as a D3DCOLOR (BGRA bytes).
   int4 indices = D3DCOLORtoUBYTE4(input.blend_indices);
   float3 pos_object = 0;
   float3 normal_object = 0;
   float last_weight = 1.0;
   [unroll]
   for (int i = 0; i < bone_count - 1; i++) {
      float weight = input.blend_weights[i];
      last_weight -= weight;
      pos_object += mul(input.pos_object, bones[indices[i]]) * weight;
      normal_object += mul(input.normal_object, (float3x3)bones[indices[i]]) * weight;
   }
   pos_object += mul(input.pos_object, bones[indices[bone_count - 1]]) * last_weight;
   normal_object += mul(input.normal_object, (float3x3)bones[indices[bone_count - 1]]) * last_weight;

   output.pos_clip = mul(float4(pos_object, 1), object_to_clip);
   output.normal_world = mul(normal_object, (float3x3)object_to_world);
   output.uv_texture = input.uv_texture;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float n_dot_l = saturate(dot(normal_world, normalize(light_world)));
   float4 albedo = tex2D(skin_sampler, input.uv_texture);
   return float4(albedo.rgb * (ambient_color + light_color * n_dot_l), albedo.a);
}

technique skinned_2_bones
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_skin(2);
      PixelShader = compile ps_2_0 ps_main();
   }
}

technique skinned_4_bones
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_skin(4);
      PixelShader = compile ps_2_0 ps_main();
   }
}
