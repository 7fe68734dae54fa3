// Ray-traced sphere impostors: a camera-facing quad per sphere, a ray-sphere intersection in view space,
// discard outside the silhouette, and a PS output struct writing COLOR0 and DEPTH.
float4x4 world_to_view : VIEW;
float4x4 view_to_clip : PROJECTION;
float3 light_view < string UIName = "Direction to light (view space)"; > = float3(0.3, 0.5, -0.8);
float sphere_radius < float UIMin = 0; > = 0.25;

struct vs_in {
   float4 center_world : POSITION;
   float2 corner_view : TEXCOORD0;   // (-1, -1) .. (1, 1)
   float4 color : COLOR0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float3 pos_view : TEXCOORD0;
   float3 center_view : TEXCOORD1;
   float4 color : COLOR0;
};

struct ps_in {
   float3 pos_view : TEXCOORD0;
   float3 center_view : TEXCOORD1;
   float4 color : COLOR0;
};

struct ps_out {
   float4 color : COLOR0;
   float depth : DEPTH;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float3 center_view = mul(input.center_world, world_to_view).xyz;
   // A quad in front of the sphere, a little larger than its silhouette.
   float3 pos_view = center_view;
   pos_view.xy += input.corner_view * (sphere_radius * 1.5);
   pos_view.z -= sphere_radius;
   output.pos_clip = mul(float4(pos_view, 1), view_to_clip);
   output.pos_view = pos_view;
   output.center_view = center_view;
   output.color = input.color;
   return output;
}

ps_out ps_main(ps_in input)
{
   ps_out output;
   // Ray from the eye (the origin of view space) through this pixel.
   float3 ray_view = normalize(input.pos_view);
   float b = dot(ray_view, input.center_view);
   float c = dot(input.center_view, input.center_view) - sphere_radius * sphere_radius;
   float discriminant = b * b - c;
   if (discriminant < 0)
      discard;
   float3 hit_view = ray_view * (b - sqrt(discriminant));
   float3 normal_view = (hit_view - input.center_view) / sphere_radius;
   float n_dot_l = saturate(dot(normal_view, normalize(light_view)));
   output.color = float4(input.color.rgb * (0.2 + 0.8 * n_dot_l), input.color.a);
   float4 hit_clip = mul(float4(hit_view, 1), view_to_clip);
   output.depth = hit_clip.z / hit_clip.w;
   return output;
}

technique sphere_impostors
{
   pass p0
   {
      CullMode = None;
      ZEnable = TRUE;
      ZWriteEnable = TRUE;
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
