// Diffuse BRDF formulations that share one pixel-shader input signature, for `fxtool bench` and
// `fxtool stress`: normal, direction to light and direction to eye (world space, TEXCOORD0..2), and the
// uniforms `roughness` and `albedo`. Every entry returns float4(albedo * diffuse, 1) where `diffuse` is
// cos(theta_i) * (the model's BRDF times pi / albedo), i.e. the quantity the seed's listing calls `diffuse`.
// Formulas: docs/design.md (Oren-Nayar); Fujii 2012 ("A tiny improvement of Oren-Nayar reflectance model");
// Portsmouth et al., JCGT 2025 ("EON: A practical energy-preserving rough diffuse BRDF").

// 1: Application inputs
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_pos_world : LIGHT_POS;
float3 eye_pos_world : CAMERA_POS;
float roughness = 0.5;
float3 albedo = float3(0.8, 0.8, 0.8);

static const float PI = 3.14159265358979;

// 2: Structures
struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct ps_in {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float3 light_world : TEXCOORD1;
   float3 view_world : TEXCOORD2;
};

// 3: Vertex Shaders
ps_in vs_main(vs_in input) {
   ps_in output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.light_world = light_pos_world - pos_world.xyz;
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

// 4: Pixel Shaders

// Qualitative Oren-Nayar (1994) in angle form: acos for the zenith angles, sin and tan of alpha/beta.
// Exact reference: ps_on_dot (the same model; evaluate it in float64).
float4 ps_on_angle(ps_in input) : COLOR {
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   float theta_i = acos(dot(normal, light));
   float theta_r = acos(dot(normal, view));
   // cos(phi_i - phi_r) from the projections of both directions onto the tangent plane
   float3 light_plane = normalize(light - dot(normal, light) * normal);
   float3 view_plane = normalize(view - dot(normal, view) * normal);
   float cos_phi_diff = dot(light_plane, view_plane);
   float alpha = max(theta_i, theta_r);
   float beta = min(theta_i, theta_r);
   float sigma2 = roughness * roughness;
   float a = 1 - 0.5 * sigma2 / (sigma2 + 0.33);
   float b = 0.45 * sigma2 / (sigma2 + 0.09);
   float diffuse = saturate(dot(normal, light)) * (a + b * max(0, cos_phi_diff) * sin(alpha) * tan(beta));
   return float4(albedo * diffuse, 1);
}

// Qualitative Oren-Nayar, van Ouwerkerk's rewrite: the seed's listing verbatim, except that the three
// input vectors are read from this signature's fields and `roughness` is the uniform (the listing's
// `float roughness = input.roughness;` line is dropped). Exact reference: ps_on_dot.
float4 ps_on_rewrite(ps_in input) : COLOR {
   // Input vectors
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   // Roughness, A and B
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
   return float4(albedo * diffuse, 1);
}

// normalize() that returns 0 for zero, denormal or overflowing vectors instead of NaN.
float3 safe_normalize(float3 v) {
   return v * rsqrt(max(dot(v, v), 1e-30));
}

// Qualitative Oren-Nayar, dot form (as in OSL/MaterialX): max(0, l.v - (n.l)(n.v)) / max(n.l, n.v),
// guarded so that no input divides by zero or takes a NaN (zero vectors, both directions grazing,
// huge roughness). This entry is the exact reference of the qualitative model (evaluate it in float64).
float4 ps_on_dot(ps_in input) : COLOR {
   float3 normal = safe_normalize(input.normal_world);
   float3 light = safe_normalize(input.light_world);
   float3 view = safe_normalize(input.view_world);
   float n_dot_l = saturate(dot(normal, light));
   float n_dot_v = saturate(dot(normal, view));
   float s = dot(light, view) - n_dot_l * n_dot_v;
   float t = max(max(n_dot_l, n_dot_v), 1e-7);
   float sigma = min(roughness, 1e3);  // clamp before squaring: 1e20^2 overflows float32
   float sigma2 = sigma * sigma;
   float a = 1 - 0.5 * sigma2 / (sigma2 + 0.33);
   float b = 0.45 * sigma2 / (sigma2 + 0.09);
   float diffuse = n_dot_l * (a + b * max(0, s) / t);
   return float4(albedo * diffuse, 1);
}

// Fujii's improved Oren-Nayar (2012), as published: keeps negative s, t = s > 0 ? max(n.l, n.v) : 1,
// A = 1 / (1 + (pi/2 - 2/3) sigma), B = sigma A (times pi, as every entry here).
// Exact reference: itself in float64.
float4 ps_on_fujii(ps_in input) : COLOR {
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   float n_dot_l = saturate(dot(normal, light));
   float n_dot_v = saturate(dot(normal, view));
   float s = dot(light, view) - n_dot_l * n_dot_v;
   float t = s > 0 ? max(n_dot_l, n_dot_v) : 1;
   float a = 1 / (1 + (PI / 2 - 2.0 / 3.0) * roughness);
   float b = roughness * a;
   float diffuse = n_dot_l * (a + b * s / t);
   return float4(albedo * diffuse, 1);
}

// EON: FON directional albedo, exact (analytic) form, as published (divides by mu).
float eon_albedo_exact(float mu, float r) {
   float a_fon = 1 / (1 + (0.5 - 2 / (3 * PI)) * r);
   float b_fon = r * a_fon;
   float si = sqrt(1 - mu * mu);
   float g = si * (acos(mu) - si * mu) + (2.0 / 3.0) * ((si / mu) * (1 - si * si * si) - si);
   return a_fon + (b_fon / PI) * g;
}

// EON: FON directional albedo, the paper's polynomial approximation.
float eon_albedo_approx(float mu, float r) {
   float mu_comp = 1 - mu;
   float g_over_pi = mu_comp * (0.0571085289 + mu_comp * (0.491881867 + mu_comp * (-0.332181442
                     + mu_comp * 0.0714429953)));
   return (1 + r * g_over_pi) / (1 + (0.5 - 2 / (3 * PI)) * r);
}

// EON: single scattering (FON) plus the multiple-scattering lobe; `exact` picks the albedo form.
float3 eon_diffuse(float3 normal, float3 light, float3 view, bool exact) {
   float mu_i = saturate(dot(normal, light));
   float mu_o = saturate(dot(normal, view));
   float s = dot(light, view) - mu_i * mu_o;
   float s_over_t = s > 0 ? s / max(mu_i, mu_o) : s;
   float a_fon = 1 / (1 + (0.5 - 2 / (3 * PI)) * roughness);
   float3 f_ss = albedo * a_fon * (1 + roughness * s_over_t);
   float e_o = exact ? eon_albedo_exact(mu_o, roughness) : eon_albedo_approx(mu_o, roughness);
   float e_i = exact ? eon_albedo_exact(mu_i, roughness) : eon_albedo_approx(mu_i, roughness);
   float e_avg = a_fon * (1 + (2.0 / 3.0 - 28 / (15 * PI)) * roughness);
   float3 albedo_ms = albedo * albedo * e_avg / (1 - albedo * (1 - e_avg));
   float3 f_ms = albedo_ms * max(1e-7, 1 - e_o) * max(1e-7, 1 - e_i) / max(1e-7, 1 - e_avg);
   return mu_i * (f_ss + f_ms);
}

// Energy-preserving Oren-Nayar (EON) with the exact FON albedo. Exact reference: itself in float64.
float4 ps_eon_exact(ps_in input) : COLOR {
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   return float4(eon_diffuse(normal, light, view, true), 1);
}

// EON with the polynomial approximation of the FON albedo. Exact reference: ps_eon_exact in float64.
float4 ps_eon_approx(ps_in input) : COLOR {
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   float3 view = normalize(input.view_world);
   return float4(eon_diffuse(normal, light, view, false), 1);
}

// Lambert, the floor of cost: diffuse = saturate(n.l). Exact reference: itself in float64.
float4 ps_lambert(ps_in input) : COLOR {
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   return float4(albedo * saturate(dot(normal, light)), 1);
}

// 5: Techniques (one per formulation, so every entry is reachable from a pass)
technique on_angle { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_on_angle(); } }
technique on_rewrite { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_on_rewrite(); } }
technique on_dot { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_on_dot(); } }
technique on_fujii { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_on_fujii(); } }
technique eon_exact { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_eon_exact(); } }
technique eon_approx { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_eon_approx(); } }
technique lambert { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_lambert(); } }
