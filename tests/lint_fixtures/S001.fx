// S001: a matrix applied to a vector of another space (through locals, fields, swizzles, casts, returns).
float4x4 object_to_world : WORLD;
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 world_to_view : VIEW;
float4x4 some_matrix;
float4x4 wvp : WORLDVIEWPROJECTION;

struct carrier {
   float4 value;
};

float4 to_world(float4 pos_object)
{
   return mul(pos_object, object_to_world);
}

float4 vs_main(float4 pos_object : POSITION) : POSITION
{
   float4 pos_world = mul(pos_object, object_to_world);
   float4 a = mul(pos_world, object_to_clip);                  // expect: S001
   float4 pos_view = mul(pos_world, world_to_view);
   float4 p = pos_world;
   float4 q = mul(p, object_to_world);                         // expect: S001
   float4x4 object_to_view = mul(object_to_world, world_to_view);
   float4x4 backwards = mul(world_to_view, object_to_world);   // expect: S001
   float4 r = mul(pos_object, object_to_view);
   float4 s = mul(q, some_matrix);
   carrier c;
   c.value = pos_world;
   float4 z = mul(c.value, object_to_clip);                    // expect: S001
   float3 n = mul(pos_world.xyz, (float3x3)object_to_world);   // expect: S001
   float4 f = mul(to_world(pos_object), wvp);                  // expect: S001
   float4 g = mul(to_world(pos_object), world_to_view);
   return a + q + r + s + z + float4(n, 0) + f + g + pos_view + mul(backwards[0], object_to_clip);
}

float4 ps_main() : COLOR
{
   return float4(1, 1, 1, 1);
}

technique main
{
   pass p0
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
