// ==== foliage.p0.vert
#version 100
// fxtool: foliage_alpha.fx, technique foliage, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
attribute vec2 a_TEXCOORD0;  // location 2
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== foliage.p0.frag
#version 100
// fxtool: foliage_alpha.fx, technique foliage, pass p0, pixel shader ps_main (ps_3_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

vec2 fx_trunc(vec2 x) { return sign(x) * floor(abs(x)); }
vec2 fx_fmod(vec2 x, vec2 y) { return x - y * fx_trunc(x / y); }

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
    vec3 view_world;
    vec2 pos_screen;
    float face;
};
uniform vec3 light_world;
uniform vec3 light_color;
uniform vec3 translucency_color;
uniform float alpha_threshold;
uniform float fade_start;
uniform float fade_end;
uniform sampler2D leaf_sampler;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec4 ps_main(ps_in input_)
{
    vec4 albedo = texture2D(leaf_sampler, input_.uv_texture);
    if (albedo.w - alpha_threshold < 0.0) discard;
    float fade = clamp((fade_end - length(input_.view_world)) / (fade_end - fade_start), 0.0, 1.0);
    vec2 cell = fx_fmod(floor(input_.pos_screen), vec2(4.0));
    float threshold = fract(dot(cell, vec2(0.25, 0.5625)) + 0.03125);
    if (fade <= threshold)
    {
        discard;
    }
    vec3 normal_world = normalize(input_.normal_world);
    if (input_.face < 0.0)
    {
        normal_world = -normal_world;
    }
    vec3 light_dir_world = normalize(light_world);
    float n_dot_l = dot(normal_world, light_dir_world);
    vec3 diffuse = light_color * clamp(n_dot_l, 0.0, 1.0);
    vec3 translucency = translucency_color * clamp(-n_dot_l, 0.0, 1.0);
    return vec4(albedo.xyz * (diffuse + translucency), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2, (gl_FragCoord.xy - 0.5), (gl_FrontFacing ? 1.0 : -1.0)));
    gl_FragColor = fx_result;
}
