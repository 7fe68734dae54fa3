// Point lights with the shared header (#include "common.fxh": macros with arguments, helpers), compile-time
// arguments binding uniform parameters (compile vs_2_0 vs_main(1, true)), and a per-pixel ps_3_0 light
// loop with [loop], for, break and continue.
#include "common.fxh"

#define MAX_LIGHTS 4

float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_pos_world[MAX_LIGHTS];
float3 light_color[MAX_LIGHTS];
float light_radius[MAX_LIGHTS];
int light_count_active < string UIName = "Active lights"; int UIMin = 0; int UIMax = MAX_LIGHTS; > = 2;
float3 albedo < string UIWidget = "Color"; > = float3(0.8, 0.8, 0.8);
float specular_power = 32;

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out_gouraud {
   float4 pos_clip : POSITION;
   float4 diffuse : COLOR0;
   float4 specular : COLOR1;
};

vs_out_gouraud vs_main(vs_in input, uniform int light_count, uniform bool use_specular)
{
   vs_out_gouraud output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   float3 normal_world = normalize(mul(input.normal_object, (float3x3)object_to_world));
   float3 view_world = normalize(eye_pos_world - pos_world.xyz);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.diffuse = float4(ambient_color, 1);
   output.specular = 0;
   for (int i = 0; i < light_count; i++) {
      float3 light_world = light_pos_world[i] - pos_world.xyz;
      float falloff = distance_falloff(length(light_world), light_radius[i]);
      light_world = normalize(light_world);
      output.diffuse.rgb += light_color[i] * (SATURATE_DOT(normal_world, light_world) * falloff);
      if (use_specular) {
         float specular = blinn_phong(normal_world, light_world, view_world, specular_power);
         output.specular.rgb += light_color[i] * (specular * falloff);
      }
   }
   return output;
}

float4 ps_gouraud(float4 diffuse : COLOR0, float4 specular : COLOR1) : COLOR
{
   return float4(albedo * diffuse.rgb + specular.rgb, 1);
}

struct vs_out {
   float4 pos_clip : POSITION;
   float3 pos_world : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

struct ps_in {
   float3 pos_world : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

vs_out vs_per_pixel(vs_in input)
{
   vs_out output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.pos_world = mul(input.pos_object, object_to_world).xyz;
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   return output;
}

float4 ps_per_pixel(ps_in input) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 view_world = normalize(eye_pos_world - input.pos_world);
   float3 color = ambient_color * albedo;
   [loop]
   for (int i = 0; i < MAX_LIGHTS; i++) {
      if (i >= light_count_active) break;
      float3 light_world = light_pos_world[i] - input.pos_world;
      float dist = length(light_world);
      if (dist >= light_radius[i]) continue;   // out of range: nothing to add
      light_world /= dist;
      float falloff = distance_falloff(dist, light_radius[i]);
      float specular = blinn_phong(normal_world, light_world, view_world, specular_power);
      color += light_color[i] * (albedo * SATURATE_DOT(normal_world, light_world) + specular) * falloff;
   }
   return float4(color, 1);
}

technique vertex_lit_1 < string Description = "One light, specular, vs_2_0"; >
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main(1, true);
      PixelShader = compile ps_2_0 ps_gouraud();
   }
}

technique vertex_lit_4_diffuse
{
   pass p0
   {
      VertexShader = compile vs_2_0 vs_main(4, false);
      PixelShader = compile ps_2_0 ps_gouraud();
   }
}

technique pixel_lit
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_per_pixel();
      PixelShader = compile ps_3_0 ps_per_pixel();
   }
}
