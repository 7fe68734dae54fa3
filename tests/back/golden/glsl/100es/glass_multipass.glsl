// ==== glass.back_faces.vert
#version 100
// fxtool: glass_multipass.fx, technique glass, pass back_faces, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vs_out vs_main(vs_in input_)
{
    // compile-time arguments of the pass
    const float normal_sign = -1.0;
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = normal_sign * (mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object);
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== glass.back_faces.frag
#version 100
// fxtool: glass_multipass.fx, technique glass, pass back_faces, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    vec3 view_world;
};
uniform vec3 light_world;
uniform vec3 glass_color;
uniform float base_opacity;
uniform float rim_opacity;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(input_.view_world);
    float facing = clamp(dot(normal_world, view_world), 0.0, 1.0);
    float opacity = mix(rim_opacity, base_opacity, facing);
    vec3 halfway_world = normalize(normalize(light_world) + view_world);
    float highlight = pow(clamp(dot(normal_world, halfway_world), 0.0, 1.0), 64.0);
    return vec4(glass_color + highlight, clamp(opacity + highlight, 0.0, 1.0));
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
// ==== glass.front_faces.vert
#version 100
// fxtool: glass_multipass.fx, technique glass, pass front_faces, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vs_out vs_main(vs_in input_)
{
    // compile-time arguments of the pass
    const float normal_sign = 1.0;
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = normal_sign * (mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object);
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== glass.front_faces.frag
#version 100
// fxtool: glass_multipass.fx, technique glass, pass front_faces, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    vec3 view_world;
};
uniform vec3 light_world;
uniform vec3 glass_color;
uniform float base_opacity;
uniform float rim_opacity;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(input_.view_world);
    float facing = clamp(dot(normal_world, view_world), 0.0, 1.0);
    float opacity = mix(rim_opacity, base_opacity, facing);
    vec3 halfway_world = normalize(normalize(light_world) + view_world);
    float highlight = pow(clamp(dot(normal_world, halfway_world), 0.0, 1.0), 64.0);
    return vec4(glass_color + highlight, clamp(opacity + highlight, 0.0, 1.0));
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
