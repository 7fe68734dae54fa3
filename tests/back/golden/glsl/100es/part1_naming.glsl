// ==== main.p0.vert
#version 100
// fxtool: part1_naming.fx, technique main, pass p0, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct VS_OUTPUT {
    vec4 pos;
    vec3 normal;
};
struct VS_INPUT {
    vec4 pos;
    vec3 normal;
};
uniform mat4 wvp;
uniform mat4 world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;

VS_OUTPUT vs_main(VS_INPUT IN)
{
    VS_OUTPUT OUT;
    OUT.pos = wvp * IN.pos;
    OUT.normal = mat3(world[0].xyz, world[1].xyz, world[2].xyz) * IN.normal;
    return OUT;
}

void main()
{
    VS_OUTPUT fx_result = vs_main(VS_INPUT(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos;
    v_TEXCOORD0 = fx_result.normal;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== main.p0.frag
#version 100
// fxtool: part1_naming.fx, technique main, pass p0, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

uniform vec3 lightDir;
varying vec3 v_TEXCOORD0;

vec4 ps_main(vec3 normal)
{
    float d = clamp(dot(normalize(normal), lightDir), 0.0, 1.0);
    return vec4(d, d, d, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(v_TEXCOORD0);
    gl_FragColor = fx_result;
}
