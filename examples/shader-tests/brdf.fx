// The example project's effect (docs/testing.md): Oren-Nayar diffuse (the qualitative model) as a function,
// a pixel shader that lights with it, and a pass that draws it. test_brdf.py tests it in pytest.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos_world = float3(0, 10, 10);
float3 eye_pos_world : CAMERAPOSITION = float3(0, 0, 3);
float3 light_color < string UIWidget = "Color"; > = float3(1, 1, 1);
float3 albedo < string UIWidget = "Color"; > = float3(0.8, 0.6, 0.4);
float roughness < float UIMin = 0; float UIMax = 1; > = 0.5;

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

// a direction's part across `normal`, normalized; 0 where there is none (light along the normal)
float3 across(float3 dir, float3 normal, float cos_theta)
{
   float3 v = dir - cos_theta * normal;
   float len = length(v);
   return len > 1e-6 ? v / len : float3(0, 0, 0);
}

// Oren-Nayar: cos(theta_i) * (A + B * max(0, cos(phi_i - phi_r)) * sin(alpha) * tan(beta)); unit vectors
float oren_nayar(float3 normal, float3 light, float3 view, float sigma)
{
   float sigma2 = sigma * sigma;
   float a = 1 - 0.5 * sigma2 / (sigma2 + 0.33);
   float b = 0.45 * sigma2 / (sigma2 + 0.09);
   float2 cos_theta = saturate(float2(dot(normal, light), dot(normal, view)));
   float sin_sin = sqrt((1 - cos_theta.x * cos_theta.x) * (1 - cos_theta.y * cos_theta.y));
   float cos_phi = saturate(dot(across(light, normal, cos_theta.x), across(view, normal, cos_theta.y)));
   float sin_tan = sin_sin / max(max(cos_theta.x, cos_theta.y), 1e-6);
   return cos_theta.x * (a + b * cos_phi * sin_tan);
}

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

float4 ps_main(float3 normal_world : TEXCOORD0, float3 light_world : TEXCOORD1,
               float3 view_world : TEXCOORD2) : COLOR
{
   float diffuse = oren_nayar(normalize(normal_world), normalize(light_world), normalize(view_world), roughness);
   return float4(albedo * light_color * diffuse, 1);
}

technique lit
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
