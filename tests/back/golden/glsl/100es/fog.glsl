// ==== fog_fixed_function.p0.vert
#version 100
// fxtool: fog.fx, technique fog_fixed_function, pass p0, vertex shader vs_fixed_fog (vs_2_0)
precision highp float;
precision highp int;

struct vs_out_fixed {
    vec4 pos_clip;
    vec4 color;
    float fog;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_view;
uniform mat4 object_to_clip;
uniform vec3 light_world;
uniform vec3 albedo;
uniform float fog_start;
uniform float fog_end;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec4 v_COLOR0;

vs_out_fixed vs_fixed_fog(vs_in input_)
{
    vs_out_fixed output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    vec3 normal_world = normalize(mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object);
    output_.color = vec4(albedo * clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0), 1.0);
    float depth_view = (object_to_view * input_.pos_object).z;
    output_.fog = clamp((fog_end - depth_view) / (fog_end - fog_start), 0.0, 1.0);
    return output_;
}

void main()
{
    vs_out_fixed fx_result = vs_fixed_fog(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_COLOR0 = fx_result.color;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== fog_fixed_function.p0.frag
#version 100
// fxtool: fog.fx, technique fog_fixed_function, pass p0, pixel shader ps_vertex_color (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

varying vec4 v_COLOR0;

vec4 ps_vertex_color(vec4 color)
{
    return color;
}

void main()
{
    vec4 fx_result = ps_vertex_color(v_COLOR0);
    gl_FragColor = fx_result;
}
// ==== fog_linear.p0.vert
#version 100
// fxtool: fog.fx, technique fog_linear, pass p0, vertex shader vs_pixel_fog (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
    float depth_view;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_view;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vs_out vs_pixel_fog(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    output_.depth_view = (object_to_view * input_.pos_object).z;
    return output_;
}

void main()
{
    vs_out fx_result = vs_pixel_fog(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.depth_view;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== fog_linear.p0.frag
#version 100
// fxtool: fog.fx, technique fog_linear, pass p0, pixel shader ps_pixel_fog (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    float depth_view;
};
uniform vec3 light_world;
uniform vec3 albedo;
uniform vec3 fog_color;
uniform float fog_start;
uniform float fog_end;
uniform float fog_density;
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vec4 ps_pixel_fog(ps_in input_)
{
    // compile-time arguments of the pass
    const float fog_mode = 0.0;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 color = albedo * clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    float visibility;
    if (fog_mode == 0.0)
    {
        visibility = (fog_end - input_.depth_view) / (fog_end - fog_start);
    }
    else if (fog_mode == 1.0)
    {
        visibility = exp(-fog_density * input_.depth_view);
    }
    else
    {
        float fog_amount = fog_density * input_.depth_view;
        visibility = exp(-fog_amount * fog_amount);
    }
    return vec4(mix(fog_color, color, vec3(clamp(visibility, 0.0, 1.0))), 1.0);
}

void main()
{
    vec4 fx_result = ps_pixel_fog(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
// ==== fog_exp.p0.vert
#version 100
// fxtool: fog.fx, technique fog_exp, pass p0, vertex shader vs_pixel_fog (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
    float depth_view;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_view;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vs_out vs_pixel_fog(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    output_.depth_view = (object_to_view * input_.pos_object).z;
    return output_;
}

void main()
{
    vs_out fx_result = vs_pixel_fog(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.depth_view;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== fog_exp.p0.frag
#version 100
// fxtool: fog.fx, technique fog_exp, pass p0, pixel shader ps_pixel_fog (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    float depth_view;
};
uniform vec3 light_world;
uniform vec3 albedo;
uniform vec3 fog_color;
uniform float fog_start;
uniform float fog_end;
uniform float fog_density;
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vec4 ps_pixel_fog(ps_in input_)
{
    // compile-time arguments of the pass
    const float fog_mode = 1.0;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 color = albedo * clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    float visibility;
    if (fog_mode == 0.0)
    {
        visibility = (fog_end - input_.depth_view) / (fog_end - fog_start);
    }
    else if (fog_mode == 1.0)
    {
        visibility = exp(-fog_density * input_.depth_view);
    }
    else
    {
        float fog_amount = fog_density * input_.depth_view;
        visibility = exp(-fog_amount * fog_amount);
    }
    return vec4(mix(fog_color, color, vec3(clamp(visibility, 0.0, 1.0))), 1.0);
}

void main()
{
    vec4 fx_result = ps_pixel_fog(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
// ==== fog_exp2.p0.vert
#version 100
// fxtool: fog.fx, technique fog_exp2, pass p0, vertex shader vs_pixel_fog (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec3 normal_world;
    float depth_view;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_view;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vs_out vs_pixel_fog(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    output_.depth_view = (object_to_view * input_.pos_object).z;
    return output_;
}

void main()
{
    vs_out fx_result = vs_pixel_fog(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.depth_view;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== fog_exp2.p0.frag
#version 100
// fxtool: fog.fx, technique fog_exp2, pass p0, pixel shader ps_pixel_fog (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec3 normal_world;
    float depth_view;
};
uniform vec3 light_world;
uniform vec3 albedo;
uniform vec3 fog_color;
uniform float fog_start;
uniform float fog_end;
uniform float fog_density;
varying vec3 v_TEXCOORD0;
varying float v_TEXCOORD1;

vec4 ps_pixel_fog(ps_in input_)
{
    // compile-time arguments of the pass
    const float fog_mode = 2.0;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 color = albedo * clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    float visibility;
    if (fog_mode == 0.0)
    {
        visibility = (fog_end - input_.depth_view) / (fog_end - fog_start);
    }
    else if (fog_mode == 1.0)
    {
        visibility = exp(-fog_density * input_.depth_view);
    }
    else
    {
        float fog_amount = fog_density * input_.depth_view;
        visibility = exp(-fog_amount * fog_amount);
    }
    return vec4(mix(fog_color, color, vec3(clamp(visibility, 0.0, 1.0))), 1.0);
}

void main()
{
    vec4 fx_result = ps_pixel_fog(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
