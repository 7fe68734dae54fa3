// Oren-Nayar diffuse in the textbook angle form (acos, sin, tan, cosine of the azimuth difference from
// projected vectors), with the same interface as oren_nayar.fx: the reference the rewrite is compared to.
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
   // A and B
   float roughness2 = roughness * roughness;
   float A = 1 - 0.5 * roughness2 / (roughness2 + 0.33);
   float B = 0.45 * roughness2 / (roughness2 + 0.09);
   // Zenith angles, and the cosine of the azimuth difference from the vectors projected on the surface
   float cos_theta_i = saturate(dot(normal, light));
   float cos_theta_r = saturate(dot(normal, view));
   float theta_i = acos(cos_theta_i);
   float theta_r = acos(cos_theta_r);
   float3 light_plane = normalize(light - cos_theta_i * normal);
   float3 view_plane = normalize(view - cos_theta_r * normal);
   float cos_phi_diff = dot(light_plane, view_plane);
   // alpha = max(theta_i, theta_r), beta = min(theta_i, theta_r)
   float alpha = max(theta_i, theta_r);
   float beta = min(theta_i, theta_r);
   float diffuse = cos_theta_i * (A + B * max(0, cos_phi_diff) * sin(alpha) * tan(beta));
   return float4(albedo * light_color * diffuse, 1);
}

technique oren_nayar_angle
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
