// Colour grading post-process: a float3x4 affine colour matrix, a texture3D / sampler3D LUT variant,
// literal forms (1.f, 0.5h, 1e-3, 0x1F, 3u, true), uint and half, a forward declaration, overloads.
#include "common.fxh"

float3x4 color_matrix < string UIName = "Colour matrix (rows: r, g, b; last column: offset)"; > = {
   1.05f, -0.03f, -0.02f, 0.01f,
  -0.02f,  1.02f,  0.00f, 0.00f,
  -0.01f, -0.04f,  1.05f, 0.02f
};
float saturation < float UIMin = 0; float UIMax = 2; > = 1.1;
float exposure = 1.f;
static const uint posterize_levels = 0x1F;
static const half vignette_strength = 0.5h;
static const float epsilon = 1e-3;
static const bool use_vignette = true;

texture scene_map;
texture lut_map < string ResourceType = "3D"; >;
sampler2D scene_sampler = sampler_state {
   Texture = <scene_map>; MinFilter = Point; MagFilter = Point; MipFilter = None; AddressU = Clamp; AddressV = Clamp;
};
sampler3D lut_sampler = sampler_state {
   Texture = <lut_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = None;
   AddressU = Clamp; AddressV = Clamp; AddressW = Clamp;
};

// Defined at the end of the file.
float3 tone_map(float3 color);

// Overloads: grade a colour, or a colour with alpha (alpha passes through).
float3 grade(float3 color)
{
   float3 graded = mul(color_matrix, float4(color * exposure, 1));
   return lerp(luminance(graded).xxx, graded, saturation);
}

float4 grade(float4 color)
{
   return float4(grade(color.rgb), color.a);
}

// The texture coordinate goes through unchanged as an inout parameter.
float4 vs_fullscreen(float4 pos_clip : POSITION, inout float2 uv_texture : TEXCOORD0) : POSITION
{
   return pos_clip;
}

float4 ps_main(float2 uv_texture : TEXCOORD0, uniform bool use_lut) : COLOR
{
   float4 color = grade(tex2D(scene_sampler, uv_texture));
   float3 mapped = tone_map(color.rgb);
   if (use_lut) {
      mapped = tex3D(lut_sampler, saturate(mapped)).rgb;
   } else {
      // Posterize each of the three channels to 0x1F steps.
      [unroll]
      for (uint channel = 0; channel < 3u; ++channel)
         mapped[channel] = floor(mapped[channel] * posterize_levels + 0.5f) / posterize_levels;
   }
   if (use_vignette) {
      float2 from_center_texture = uv_texture - 0.5;
      mapped *= 1 - vignette_strength * dot(from_center_texture, from_center_texture) * 2;
   }
   return float4(mapped, color.a);
}

// Reinhard on luminance, guarded against division by zero on black input.
float3 tone_map(float3 color)
{
   float luma = max(luminance(color), 0);
   float mapped_luma = luma / (1 + luma);
   return color * (mapped_luma / max(luma, epsilon));
}

technique grade_posterize
{
   pass p0
   {
      ZEnable = false;
      VertexShader = compile vs_3_0 vs_fullscreen();
      PixelShader = compile ps_3_0 ps_main(false);
   }
}

technique grade_lut
{
   pass p0
   {
      ZEnable = false;
      VertexShader = compile vs_3_0 vs_fullscreen();
      PixelShader = compile ps_3_0 ps_main(true);
   }
}
