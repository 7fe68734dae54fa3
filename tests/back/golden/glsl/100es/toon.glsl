// ==== toon.outline.vert
#version 100
// fxtool: toon.fx, technique toon, pass outline, vertex shader vs_outline (vs_3_0)
precision highp float;
precision highp int;

uniform mat4 object_to_world;
uniform mat4 world_to_clip;
uniform float outline_width;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1

vec4 vs_outline(vec4 pos_object, vec3 normal_object)
{
    vec3 normal_world = normalize(mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * normal_object);
    vec4 pos_world = object_to_world * pos_object;
    pos_world.xyz += normal_world * outline_width;
    return world_to_clip * pos_world;
}

void main()
{
    vec4 fx_result = vs_outline(a_POSITION0, a_NORMAL0);
    gl_Position = fx_result;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== toon.outline.frag
#version 100
// fxtool: toon.fx, technique toon, pass outline, pixel shader ps_outline (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

uniform vec3 outline_color;

vec4 ps_outline()
{
    return vec4(outline_color, 1.0);
}

void main()
{
    vec4 fx_result = ps_outline();
    gl_FragColor = fx_result;
}
// ==== toon.shade.vert
#version 100
// fxtool: toon.fx, technique toon, pass shade, vertex shader vs_main (vs_3_0)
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
// ==== toon.shade.frag
#version 100
// fxtool: toon.fx, technique toon, pass shade, pixel shader ps_main (ps_3_0)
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
uniform vec3 albedo;
uniform vec3 shadow_floor;
uniform float rim_start;
uniform sampler2D ramp_sampler;  // unit 0
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool use_ramp = false;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 light_dir_world = normalize(light_world);
    float n_dot_l = dot(normal_world, light_dir_world);
    float band;
    if (use_ramp)
    {
        band = texture2D(ramp_sampler, vec2((n_dot_l * 0.5 + 0.5), 0.5)).x;
    }
    else
    {
        if (n_dot_l > 0.6)
        {
            band = 1.0;
        }
        else if (n_dot_l > 0.1)
        {
            band = 0.6;
        }
        else
        {
            band = 0.3;
        }
    }
    vec3 halfway_world = normalize(light_dir_world + view_world);
    float highlight = step(0.97, dot(normal_world, halfway_world));
    float rim = smoothstep(rim_start, rim_start + 0.05, 1.0 - clamp(dot(normal_world, view_world), 0.0, 1.0));
    vec3 lit_color = albedo * band + highlight + rim * 0.3;
    vec3 color = vec3(lessThan(lit_color, shadow_floor).x ? shadow_floor.x : lit_color.x, lessThan(lit_color, shadow_floor).y ? shadow_floor.y : lit_color.y, lessThan(lit_color, shadow_floor).z ? shadow_floor.z : lit_color.z);
    return vec4(color, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
// ==== toon_ramp.shade.vert
#version 100
// fxtool: toon.fx, technique toon_ramp, pass shade, vertex shader vs_main (vs_3_0)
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
// ==== toon_ramp.shade.frag
#version 100
// fxtool: toon.fx, technique toon_ramp, pass shade, pixel shader ps_main (ps_3_0)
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
uniform vec3 albedo;
uniform vec3 shadow_floor;
uniform float rim_start;
uniform sampler2D ramp_sampler;  // unit 0
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool use_ramp = true;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 light_dir_world = normalize(light_world);
    float n_dot_l = dot(normal_world, light_dir_world);
    float band;
    if (use_ramp)
    {
        band = texture2D(ramp_sampler, vec2((n_dot_l * 0.5 + 0.5), 0.5)).x;
    }
    else
    {
        if (n_dot_l > 0.6)
        {
            band = 1.0;
        }
        else if (n_dot_l > 0.1)
        {
            band = 0.6;
        }
        else
        {
            band = 0.3;
        }
    }
    vec3 halfway_world = normalize(light_dir_world + view_world);
    float highlight = step(0.97, dot(normal_world, halfway_world));
    float rim = smoothstep(rim_start, rim_start + 0.05, 1.0 - clamp(dot(normal_world, view_world), 0.0, 1.0));
    vec3 lit_color = albedo * band + highlight + rim * 0.3;
    vec3 color = vec3(lessThan(lit_color, shadow_floor).x ? shadow_floor.x : lit_color.x, lessThan(lit_color, shadow_floor).y ? shadow_floor.y : lit_color.y, lessThan(lit_color, shadow_floor).z ? shadow_floor.z : lit_color.z);
    return vec4(color, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
