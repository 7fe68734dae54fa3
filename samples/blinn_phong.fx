// Blinn-Phong specular two ways in ps_2_0: the lit() intrinsic and an explicit pow(), selected by a
// compile-time bool; gloss from a specular map's alpha, a forward-declared helper.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos_world < string UIName = "Light position"; > = float3(-5, 10, 5);
float3 eye_pos_world : CAMERAPOSITION;
float3 diffuse_color < string UIWidget = "Color"; > = float3(0.6, 0.2, 0.2);
float3 specular_color < string UIWidget = "Color"; > = float3(1, 1, 1);
float3 ambient_color = float3(0.1, 0.1, 0.1);
float specular_power < float UIMin = 1; float UIMax = 256; > = 64;

texture specular_map;
sampler2D specular_sampler = sampler_state {
   Texture = <specular_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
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
   float3 light_world : TEXCOORD2;
   float3 view_world : TEXCOORD3;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
   float3 light_world : TEXCOORD2;
   float3 view_world : TEXCOORD3;
};

// Forward declaration: defined after the pixel shader.
float2 blinn_phong_terms(float n_dot_l, float n_dot_h, float power, bool use_lit_intrinsic);

vs_out vs_main(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.light_world = light_pos_world - pos_world.xyz;
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input, uniform bool use_lit_intrinsic) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 light_world = normalize(input.light_world);
   float3 view_world = normalize(input.view_world);
   float3 halfway_world = normalize(light_world + view_world);
   float4 gloss = tex2D(specular_sampler, input.uv_texture);
   float2 terms = blinn_phong_terms(dot(normal_world, light_world), dot(normal_world, halfway_world),
                                    specular_power * gloss.a, use_lit_intrinsic);
   float3 color = ambient_color + diffuse_color * terms.x + specular_color * gloss.rgb * terms.y;
   return float4(color, 1);
}

// x: diffuse, y: specular. lit() returns (1, max(n.l, 0), n.l > 0 && n.h > 0 ? pow(n.h, m) : 0, 1).
float2 blinn_phong_terms(float n_dot_l, float n_dot_h, float power, bool use_lit_intrinsic)
{
   if (use_lit_intrinsic)
      return lit(n_dot_l, n_dot_h, power).yz;
   float specular = (n_dot_l > 0 && n_dot_h > 0) ? pow(n_dot_h, power) : 0;
   return float2(max(n_dot_l, 0), specular);
}

technique blinn_phong_lit
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main(true);
   }
}

technique blinn_phong_pow
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main();
      PixelShader = compile ps_2_0 ps_main(false);
   }
}
