// Shadow mapping: a depth pass from the light into an R32F target, then a receiver pass with tex2Dproj,
// a depth comparison with bias, and 4-tap PCF over a static const offset array (border-clamped sampler).
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 object_to_light_clip < string UIName = "Light view-projection"; >;
// Light view-projection followed by the clip-to-texture bias: x, y in [0, 1], y down, z kept.
float4x4 world_to_shadow_texture;
float3 light_world = float3(0.3, 0.9, 0.3);
float3 light_color = float3(1.0, 0.95, 0.85);
float3 ambient_color = float3(0.15, 0.17, 0.2);
float depth_bias < float UIMin = 0; float UIMax = 0.01; > = 0.0015;
float2 shadow_texel_size = float2(1.0 / 1024, 1.0 / 1024);

texture shadow_map < string Format = "R32F"; >;
sampler2D shadow_sampler = sampler_state {
   Texture = <shadow_map>;
   MinFilter = Point;
   MagFilter = Point;
   MipFilter = None;
   AddressU = Border;
   AddressV = Border;
   BorderColor = 0xFFFFFFFF;
};

static const float2 pcf_offsets[4] = {
   float2(-0.5, -0.5), float2(0.5, -0.5), float2(-0.5, 0.5), float2(0.5, 0.5)
};

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
};

// Depth pass: the rasterised position is in the light's clip space.
struct vs_out_depth {
   float4 pos_light_clip : POSITION;
   float2 depth_light_clip : TEXCOORD0;
};

vs_out_depth vs_depth(vs_in input)
{
   vs_out_depth output;
   output.pos_light_clip = mul(input.pos_object, object_to_light_clip);
   output.depth_light_clip = output.pos_light_clip.zw;
   return output;
}

float4 ps_depth(float2 depth_light_clip : TEXCOORD0) : COLOR
{
   return depth_light_clip.x / depth_light_clip.y;
}

struct vs_out {
   float4 pos_clip : POSITION;
   float4 pos_shadow_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

struct ps_in {
   float4 pos_shadow_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

vs_out vs_receiver(vs_in input)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.pos_shadow_texture = mul(pos_world, world_to_shadow_texture);
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   return output;
}

float4 ps_receiver(ps_in input) : COLOR
{
   float4 pos_shadow_texture = input.pos_shadow_texture;
   float depth_receiver = pos_shadow_texture.z / pos_shadow_texture.w - depth_bias;
   float lit_fraction = 0;
   [unroll]
   for (int i = 0; i < 4; i++) {
      // tex2Dproj divides by w, so scale the offset by w.
      float4 offset_texture = float4(pcf_offsets[i] * shadow_texel_size * pos_shadow_texture.w, 0, 0);
      float depth_occluder = tex2Dproj(shadow_sampler, pos_shadow_texture + offset_texture).r;
      lit_fraction += (depth_receiver <= depth_occluder) ? 0.25 : 0.0;
   }
   float3 normal_world = normalize(input.normal_world);
   float n_dot_l = saturate(dot(normal_world, normalize(light_world)));
   return float4(ambient_color + light_color * (n_dot_l * lit_fraction), 1);
}

technique shadow_depth
{
   pass p0
   {
      CullMode = CW;
      VertexShader = compile vs_2_0 vs_depth();
      PixelShader = compile ps_2_0 ps_depth();
   }
}

technique shadow_receiver
{
   pass p0
   {
      CullMode = CCW;
      VertexShader = compile vs_3_0 vs_receiver();
      PixelShader = compile ps_3_0 ps_receiver();
   }
}
