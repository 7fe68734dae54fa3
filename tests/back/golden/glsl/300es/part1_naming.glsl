// ==== main.p0.vert
#version 300 es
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
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;

VS_OUTPUT vs_main(VS_INPUT IN)
{
    VS_OUTPUT OUT;
    OUT.pos = wvp * IN.pos;
    OUT.normal = mat3(world) * IN.normal;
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
#version 300 es
// fxtool: part1_naming.fx, technique main, pass p0, pixel shader ps_main (ps_2_0)
precision highp float;
precision highp int;

uniform vec3 lightDir;
in vec3 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_main(vec3 normal)
{
    float d = clamp(dot(normalize(normal), lightDir), 0.0, 1.0);
    return vec4(d, d, d, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(v_TEXCOORD0);
    o_COLOR0 = fx_result;
}
