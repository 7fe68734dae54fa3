// Screen-door fade for LOD transitions in ps_3_0: VPOS pixel coordinates, interleaved gradient noise with
// frac and dot, clip() against the fade level, and an #ifdef-guarded technique with the inverted pattern.
#define CROSS_FADE_INVERT

float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_world = float3(0.2, 1.0, 0.4);
float3 albedo < string UIWidget = "Color"; > = float3(0.55, 0.6, 0.5);
float fade_level < string UIName = "Visible fraction"; float UIMin = 0; float UIMax = 1; > = 1.0;

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
};

struct ps_in {
   float3 normal_world : TEXCOORD0;
   float2 pos_screen : VPOS;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   return output;
}

// Jimenez's interleaved gradient noise: a well-spread threshold in [0, 1) per pixel.
float dither_threshold(float2 pos_screen)
{
   return frac(52.9829189 * frac(dot(pos_screen, float2(0.06711056, 0.00583715))));
}

float4 ps_main(ps_in input, uniform bool invert) : COLOR
{
   float threshold = dither_threshold(input.pos_screen);
   if (invert)
      threshold = 1 - threshold;
   clip(fade_level - threshold);
   float3 normal_world = normalize(input.normal_world);
   float n_dot_l = saturate(dot(normal_world, normalize(light_world)));
   return float4(albedo * (0.3 + 0.7 * n_dot_l), 1);
}

technique lod_fade < string Comment = "the incoming level of detail"; >
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main(false);
   }
}

#ifdef CROSS_FADE_INVERT
// With fade_level = 1 - the incoming one's, this draws exactly the pixels the incoming level leaves out.
technique lod_fade_inverted
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main(true);
   }
}
#endif
