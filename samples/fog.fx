// Fog two ways: fixed-function fog fed by a vs_2_0 FOG output (FogEnable, FogColor states), and per-pixel
// linear / exp / exp2 fog passed through TEXCOORD and chosen by a compile-time int argument.
float4x4 object_to_world : WORLD;
float4x4 object_to_view : WORLDVIEW;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 light_world = float3(0.2, 1.0, 0.3);
float3 albedo = float3(0.7, 0.6, 0.5);
float3 fog_color < string UIWidget = "Color"; > = float3(0.5, 0.55, 0.6);
float fog_start < string UIName = "Fog start"; > = 10.0;
float fog_end < string UIName = "Fog end"; > = 100.0;
float fog_density < float UIMin = 0; float UIMax = 0.2; > = 0.03;

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out_fixed {
   float4 pos_clip : POSITION;
   float4 color : COLOR0;
   float fog : FOG;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float depth_view : TEXCOORD1;
};

struct ps_in {
   float3 normal_world : TEXCOORD0;
   float depth_view : TEXCOORD1;
};

// Fixed-function fog: the pipeline blends with FogColor by the FOG output (1 = no fog).
vs_out_fixed vs_fixed_fog(vs_in input)
{
   vs_out_fixed output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   float3 normal_world = normalize(mul(input.normal_object, (float3x3)object_to_world));
   output.color = float4(albedo * saturate(dot(normal_world, normalize(light_world))), 1);
   float depth_view = mul(input.pos_object, object_to_view).z;
   output.fog = saturate((fog_end - depth_view) / (fog_end - fog_start));
   return output;
}

float4 ps_vertex_color(float4 color : COLOR0) : COLOR
{
   return color;
}

vs_out vs_pixel_fog(vs_in input)
{
   vs_out output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.depth_view = mul(input.pos_object, object_to_view).z;
   return output;
}

float4 ps_pixel_fog(ps_in input, uniform int fog_mode) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 color = albedo * saturate(dot(normal_world, normalize(light_world)));
   float visibility;
   if (fog_mode == 0) {
      visibility = (fog_end - input.depth_view) / (fog_end - fog_start);
   } else if (fog_mode == 1) {
      visibility = exp(-fog_density * input.depth_view);
   } else {
      float fog_amount = fog_density * input.depth_view;
      visibility = exp(-fog_amount * fog_amount);
   }
   return float4(lerp(fog_color, color, saturate(visibility)), 1);
}

technique fog_fixed_function
{
   pass p0
   {
      FogEnable = TRUE;
      FogColor = 0x00808C99;
      FogTableMode = None;
      FogVertexMode = None;
      VertexShader = compile vs_2_0 vs_fixed_fog();
      PixelShader = compile ps_2_0 ps_vertex_color();
   }
}

technique fog_linear
{
   pass p0
   {
      FogEnable = FALSE;
      VertexShader = compile vs_3_0 vs_pixel_fog();
      PixelShader = compile ps_3_0 ps_pixel_fog(0);
   }
}

technique fog_exp
{
   pass p0
   {
      FogEnable = FALSE;
      VertexShader = compile vs_3_0 vs_pixel_fog();
      PixelShader = compile ps_3_0 ps_pixel_fog(1);
   }
}

technique fog_exp2
{
   pass p0
   {
      FogEnable = FALSE;
      VertexShader = compile vs_3_0 vs_pixel_fog();
      PixelShader = compile ps_3_0 ps_pixel_fog(2);
   }
}
