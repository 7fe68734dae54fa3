// Two-pass transparent glass: back faces then front faces with alpha blending (AlphaBlendEnable,
// SrcBlend, DestBlend, BlendOp), CullMode, ZWriteEnable, annotations on the technique and its passes,
// and a compile-time float argument that flips the normal for the back-face pass.
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float3 eye_pos_world : CAMERAPOSITION;
float3 light_world < string UIName = "Direction to light"; > = float3(0.0, 0.8, 0.6);
float3 glass_color < string UIWidget = "Color"; > = float3(0.6, 0.8, 0.9);
float base_opacity < float UIMin = 0; float UIMax = 1; > = 0.15;
float rim_opacity < float UIMin = 0; float UIMax = 1; > = 0.85;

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

vs_out vs_main(vs_in input, uniform float normal_sign)
{
   vs_out output;
   float4 pos_world = mul(input.pos_object, object_to_world);
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.normal_world = normal_sign * mul(input.normal_object, (float3x3)object_to_world);
   output.view_world = eye_pos_world - pos_world.xyz;
   return output;
}

float4 ps_main(ps_in input) : COLOR
{
   float3 normal_world = normalize(input.normal_world);
   float3 view_world = normalize(input.view_world);
   float facing = saturate(dot(normal_world, view_world));
   float opacity = lerp(rim_opacity, base_opacity, facing);
   float3 halfway_world = normalize(normalize(light_world) + view_world);
   float highlight = pow(saturate(dot(normal_world, halfway_world)), 64);
   return float4(glass_color + highlight, saturate(opacity + highlight));
}

technique glass < string Description = "Two-sided transparent glass"; bool Transparent = true; >
{
   pass back_faces < string Comment = "inside of the shell first"; int Order = 0; >
   {
      AlphaBlendEnable = TRUE;
      SrcBlend = SrcAlpha;
      DestBlend = InvSrcAlpha;
      BlendOp = Add;
      ZEnable = TRUE;
      ZWriteEnable = FALSE;
      CullMode = CW;
      VertexShader = compile vs_2_0 vs_main(-1.0);
      PixelShader = compile ps_2_0 ps_main();
   }
   pass front_faces < string Comment = "outside of the shell"; int Order = 1; >
   {
      AlphaBlendEnable = true;
      SrcBlend = srcalpha;
      DestBlend = invsrcalpha;
      ZWriteEnable = false;
      CullMode = CCW;
      VertexShader = compile vs_2_0 vs_main(1.0);
      PixelShader = compile ps_2_0 ps_main();
   }
}
