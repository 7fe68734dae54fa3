// Separable Gaussian blur as a full-screen post-process: two passes (horizontal, vertical) chosen by a
// compile-time float2 argument, an [unroll] loop over a static const weight array, tex2Dlod in ps_3_0.
float2 texel_size < string UIName = "1 / render-target size"; > = float2(1.0 / 1280, 1.0 / 720);
float blur_radius < float UIMin = 0; float UIMax = 4; > = 1.5;
float blur_lod = 0;

texture source_map < string RenderTarget = "scene"; >;
sampler2D source_sampler = sampler_state {
   Texture = <source_map>;
   MinFilter = Linear;
   MagFilter = Linear;
   MipFilter = Point;
   AddressU = Clamp;
   AddressV = Clamp;
};

// 9-tap Gaussian: the centre and four taps on each side.
static const float blur_weights[5] = { 0.2270270270, 0.1945945946, 0.1216216216, 0.0540540541, 0.0162162162 };

struct vs_in {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
};

// The quad arrives in clip space; shift by half a texel so texel centres meet pixel centres in D3D9.
vs_out vs_fullscreen(vs_in input)
{
   vs_out output;
   output.pos_clip = input.pos_clip;
   output.uv_texture = input.uv_texture + 0.5 * texel_size;
   return output;
}

float4 ps_blur(ps_in input, uniform float2 direction) : COLOR
{
   float4 color = tex2Dlod(source_sampler, float4(input.uv_texture, 0, blur_lod)) * blur_weights[0];
   [unroll]
   for (int i = 1; i < 5; ++i) {
      float2 offset_texture = direction * texel_size * ((float)i * blur_radius);
      color += tex2Dlod(source_sampler, float4(input.uv_texture + offset_texture, 0, blur_lod)) * blur_weights[i];
      color += tex2Dlod(source_sampler, float4(input.uv_texture - offset_texture, 0, blur_lod)) * blur_weights[i];
   }
   return color;
}

technique gaussian_blur < string Script = "Technique=gaussian_blur;"; >
{
   pass horizontal < string RenderTarget = "blur_temp"; >
   {
      ZEnable = FALSE;
      ZWriteEnable = FALSE;
      CullMode = None;
      AlphaBlendEnable = FALSE;
      VertexShader = compile vs_3_0 vs_fullscreen();
      PixelShader = compile ps_3_0 ps_blur(float2(1, 0));
   }
   pass vertical < string RenderTarget = "backbuffer"; >
   {
      ZEnable = FALSE;
      ZWriteEnable = FALSE;
      CullMode = None;
      AlphaBlendEnable = FALSE;
      VertexShader = compile vs_3_0 vs_fullscreen();
      PixelShader = compile ps_3_0 ps_blur(float2(0, 1));
   }
}
