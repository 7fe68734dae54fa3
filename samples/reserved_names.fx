// Names legal in HLSL that GLSL or Python reserve or predefine (input, output, filter, smooth, flat,
// common, active, mix, fract, attribute, varying, gl_*, __, lambda, print, def, len, np, ...): a valid
// effect that backends must compile after renaming, and must not mistake for their own builtins.
float4x4 object_to_clip : WORLDVIEWPROJECTION;
float4x4 object_to_world : WORLD;
float3 light_world = float3(0.3, 1.0, 0.2);
float smooth < string UIName = "Band softness"; > = 0.1;     // GLSL interpolation qualifier
float flat = 0.25;                                            // GLSL interpolation qualifier
float3 common = float3(0.1, 0.1, 0.12);                       // GLSL reserved word
float active = 1.0;                                           // GLSL reserved word
float lambda = 0.8;                                           // Python keyword
float3 gl_tint = float3(1.0, 0.9, 0.8);                       // gl_ prefix is reserved in GLSL
float rim__width = 0.3;                                       // "__" is reserved in GLSL
int np = 3;                                                   // the NumPy module's usual name
texture texture2;
sampler2D filter = sampler_state {                            // GLSL reserved word, Python builtin
   Texture = <texture2>; MinFilter = Linear; MagFilter = Linear; MipFilter = Linear;
};

struct attribute {                                            // GLSL keyword
   float4 pos_object : POSITION;
   float3 normal_object : NORMAL;
   float2 uv_texture : TEXCOORD0;
};

struct varying {                                              // GLSL keyword
   float4 pos_clip : POSITION;
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

struct precision {                                            // GLSL keyword
   float2 uv_texture : TEXCOORD0;
   float3 normal_world : TEXCOORD1;
};

// User functions named like GLSL builtins and Python builtins/keywords.
float3 mix(float3 a, float3 b, float t) { return lerp(a, b, t); }
float fract(float x) { return x - floor(x); }
float len(float3 v) { return sqrt(dot(v, v)); }
float def(float x, int class_) { return floor(x * class_) / class_; }

varying vs_main(attribute input)
{
   varying output;
   output.pos_clip = mul(input.pos_object, object_to_clip);
   output.uv_texture = input.uv_texture;
   output.normal_world = mul(input.normal_object, (float3x3)object_to_world);
   return output;
}

float4 ps_main(precision input) : COLOR
{
   float3 normal_world = input.normal_world / len(input.normal_world);
   float4 sample_color = tex2D(filter, input.uv_texture);
   float print = saturate(dot(normal_world, normalize(light_world)));
   float None_ = def(print, np);                              // banded: np levels
   float is = smoothstep(None_ - smooth, None_ + smooth, print);
   float yield = fract(lambda * 3.5) * flat;                  // 0.8 * 3.5 = 2.8 -> 0.8 * 0.25
   float3 range = mix(common, sample_color.rgb * gl_tint, is * active);
   float del = pow(1 - saturate(normal_world.z), 1 / rim__width) * yield;
   return float4(range + del, sample_color.a);
}

technique with
{
   pass as
   {
      VertexShader = compile vs_3_0 vs_main();
      PixelShader = compile ps_3_0 ps_main();
   }
}
