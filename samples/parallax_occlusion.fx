// Parallax occlusion mapping in ps_3_0: a [loop] while loop with a varying step count and break, a
// do-while binary refinement, tex2Dlod inside loops, tex2Dgrad with ddx/ddy, and the view and light
// vectors moved into tangent space with transpose() of a float3x3 built from vectors.
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 world_to_object : WORLDINVERSE;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_world < string UIName = "Direction to light"; > = float3(-0.3, 0.8, 0.5);
float height_scale < float UIMin = 0; float UIMax = 0.1; > = 0.04;
float min_steps = 8;
float max_steps = 32;
static const int refine_steps = 4;

texture color_map;
texture height_map < string Comment = "1 = top of the surface"; >;
sampler2D color_sampler = sampler_state { Texture = <color_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear; };
sampler2D height_sampler = sampler_state { Texture = <height_map>; MinFilter = Linear; MagFilter = Linear; MipFilter = None; };

struct vs_in {
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
   float3 tangent_object : TANGENT;
   float3 binormal_object : BINORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct vs_out {
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 view_tangent : TEXCOORD1;
   float3 light_tangent : TEXCOORD2;
};

struct ps_in {
   float2 uv_texture : TEXCOORD0;
   float3 view_tangent : TEXCOORD1;
   float3 light_tangent : TEXCOORD2;
};

vs_out vs_main(vs_in input)
{
   vs_out output;
   float3x3 tangent_to_object = float3x3(input.tangent_object, input.binormal_object, input.normal_object);
   float3x3 object_to_tangent = transpose(tangent_to_object);
   float3 eye_pos_object = mul(float4(eye_pos_world, 1), world_to_object).xyz;
   float3 light_object = mul(light_world, (float3x3)world_to_object);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.view_tangent = mul(eye_pos_object - input.pos_object.xyz, object_to_tangent);
   output.light_tangent = mul(light_object, object_to_tangent);
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float3 view_tangent = normalize(input.view_tangent);
   // Gradients of the unshifted coordinates, taken outside any flow control, for the final colour fetch.
   float2 ddx_texture = ddx(input.uv_texture);
   float2 ddy_texture = ddy(input.uv_texture);
   int step_count = (int)lerp(max_steps, min_steps, saturate(view_tangent.z));
   float layer_step = 1.0 / step_count;
   // March from the top (height 1) along the view ray until the ray is below the height field.
   float2 delta_texture = -view_tangent.xy / max(view_tangent.z, 0.1) * height_scale * layer_step;
   float2 uv_texture = input.uv_texture;
   float layer_height = 1.0;
   float surface_height = tex2Dlod(height_sampler, float4(uv_texture, 0, 0)).r;
   int step_index = 0;
   [loop]
   while (step_index < step_count) {
      if (surface_height >= layer_height)
         break;
      layer_height -= layer_step;
      uv_texture += delta_texture;
      surface_height = tex2Dlod(height_sampler, float4(uv_texture, 0, 0)).r;
      step_index++;
   }
   // Binary search between the last two samples: step back while below the surface, forward above it.
   float2 delta = delta_texture;
   float delta_height = layer_step;
   int refine_index = 0;
   do {
      delta *= 0.5;
      delta_height *= 0.5;
      float direction = (surface_height >= layer_height) ? -1.0 : 1.0;
      uv_texture += direction * delta;
      layer_height -= direction * delta_height;
      surface_height = tex2Dlod(height_sampler, float4(uv_texture, 0, 0)).r;
      refine_index++;
   } while (refine_index < refine_steps);

   float3 albedo = tex2Dgrad(color_sampler, uv_texture, ddx_texture, ddy_texture).rgb;
   float n_dot_l = saturate(normalize(input.light_tangent).z);
   return float4(albedo * (0.2 + 0.8 * n_dot_l), 1);
}

technique parallax_occlusion
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
