// Shared header for the samples: an include guard, #define constants and macros with arguments,
// a `shared` effect-pool parameter, overloaded and inline helper functions.
#ifndef COMMON_FXH
#define COMMON_FXH

#define PI 3.14159265
#define SATURATE_DOT(a, b) saturate(dot(a, b))
#define SQUARE(x) ((x) * (x))

// Rec. 709 luma weights.
static const float3 LUMA_WEIGHTS = float3(0.2126, 0.7152, 0.0722);

// Shared between every effect of an effect pool.
shared float3 ambient_color : AMBIENT < string UIName = "Ambient colour"; > = float3(0.05, 0.05, 0.08);

inline float luminance(float3 color)
{
   return dot(color, LUMA_WEIGHTS);
}

inline float luminance(float4 color)
{
   return luminance(color.rgb);
}

// Smooth window that reaches 0 at the light radius.
float distance_falloff(float dist, float radius)
{
   float window = saturate(1 - SQUARE(dist / radius));
   return window * window;
}

float blinn_phong(float3 normal_world, float3 light_world, float3 view_world, float power)
{
   float3 halfway_world = normalize(light_world + view_world);
   float n_dot_h = SATURATE_DOT(normal_world, halfway_world);
   return dot(normal_world, light_world) > 0 ? pow(n_dot_h, power) : 0;
}

float3 fresnel_schlick(float3 reflectance_0, float cos_theta)
{
   return reflectance_0 + (1 - reflectance_0) * pow(saturate(1 - cos_theta), 5);
}

#endif // COMMON_FXH
