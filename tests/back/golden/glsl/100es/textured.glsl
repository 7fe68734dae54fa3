// ==== textured.p0.vert
#version 100
// fxtool: textured.fx, technique textured, pass p0, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
};
struct vs_in {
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

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== textured.p0.frag
#version 100
// fxtool: textured.fx, technique textured, pass p0, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world;
uniform vec3 light_color;
uniform vec3 ambient_color;
uniform sampler2D diffuse_sampler;  // unit 0
uniform sampler2D detail_sampler;  // unit 1
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec4 albedo = texture2D(diffuse_sampler, input_.uv_texture);
    albedo.xyz *= 2.0 * texture2D(detail_sampler, (input_.uv_texture * 8.0)).xyz;
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    vec3 lighting = ambient_color + light_color * n_dot_l;
    return vec4(albedo.xyz * lighting, albedo.w);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
