// ==== with.as.vert
#version 330
// fxtool: reserved_names.fx, technique with, pass as, vertex shader vs_main (vs_3_0)

struct varying_ {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
};
struct attribute_ {
    vec4 pos_object;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_clip;
uniform mat4 object_to_world;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
layout(location = 2) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

varying_ vs_main(attribute_ input_)
{
    varying_ output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    return output_;
}

void main()
{
    varying_ fx_result = vs_main(attribute_(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== with.as.frag
#version 330
// fxtool: reserved_names.fx, technique with, pass as, pixel shader ps_main (ps_3_0)

struct precision_ {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world = vec3(0.3, 1.0, 0.2);
uniform float smooth_ = 0.1;
uniform float flat_ = 0.25;
uniform vec3 common_ = vec3(0.1, 0.1, 0.12);
uniform float active_ = 1.0;
uniform float lambda = 0.8;
uniform vec3 hgl_tint = vec3(1.0, 0.9, 0.8);
uniform float rim_width = 0.3;
uniform float np = 3.0;
uniform sampler2D filter_;  // unit 0
in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

float len(vec3 v)
{
    return sqrt(dot(v, v));
}

float def(float x, float class_)
{
    return floor(x * class_) / class_;
}

float fract_(float x)
{
    return x - floor(x);
}

vec3 mix_(vec3 a, vec3 b, float t)
{
    return mix(a, b, vec3(t));
}

vec4 ps_main(precision_ input_)
{
    vec3 normal_world = input_.normal_world / len(input_.normal_world);
    vec4 sample_color = texture(filter_, input_.uv_texture);
    float print = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    float None_ = def(print, np);
    float is = smoothstep(None_ - smooth_, None_ + smooth_, print);
    float yield = fract_(lambda * 3.5) * flat_;
    vec3 range = mix_(common_, sample_color.xyz * hgl_tint, is * active_);
    float del = pow(abs(1.0 - clamp(normal_world.z, 0.0, 1.0)), 1.0 / rim_width) * yield;
    return vec4(range + del, sample_color.w);
}

void main()
{
    vec4 fx_result = ps_main(precision_(v_TEXCOORD0, v_TEXCOORD1));
    o_COLOR0 = fx_result;
}
