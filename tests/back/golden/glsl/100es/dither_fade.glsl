// ==== lod_fade.p0.vert
#version 100
// fxtool: dither_fade.fx, technique lod_fade, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== lod_fade.p0.frag
#version 100
// fxtool: dither_fade.fx, technique lod_fade, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    vec2 pos_screen;
};
uniform vec3 light_world;
uniform vec3 albedo;
uniform float fade_level;
varying vec3 v_TEXCOORD0;

float dither_threshold(vec2 pos_screen)
{
    return fract(52.9829189 * fract(dot(pos_screen, vec2(0.06711056, 0.00583715))));
}

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool invert = false;
    float threshold = dither_threshold(input_.pos_screen);
    if (invert)
    {
        threshold = 1.0 - threshold;
    }
    if (fade_level - threshold < 0.0) discard;
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    return vec4(albedo * (0.3 + 0.7 * n_dot_l), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, (gl_FragCoord.xy - 0.5)));
    gl_FragColor = fx_result;
}
// ==== lod_fade_inverted.p0.vert
#version 100
// fxtool: dither_fade.fx, technique lod_fade_inverted, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== lod_fade_inverted.p0.frag
#version 100
// fxtool: dither_fade.fx, technique lod_fade_inverted, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    vec2 pos_screen;
};
uniform vec3 light_world;
uniform vec3 albedo;
uniform float fade_level;
varying vec3 v_TEXCOORD0;

float dither_threshold(vec2 pos_screen)
{
    return fract(52.9829189 * fract(dot(pos_screen, vec2(0.06711056, 0.00583715))));
}

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool invert = true;
    float threshold = dither_threshold(input_.pos_screen);
    if (invert)
    {
        threshold = 1.0 - threshold;
    }
    if (fade_level - threshold < 0.0) discard;
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    return vec4(albedo * (0.3 + 0.7 * n_dot_l), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, (gl_FragCoord.xy - 0.5)));
    gl_FragColor = fx_result;
}
