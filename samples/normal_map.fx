// Tangent-space normal mapping: TANGENT/BINORMAL inputs, a float3x3 built from three vectors, swizzle
// writes, #if/#elif/#else for the normal-map format, and Blinn-Phong specular in world space.
#define NORMAL_MAP_FORMAT 2   // 1: RGB normal map, 2: two-channel map (x in alpha, y in green)

float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos_world < string UIName = "Light position"; string Space = "World"; >;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_color = float3(1, 1, 1);
float bump_strength < string UIName = "Bump strength"; float UIMin = 0; float UIMax = 2; > = 1.0;
float specular_power < float UIMin = 1; float UIMax = 128; > = 40.0;

texture color_map;
texture normal_map;
sampler2D color_sampler = sampler_state {
   Texture = <color_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
};
sampler2D normal_sampler = sampler_state {
   Texture = <normal_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
   AddressU = Wrap; AddressV = Wrap;
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
   float3 tangent_object : TANGENT;
   float3 binormal_object : BINORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 tangent_world : TEXCOORD1;
   float3 binormal_world : TEXCOORD2;
   float3 normal_world : TEXCOORD3;
   float3 light_world : TEXCOORD4;
   float3 view_world : TEXCOORD5;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 tangent_world : TEXCOORD1;
   float3 binormal_world : TEXCOORD2;
   float3 normal_world : TEXCOORD3;
   float3 light_world : TEXCOORD4;
   float3 view_world : TEXCOORD5;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float3x3 object_to_world3x3 = (float3x3)object_to_world;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.tangent_world = mul(input.tangent_object, object_to_world3x3);
   output.binormal_world = mul(input.binormal_object, object_to_world3x3);
   output.normal_world = mul(input.normal_object, object_to_world3x3);
   output.light_world = light_pos_world - pos_world.xyz;
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float4 normal_sample = tex2D(normal_sampler, input.uv_texture);
   float3 normal_tangent;
#if NORMAL_MAP_FORMAT == 1
   normal_tangent = normal_sample.xyz * 2 - 1;
#elif NORMAL_MAP_FORMAT == 2
   normal_tangent.xy = normal_sample.ag * 2 - 1;
   normal_tangent.z = sqrt(saturate(1 - dot(normal_tangent.xy, normal_tangent.xy)));
#else
#error "unknown NORMAL_MAP_FORMAT"
#endif
   normal_tangent.xy *= bump_strength;

   // Rows are the tangent frame in world space, so mul(v_tangent, tangent_to_world) is in world space.
   float3x3 tangent_to_world = float3x3(normalize(input.tangent_world),
                                        normalize(input.binormal_world),
                                        normalize(input.normal_world));
   float3 normal_world = normalize(mul(normal_tangent, tangent_to_world));
   float3 light_world = normalize(input.light_world);
   float3 view_world = normalize(input.view_world);
   float3 halfway_world = normalize(light_world + view_world);

   float n_dot_l = saturate(dot(normal_world, light_world));
   float specular = n_dot_l > 0 ? pow(saturate(dot(normal_world, halfway_world)), specular_power) : 0;
   float3 albedo = tex2D(color_sampler, input.uv_texture).rgb;
   return float4(light_color * (albedo * n_dot_l + specular), 1);
}

technique normal_mapped
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
