// ==== environment_mapped.p0.vert
#version 100
// fxtool: env_map.fx, technique environment_mapped, pass p0, vertex shader vs_main (vs_2_0)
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
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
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
// ==== environment_mapped.p0.frag
#version 100
// fxtool: env_map.fx, technique environment_mapped, pass p0, pixel shader ps_main (ps_2_0)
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
uniform float refraction_ratio;
uniform vec3 reflectance_0;
uniform vec3 tint_color;
uniform samplerCube env_sampler;  // unit 0
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec3 fresnel_schlick(vec3 reflectance_0, float cos_theta)
{
    return reflectance_0 + (1.0 - reflectance_0) * pow(clamp(1.0 - cos_theta, 0.0, 1.0), 5.0);
}

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 reflected_world = reflect(-view_world, normal_world);
    vec3 refracted_world = refract(-view_world, normal_world, refraction_ratio);
    vec3 reflection = textureCube(env_sampler, reflected_world).xyz;
    vec3 refraction = textureCube(env_sampler, refracted_world).xyz * tint_color;
    vec3 fresnel = fresnel_schlick(reflectance_0, clamp(dot(normal_world, view_world), 0.0, 1.0));
    return vec4(mix(refraction, reflection, fresnel), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
