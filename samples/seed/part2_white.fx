// Seed Part 2 verbatim: the smallest complete effect (object-to-clip transform, opaque white pixels).
// These are comments
// 1: Application inputs
float4x4 object_to_clip: WORLDVIEWPROJECTION;

// 2: Structures
struct vs_in {
   float4 pos_object: POSITION;
};

struct ps_in {
   float4 pos_clip: POSITION;
};

// 3: Vertex Shaders
ps_in vs_main(vs_in input) {
   ps_in output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   return output;
}

// 4: Pixel Shaders
float4 ps_main(ps_in input) : COLOR {
   return float4(1.f, 1.f, 1.f, 1.f); 
}

// 5: Techniques
technique main {
   pass p0 {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader  = compile ps_3_0 ps_main();
   }
}
