// Textured, lit surface: texture2D and sampler_state blocks with filters, anisotropy and addressing,
// tex2D, and preprocessor variants (#define, #ifdef, #if defined(), #ifndef/#error) for a detail map.
#define USE_DETAIL_MAP
#define DETAIL_SCALE 8.0

#ifndef DETAIL_SCALE
#error "DETAIL_SCALE must be defined"
#endif

uniform float4x4 object_to_clip : WORLDVIEWPROJECTION;
uniform float4x4 object_to_world : WORLD;

float3 light_world < string UIName = "Direction to light"; string Space = "World"; > = { 0.3, 1.0, 0.2 };
float3 light_color < string UIWidget = "Color"; > = { 1.0, 0.95, 0.9 };
float3 ambient_color < string UIWidget = "Color"; > = { 0.15, 0.15, 0.2 };

texture2D diffuse_map < string ResourceName = "default_color.dds"; >;
sampler2D diffuse_sampler = sampler_state {
   Texture = <diffuse_map>;
   MinFilter = Anisotropic;
   MagFilter = Linear;
   MipFilter = Linear;
   MaxAnisotropy = 8;
   AddressU = Wrap;
   AddressV = Wrap;
};

#ifdef USE_DETAIL_MAP
texture detail_map < string ResourceName = "detail_grey.dds"; >;
sampler detail_sampler = sampler_state {
   Texture = <detail_map>;
   MinFilter = Linear;
   MagFilter = Linear;
   MipFilter = Point;
   AddressU = Mirror;
   AddressV = Mirror;
};
#endif

struct vs_in {
   float4 pos_object : POSITION;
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

vs_out vs_main(vs_in input)
{
   vs_out output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float4 albedo = tex2D(diffuse_sampler, input.uv_texture);
#if defined(USE_DETAIL_MAP)
   // Detail maps are authored around mid-grey: 0.5 leaves the base colour unchanged.
   albedo.rgb *= 2.0 * tex2D(detail_sampler, input.uv_texture * DETAIL_SCALE).rgb;
#endif
   float3 normal_world = normalize(input.normal_world);
   float n_dot_l = saturate(dot(normal_world, normalize(light_world)));
   float3 lighting = ambient_color + light_color * n_dot_l;
   return float4(albedo.rgb * lighting, albedo.a);
}

technique textured
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main();
   }
}
