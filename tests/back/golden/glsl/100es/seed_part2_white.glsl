// ==== main.p0.vert
#version 100
// fxtool: part2_white.fx, technique main, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
};
struct vs_in {
    vec4 pos_object;
};
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0));
    gl_Position = fx_result.pos_clip;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== main.p0.frag
#version 100
// fxtool: part2_white.fx, technique main, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec4 pos_clip;
};

vec4 ps_main(ps_in input_)
{
    return vec4(1.0, 1.0, 1.0, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(gl_FragCoord));
    gl_FragColor = fx_result;
}
