// Toon / cel shading: an inverted-hull outline pass (CullMode = CW), banded diffuse with if / else if /
// else under [branch], step and smoothstep, a component-wise ternary on float3, and a tex1D ramp variant.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 world_to_clip : VIEWPROJECTION;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_world < string UIName = "Direction to light"; > = float3(0.4, 0.8, 0.45);
float3 albedo < string UIWidget = "Color"; > = float3(0.9, 0.45, 0.3);
float3 shadow_floor < string UIWidget = "Color"; > = float3(0.12, 0.08, 0.15);
float3 outline_color = float3(0.05, 0.03, 0.03);
float outline_width < float UIMin = 0; float UIMax = 0.1; > = 0.02;
float rim_start = 0.7;

texture ramp_map < string ResourceName = "toon_ramp.dds"; >;
sampler1D ramp_sampler = sampler_state {
   Texture = <ramp_map>; MinFilter = Point; MagFilter = Point; MipFilter = None; AddressU = Clamp;
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 normal_world : TEXCOORD0;
   float3 view_world : TEXCOORD1;
};

struct ps_in {
   float3 normal_world : TEXCOORD0;
   float3 view_world : TEXCOORD1;
};

// Outline: push the hull out along the normal and draw only its back faces.
float4 vs_outline(float4 pos_object : POSITION, float3 normal_object : NORMAL) : POSITION
{
   float3 normal_world = normalize(mul(normal_object, (float3x3)object_to_world));
   float4 pos_world = mul(pos_object, object_to_world);
   pos_world.xyz += normal_world * outline_width;
   return mul(pos_world, world_to_clip);
}

float4 ps_outline() : COLOR
{
   return float4(outline_color, 1);
}

vs_out vs_main(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input, uniform bool use_ramp) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 view_world = normalize(input.view_world);
   float3 light_dir_world = normalize(light_world);
   float n_dot_l = dot(normal_world, light_dir_world);
   float band;
   if (use_ramp) {
      band = tex1D(ramp_sampler, n_dot_l * 0.5 + 0.5).r;
   } else {
      [branch]
      if (n_dot_l > 0.6)
         band = 1.0;
      else if (n_dot_l > 0.1)
         band = 0.6;
      else
         band = 0.3;
   }
   float3 halfway_world = normalize(light_dir_world + view_world);
   float highlight = step(0.97, dot(normal_world, halfway_world));
   float rim = smoothstep(rim_start, rim_start + 0.05, 1 - saturate(dot(normal_world, view_world)));
   float3 lit_color = albedo * band + highlight + rim * 0.3;
   // Never darker than the shadow colour, channel by channel.
   float3 color = (lit_color < shadow_floor) ? shadow_floor : lit_color;
   return float4(color, 1);
}

technique toon < string Description = "Outline + three bands"; >
{
   pass outline
   {
      CullMode = CW;
      VertexShader = compile vs_3_0 vs_outline();
      PixelShader = compile ps_3_0 ps_outline();
   }
   pass shade
   {
      CullMode = CCW;
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main(false);
   }
}

technique toon_ramp
{
   pass shade
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main(true);
   }
}
