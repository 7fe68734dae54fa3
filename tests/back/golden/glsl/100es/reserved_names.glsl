// ==== with.as.vert
#version 100
// fxtool: reserved_names.fx, technique with, pass as, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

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
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
attribute vec2 a_TEXCOORD0;  // location 2
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

varying_ vs_main(attribute_ input_)
{
    varying_ output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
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
#version 100
// fxtool: reserved_names.fx, technique with, pass as, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct precision_ {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world;
uniform float smooth_;
uniform float flat_;
uniform vec3 common_;
uniform float active_;
uniform float lambda;
uniform vec3 hgl_tint;
uniform float rim_width;
uniform float np;
uniform sampler2D filter_;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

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
    vec4 sample_color = texture2D(filter_, input_.uv_texture);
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
    gl_FragColor = fx_result;
}
