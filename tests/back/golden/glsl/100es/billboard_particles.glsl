// ==== billboards.p0.vert
#version 100
// fxtool: billboard_particles.fx, technique billboards, pass p0, vertex shader vs_billboard (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec4 color;
};
struct vs_in {
    vec4 center_world;
    vec2 corner_view;
    vec4 color;
};
uniform mat4 world_to_clip;
uniform mat4 view_to_world;
uniform float particle_size;
attribute vec4 a_POSITION0;  // location 0
attribute vec2 a_TEXCOORD0;  // location 1
attribute vec4 a_COLOR0;  // location 2
varying vec2 v_TEXCOORD0;
varying vec4 v_COLOR0;

vs_out vs_billboard(vs_in input_)
{
    vs_out output_;
    vec3 right_world = vec3(view_to_world[0][0], view_to_world[0][1], view_to_world[0][2]);
    vec3 up_world = view_to_world[1].xyz;
    vec3 forward_world = vec3(view_to_world[2][0], view_to_world[2][1], view_to_world[2][2]);
    vec3 pos_world = input_.center_world.xyz + (input_.corner_view.x * right_world + input_.corner_view.y * up_world) * particle_size - forward_world * (0.1 * particle_size);
    output_.pos_clip = world_to_clip * vec4(pos_world, 1.0);
    output_.uv_texture = input_.corner_view * vec2(0.5, -0.5) + 0.5;
    output_.color = input_.color;
    return output_;
}

void main()
{
    vs_out fx_result = vs_billboard(vs_in(a_POSITION0, a_TEXCOORD0, a_COLOR0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_COLOR0 = fx_result.color;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== billboards.p0.frag
#version 100
// fxtool: billboard_particles.fx, technique billboards, pass p0, pixel shader ps_billboard (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec2 uv_texture;
    vec4 color;
};
uniform sampler2D particle_sampler;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec4 v_COLOR0;

vec4 ps_billboard(ps_in input_)
{
    return texture2D(particle_sampler, input_.uv_texture) * input_.color;
}

void main()
{
    vec4 fx_result = ps_billboard(ps_in(v_TEXCOORD0, v_COLOR0));
    gl_FragColor = fx_result;
}
// ==== debug_points.p0.vert
#version 100
// fxtool: billboard_particles.fx, technique debug_points, pass p0, vertex shader vs_point (vs_2_0)
precision highp float;
precision highp int;

struct vs_out_point {
    vec4 pos_clip;
    vec4 color;
    float size;
};
uniform mat4 world_to_clip;
uniform mat4 view_to_clip;
uniform float viewport_width;
uniform float particle_size;
attribute vec4 a_POSITION0;  // location 0
attribute vec4 a_COLOR0;  // location 1
varying vec4 v_COLOR0;

vs_out_point vs_point(vec4 center_world, vec4 color)
{
    vs_out_point output_;
    output_.pos_clip = world_to_clip * center_world;
    output_.color = color;
    output_.size = particle_size * view_to_clip[0][0] * viewport_width * 0.5 / output_.pos_clip.w;
    return output_;
}

void main()
{
    vs_out_point fx_result = vs_point(a_POSITION0, a_COLOR0);
    gl_Position = fx_result.pos_clip;
    v_COLOR0 = fx_result.color;
    gl_PointSize = fx_result.size;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== debug_points.p0.frag
#version 100
// fxtool: billboard_particles.fx, technique debug_points, pass p0, pixel shader ps_point (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

varying vec4 v_COLOR0;

vec4 ps_point(vec4 color)
{
    return color;
}

void main()
{
    vec4 fx_result = ps_point(v_COLOR0);
    gl_FragColor = fx_result;
}
