// Two-sided alpha-tested foliage in ps_3_0: clip() on texture alpha, a dithered distance fade with VPOS and
// discard, VFACE to light back faces with a flipped normal, [flatten], CullMode = None.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_world = float3(0.3, 1.0, 0.2);
float3 light_color = float3(1.0, 0.97, 0.9);
float3 translucency_color < string UIWidget = "Color"; > = float3(0.35, 0.5, 0.1);
float alpha_threshold < float UIMin = 0; float UIMax = 1; > = 0.5;
float fade_start < string UIName = "Fade out from"; > = 50.0;
float fade_end < string UIName = "Gone at"; > = 60.0;

texture leaf_map;
sampler2D leaf_sampler = sampler_state {
   Texture = <leaf_map>;
   MinFilter = Linear;
   MagFilter = Linear;
   MipFilter = Linear;
   AddressU = Clamp;
   AddressV = Clamp;
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
   float3 view_world : TEXCOORD2;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
   float3 view_world : TEXCOORD2;
   float2 pos_screen : VPOS;
   float face : VFACE;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float4 albedo = tex2D(leaf_sampler, input.uv_texture);
   clip(albedo.a - alpha_threshold);

   // Screen-door fade: drop a growing share of pixels (4x4 ordered pattern) between fade_start and fade_end.
   float fade = saturate((fade_end - length(input.view_world)) / (fade_end - fade_start));
   float2 cell = fmod(floor(input.pos_screen), 4.0);
   float threshold = frac(dot(cell, float2(0.25, 0.5625)) + 0.03125);
   if (fade <= threshold)
      discard;

   float3 normal_world = normalize(input.normal_world);
   [flatten]
   if (input.face < 0)
      normal_world = -normal_world;   // back face: light the other side of the leaf

   float3 light_dir_world = normalize(light_world);
   float n_dot_l = dot(normal_world, light_dir_world);
   float3 diffuse = light_color * saturate(n_dot_l);
   float3 translucency = translucency_color * saturate(-n_dot_l);
   return float4(albedo.rgb * (diffuse + translucency), 1);
}

technique foliage
{
   pass p0
   {
      CullMode = None;
      AlphaBlendEnable = FALSE;
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
