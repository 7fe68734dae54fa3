// ==== normal_mapped.p0.vert
#version 100
// fxtool: normal_map.fx, technique normal_mapped, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 tangent_world;
    vec3 binormal_world;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec3 tangent_object;
    vec3 binormal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
attribute vec3 a_TANGENT0;  // location 2
attribute vec3 a_BINORMAL0;  // location 3
attribute vec2 a_TEXCOORD0;  // location 4
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;
varying vec3 v_TEXCOORD3;
varying vec3 v_TEXCOORD4;
varying vec3 v_TEXCOORD5;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    mat3 object_to_world3x3 = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz);
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.tangent_world = object_to_world3x3 * input_.tangent_object;
    output_.binormal_world = object_to_world3x3 * input_.binormal_object;
    output_.normal_world = object_to_world3x3 * input_.normal_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TANGENT0, a_BINORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.tangent_world;
    v_TEXCOORD2 = fx_result.binormal_world;
    v_TEXCOORD3 = fx_result.normal_world;
    v_TEXCOORD4 = fx_result.light_world;
    v_TEXCOORD5 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== normal_mapped.p0.frag
#version 100
// fxtool: normal_map.fx, technique normal_mapped, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec2 uv_texture;
    vec3 tangent_world;
    vec3 binormal_world;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
uniform vec3 light_color;
uniform float bump_strength;
uniform float specular_power;
uniform sampler2D color_sampler;  // unit 0
uniform sampler2D normal_sampler;  // unit 1
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;
varying vec3 v_TEXCOORD3;
varying vec3 v_TEXCOORD4;
varying vec3 v_TEXCOORD5;

vec4 ps_main(ps_in input_)
{
    vec4 normal_sample = texture2D(normal_sampler, input_.uv_texture);
    vec3 normal_tangent;
    normal_tangent.xy = normal_sample.wy * 2.0 - 1.0;
    normal_tangent.z = sqrt(clamp(1.0 - dot(normal_tangent.xy, normal_tangent.xy), 0.0, 1.0));
    normal_tangent.xy *= bump_strength;
    mat3 tangent_to_world = mat3(normalize(input_.tangent_world), normalize(input_.binormal_world), normalize(input_.normal_world));
    vec3 normal_world = normalize(tangent_to_world * normal_tangent);
    vec3 light_world = normalize(input_.light_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 halfway_world = normalize(light_world + view_world);
    float n_dot_l = clamp(dot(normal_world, light_world), 0.0, 1.0);
    float specular = n_dot_l > 0.0 ? pow(clamp(dot(normal_world, halfway_world), 0.0, 1.0), specular_power) : 0.0;
    vec3 albedo = texture2D(color_sampler, input_.uv_texture).xyz;
    return vec4(light_color * (albedo * n_dot_l + specular), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2, v_TEXCOORD3, v_TEXCOORD4, v_TEXCOORD5));
    gl_FragColor = fx_result;
}
