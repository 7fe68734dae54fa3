// Deferred G-buffer fill: multiple render targets (COLOR0, COLOR1) written through a PS output struct,
// typedef, functions with out and inout parameters, a void function, view-space normals and depth.
typedef float3 color3;
typedef float4 gbuffer_texel;

float4x4 object_to_view : WORLDVIEW;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float far_plane < string UIName = "Far plane"; > = 500.0;
color3 albedo_tint < string UIWidget = "Color"; > = color3(1, 1, 1);
float gloss = 0.5;

texture albedo_map;
texture cavity_map;
sampler2D albedo_sampler = sampler_state { Texture = <albedo_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear; };
sampler2D cavity_sampler = sampler_state { Texture = <cavity_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear; };

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_view : TEXCOORD1;
   float depth_view : TEXCOORD2;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_view : TEXCOORD1;
   float depth_view : TEXCOORD2;
};

struct ps_out {
   gbuffer_texel albedo_gloss : COLOR0;
   gbuffer_texel normal_depth : COLOR1;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.normal_view = mul(input.normal_object, (float3x3)object_to_view);
   output.depth_view = mul(input.pos_object, object_to_view).z;
   return output;
}

// Cavity darkens the albedo and removes gloss in crevices.
void apply_cavity(inout color3 albedo, inout float surface_gloss, float cavity)
{
   albedo *= cavity;
   surface_gloss *= cavity * cavity;
}

void encode_gbuffer(color3 albedo, float surface_gloss, float3 normal_view, float depth_view,
                    out gbuffer_texel albedo_gloss, out gbuffer_texel normal_depth)
{
   albedo_gloss = gbuffer_texel(albedo, surface_gloss);
   normal_depth.xyz = normal_view * 0.5 + 0.5;
   normal_depth.w = depth_view / far_plane;
}

ps_out ps_main(ps_in input)
{
   ps_out output;
   color3 albedo = tex2D(albedo_sampler, input.uv_texture).rgb * albedo_tint;
   float surface_gloss = gloss;
   apply_cavity(albedo, surface_gloss, tex2D(cavity_sampler, input.uv_texture).r);
   encode_gbuffer(albedo, surface_gloss, normalize(input.normal_view), input.depth_view,
                  output.albedo_gloss, output.normal_depth);
   return output;
}

technique gbuffer < string RenderTargets = "albedo_gloss:A8R8G8B8, normal_depth:A16B16G16R16F"; >
{
   pass fill
   {
      AlphaBlendEnable = FALSE;
      ZEnable = TRUE;
      ZWriteEnable = TRUE;
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
