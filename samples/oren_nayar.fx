// Oren-Nayar diffuse with van Ouwerkerk's rewrite: the seed's listing verbatim in the pixel shader (only
// the input reads adapted), roughness as an annotated uniform. Its accuracy: docs/design.md.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos_world < string UIName = "Light position"; string Space = "World"; > = float3(0, 10, 10);
float3 eye_pos_world : CAMERAPOSITION;
float3 light_color < string UIWidget = "Color"; > = float3(1, 1, 1);
float3 albedo < string UIWidget = "Color"; > = float3(0.8, 0.8, 0.8);
float roughness < string UIName = "Roughness"; float UIMin = 0; float UIMax = 1; > = 0.5;

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float3 light_world : TEXCOORD1;
   float3 view_world : TEXCOORD2;
};

struct ps_in {
   float3 normal_world : TEXCOORD0;
   float3 light_world : TEXCOORD1;
   float3 view_world : TEXCOORD2;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.light_world = light_pos_world - pos_world.xyz;
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   // Input vectors
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   // Roughness, A and B
   // float roughness = input.roughness;  (roughness is the uniform above)
   float roughness2 = roughness * roughness;
   float2 oren_nayar_fraction = roughness2 / (roughness2 + float2(0.33, 0.09));
   float2 oren_nayar = float2(1, 0) + float2(-0.5, 0.45) * oren_nayar_fraction;
   // Theta and phi
   float2 cos_theta = saturate(float2(dot(normal, light), dot(normal, view)));
   float2 cos_theta2 = cos_theta * cos_theta;
   float sin_theta = sqrt((1-cos_theta2.x) * (1-cos_theta2.y));
   float3 light_plane = normalize(light - cos_theta.x * normal);
   float3 view_plane = normalize(view - cos_theta.y * normal);
   float cos_phi = saturate(dot(light_plane, view_plane));
   // Composition
   float diffuse_oren_nayar = cos_phi * sin_theta / max(cos_theta.x, cos_theta.y);
   float diffuse = cos_theta.x * (oren_nayar.x + oren_nayar.y * diffuse_oren_nayar);
   return float4(albedo * light_color * diffuse, 1);
}

technique oren_nayar_rewrite
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
