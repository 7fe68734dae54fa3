// Camera-facing particles: #pragma pack_matrix, row_major / column_major, matrix element access (M._m00,
// M._11, M[1], M._31_32_33), vector<float,4> and matrix<float,4,4>, COLOR0 vertex input, PSIZE output
// for point lists, additive blending.
#pragma pack_matrix(row_major)

matrix<float, 4, 4> world_to_clip : VIEWPROJECTION;
row_major float4x4 view_to_world : VIEWINVERSE;
column_major float4x4 view_to_clip : PROJECTION;
float viewport_width : VIEWPORTWIDTH = 1280;
float particle_size < string UIName = "Particle size"; float UIMin = 0; > = 0.5;

texture particle_map < string ResourceName = "smoke_puff.dds"; >;
sampler2D particle_sampler = sampler_state {
   Texture = <particle_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
   AddressU = Clamp; AddressV = Clamp;
};

struct vs_in {
   float4 center_world : POSITION;
   float2 corner_view : TEXCOORD0;   // (-1, -1) .. (1, 1) in the camera plane
   vector<float, 4> color : COLOR0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   vector<float, 4> color : COLOR0;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float4 color : COLOR0;
};

vs_out vs_billboard(vs_in input)
{
   vs_out output;
   // In row-vector convention the rows of view_to_world are the camera axes in world space.
   float3 right_world = float3(view_to_world._m00, view_to_world._m01, view_to_world._m02);
   float3 up_world = view_to_world[1].xyz;
   float3 forward_world = view_to_world._31_32_33;
   float3 pos_world = input.center_world.xyz
      + (input.corner_view.x * right_world + input.corner_view.y * up_world) * particle_size
      - forward_world * (0.1 * particle_size);   // pull towards the camera a little
   output.pos_clip = mul(float4(pos_world, 1), world_to_clip);
   output.uv_texture = input.corner_view * float2(0.5, -0.5) + 0.5;
   output.color = input.color;
   return output;
}

float4 ps_billboard(ps_in input) : COLOR
{
   return tex2D(particle_sampler, input.uv_texture) * input.color;
}

struct vs_out_point {
   float4 pos_clip : POSITION;
   float4 color : COLOR0;
   float size : PSIZE;
};

// Debug view: one point per particle, sized in pixels from the projection's x scale (_11).
vs_out_point vs_point(float4 center_world : POSITION, float4 color : COLOR0)
{
   vs_out_point output;
   output.pos_clip = mul(center_world, world_to_clip);
   output.color = color;
   output.size = particle_size * view_to_clip._11 * viewport_width * 0.5 / output.pos_clip.w;
   return output;
}

float4 ps_point(float4 color : COLOR0) : COLOR
{
   return color;
}

technique billboards
{
   pass p0
   {
      AlphaBlendEnable = TRUE;
      SrcBlend = One;
      DestBlend = One;
      ZWriteEnable = FALSE;
      CullMode = None;
      VertexShader = compile vs_2_0 vs_billboard();
      PixelShader = compile ps_2_0 ps_billboard();
   }
}

technique debug_points
{
   pass p0
   {
      PointSpriteEnable = FALSE;
      AlphaBlendEnable = FALSE;
      ZWriteEnable = TRUE;
      VertexShader = compile vs_2_0 vs_point();
      PixelShader = compile ps_2_0 ps_point();
   }
}
