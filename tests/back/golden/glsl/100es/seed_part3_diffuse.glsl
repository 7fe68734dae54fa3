// ==== main.p0.vert
#version 100
// fxtool: part3_diffuse.fx, technique main, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos;
mat3 object_to_world3x3;  // preshader value, computed in main()
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = object_to_world3x3 * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos - pos_world.xyz;
    return output_;
}

void main()
{
    object_to_world3x3 = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz);
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== main.p0.frag
#version 100
// fxtool: part3_diffuse.fx, technique main, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
};
uniform vec3 light_color;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 result = light_color;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 light_world = normalize(input_.light_world);
    result *= clamp(dot(normal_world, light_world), 0.0, 1.0);
    return vec4(result, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
