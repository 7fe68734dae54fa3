// ==== blinn_phong_lit.p0.vert
#version 300 es
// fxtool: blinn_phong.fx, technique blinn_phong_lit, pass p0, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
layout(location = 2) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec3 v_TEXCOORD2;
out vec3 v_TEXCOORD3;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    v_TEXCOORD2 = fx_result.light_world;
    v_TEXCOORD3 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== blinn_phong_lit.p0.frag
#version 300 es
// fxtool: blinn_phong.fx, technique blinn_phong_lit, pass p0, pixel shader ps_main (ps_2_0)
precision highp float;
precision highp int;

vec4 fx_lit(float n_dot_l, float n_dot_h, float m) { return vec4(1.0, max(n_dot_l, 0.0), (n_dot_l < 0.0 || n_dot_h < 0.0) ? 0.0 : pow(n_dot_h, m), 1.0); }

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
uniform vec3 diffuse_color;
uniform vec3 specular_color;
uniform vec3 ambient_color;
uniform float specular_power;
uniform sampler2D specular_sampler;  // unit 0
in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
in vec3 v_TEXCOORD3;
layout(location = 0) out vec4 o_COLOR0;

vec2 blinn_phong_terms(float n_dot_l, float n_dot_h, float power, bool use_lit_intrinsic)
{
    if (use_lit_intrinsic)
    {
        return fx_lit(n_dot_l, n_dot_h, power).yz;
    }
    float specular = n_dot_l > 0.0 && n_dot_h > 0.0 ? pow(abs(n_dot_h), power) : 0.0;
    return vec2(max(n_dot_l, 0.0), specular);
}

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool use_lit_intrinsic = true;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 light_world = normalize(input_.light_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 halfway_world = normalize(light_world + view_world);
    vec4 gloss = texture(specular_sampler, input_.uv_texture);
    vec2 terms = blinn_phong_terms(dot(normal_world, light_world), dot(normal_world, halfway_world), specular_power * gloss.w, use_lit_intrinsic);
    vec3 color = ambient_color + diffuse_color * terms.x + specular_color * gloss.xyz * terms.y;
    return vec4(color, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2, v_TEXCOORD3));
    o_COLOR0 = fx_result;
}
// ==== blinn_phong_pow.p0.vert
#version 300 es
// fxtool: blinn_phong.fx, technique blinn_phong_pow, pass p0, vertex shader vs_main (vs_2_0)
precision highp float;
precision highp int;

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
layout(location = 2) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec3 v_TEXCOORD2;
out vec3 v_TEXCOORD3;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    v_TEXCOORD2 = fx_result.light_world;
    v_TEXCOORD3 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== blinn_phong_pow.p0.frag
#version 300 es
// fxtool: blinn_phong.fx, technique blinn_phong_pow, pass p0, pixel shader ps_main (ps_2_0)
precision highp float;
precision highp int;

vec4 fx_lit(float n_dot_l, float n_dot_h, float m) { return vec4(1.0, max(n_dot_l, 0.0), (n_dot_l < 0.0 || n_dot_h < 0.0) ? 0.0 : pow(n_dot_h, m), 1.0); }

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
uniform vec3 diffuse_color;
uniform vec3 specular_color;
uniform vec3 ambient_color;
uniform float specular_power;
uniform sampler2D specular_sampler;  // unit 0
in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
in vec3 v_TEXCOORD3;
layout(location = 0) out vec4 o_COLOR0;

vec2 blinn_phong_terms(float n_dot_l, float n_dot_h, float power, bool use_lit_intrinsic)
{
    if (use_lit_intrinsic)
    {
        return fx_lit(n_dot_l, n_dot_h, power).yz;
    }
    float specular = n_dot_l > 0.0 && n_dot_h > 0.0 ? pow(abs(n_dot_h), power) : 0.0;
    return vec2(max(n_dot_l, 0.0), specular);
}

vec4 ps_main(ps_in input_)
{
    // compile-time arguments of the pass
    const bool use_lit_intrinsic = false;
    vec3 normal_world = normalize(input_.normal_world);
    vec3 light_world = normalize(input_.light_world);
    vec3 view_world = normalize(input_.view_world);
    vec3 halfway_world = normalize(light_world + view_world);
    vec4 gloss = texture(specular_sampler, input_.uv_texture);
    vec2 terms = blinn_phong_terms(dot(normal_world, light_world), dot(normal_world, halfway_world), specular_power * gloss.w, use_lit_intrinsic);
    vec3 color = ambient_color + diffuse_color * terms.x + specular_color * gloss.xyz * terms.y;
    return vec4(color, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2, v_TEXCOORD3));
    o_COLOR0 = fx_result;
}
