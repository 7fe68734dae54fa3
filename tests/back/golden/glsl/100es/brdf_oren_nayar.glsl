// ==== on_angle.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique on_angle, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== on_angle.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique on_angle, pass p0, pixel shader ps_on_angle (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec4 ps_on_angle(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    vec3 view = normalize(input_.view_world);
    float theta_i = acos(dot(normal, light));
    float theta_r = acos(dot(normal, view));
    vec3 light_plane = normalize(light - dot(normal, light) * normal);
    vec3 view_plane = normalize(view - dot(normal, view) * normal);
    float cos_phi_diff = dot(light_plane, view_plane);
    float alpha = max(theta_i, theta_r);
    float beta = min(theta_i, theta_r);
    float sigma2 = roughness * roughness;
    float a = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
    float b = 0.45 * sigma2 / (sigma2 + 0.09);
    float diffuse = clamp(dot(normal, light), 0.0, 1.0) * (a + b * max(0.0, cos_phi_diff) * sin(alpha) * tan(beta));
    return vec4(albedo * diffuse, 1.0);
}

void main()
{
    vec4 fx_result = ps_on_angle(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== on_rewrite.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique on_rewrite, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== on_rewrite.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique on_rewrite, pass p0, pixel shader ps_on_rewrite (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec4 ps_on_rewrite(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    vec3 view = normalize(input_.view_world);
    float roughness2 = roughness * roughness;
    vec2 oren_nayar_fraction = roughness2 / (roughness2 + vec2(0.33, 0.09));
    vec2 oren_nayar = vec2(1.0, 0.0) + vec2(-0.5, 0.45) * oren_nayar_fraction;
    vec2 cos_theta = clamp(vec2(dot(normal, light), dot(normal, view)), 0.0, 1.0);
    vec2 cos_theta2 = cos_theta * cos_theta;
    float sin_theta = sqrt((1.0 - cos_theta2.x) * (1.0 - cos_theta2.y));
    vec3 light_plane = normalize(light - cos_theta.x * normal);
    vec3 view_plane = normalize(view - cos_theta.y * normal);
    float cos_phi = clamp(dot(light_plane, view_plane), 0.0, 1.0);
    float diffuse_oren_nayar = cos_phi * sin_theta / max(cos_theta.x, cos_theta.y);
    float diffuse = cos_theta.x * (oren_nayar.x + oren_nayar.y * diffuse_oren_nayar);
    return vec4(albedo * diffuse, 1.0);
}

void main()
{
    vec4 fx_result = ps_on_rewrite(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== on_dot.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique on_dot, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== on_dot.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique on_dot, pass p0, pixel shader ps_on_dot (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec3 safe_normalize(vec3 v)
{
    return v * inversesqrt(max(dot(v, v), 1.0e-30));
}

vec4 ps_on_dot(ps_in input_)
{
    vec3 normal = safe_normalize(input_.normal_world);
    vec3 light = safe_normalize(input_.light_world);
    vec3 view = safe_normalize(input_.view_world);
    float n_dot_l = clamp(dot(normal, light), 0.0, 1.0);
    float n_dot_v = clamp(dot(normal, view), 0.0, 1.0);
    float s = dot(light, view) - n_dot_l * n_dot_v;
    float t = max(max(n_dot_l, n_dot_v), 1.0e-07);
    float sigma = min(roughness, 1000.0);
    float sigma2 = sigma * sigma;
    float a = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
    float b = 0.45 * sigma2 / (sigma2 + 0.09);
    float diffuse = n_dot_l * (a + b * max(0.0, s) / t);
    return vec4(albedo * diffuse, 1.0);
}

void main()
{
    vec4 fx_result = ps_on_dot(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== on_fujii.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique on_fujii, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== on_fujii.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique on_fujii, pass p0, pixel shader ps_on_fujii (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
const float PI = 3.14159265358979;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec4 ps_on_fujii(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    vec3 view = normalize(input_.view_world);
    float n_dot_l = clamp(dot(normal, light), 0.0, 1.0);
    float n_dot_v = clamp(dot(normal, view), 0.0, 1.0);
    float s = dot(light, view) - n_dot_l * n_dot_v;
    float t = s > 0.0 ? max(n_dot_l, n_dot_v) : 1.0;
    float a = 1.0 / (1.0 + (PI / 2.0 - 2.0 / 3.0) * roughness);
    float b = roughness * a;
    float diffuse = n_dot_l * (a + b * s / t);
    return vec4(albedo * diffuse, 1.0);
}

void main()
{
    vec4 fx_result = ps_on_fujii(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== eon_exact.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique eon_exact, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== eon_exact.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique eon_exact, pass p0, pixel shader ps_eon_exact (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
const float PI = 3.14159265358979;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

float eon_albedo_exact(float mu, float r)
{
    float ha_fon = 1.0 / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * r);
    float b_fon = r * ha_fon;
    float si = sqrt(1.0 - mu * mu);
    float g = si * (acos(mu) - si * mu) + 2.0 / 3.0 * (si / mu * (1.0 - si * si * si) - si);
    return ha_fon + b_fon / PI * g;
}

float eon_albedo_approx(float mu, float r)
{
    float mu_comp = 1.0 - mu;
    float g_over_pi = mu_comp * (0.0571085289 + mu_comp * (0.491881867 + mu_comp * (-0.332181442 + mu_comp * 0.0714429953)));
    return (1.0 + r * g_over_pi) / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * r);
}

vec3 eon_diffuse(vec3 normal, vec3 light, vec3 view, bool exact)
{
    float mu_i = clamp(dot(normal, light), 0.0, 1.0);
    float mu_o = clamp(dot(normal, view), 0.0, 1.0);
    float s = dot(light, view) - mu_i * mu_o;
    float s_over_t = s > 0.0 ? s / max(mu_i, mu_o) : s;
    float ha_fon = 1.0 / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * roughness);
    vec3 f_ss = albedo * ha_fon * (1.0 + roughness * s_over_t);
    float e_o = exact ? eon_albedo_exact(mu_o, roughness) : eon_albedo_approx(mu_o, roughness);
    float e_i = exact ? eon_albedo_exact(mu_i, roughness) : eon_albedo_approx(mu_i, roughness);
    float e_avg = ha_fon * (1.0 + (2.0 / 3.0 - 28.0 / (15.0 * PI)) * roughness);
    vec3 albedo_ms = albedo * albedo * e_avg / (1.0 - albedo * (1.0 - e_avg));
    vec3 f_ms = albedo_ms * max(1.0e-07, 1.0 - e_o) * max(1.0e-07, 1.0 - e_i) / max(1.0e-07, 1.0 - e_avg);
    return mu_i * (f_ss + f_ms);
}

vec4 ps_eon_exact(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    vec3 view = normalize(input_.view_world);
    return vec4(eon_diffuse(normal, light, view, true), 1.0);
}

void main()
{
    vec4 fx_result = ps_eon_exact(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== eon_approx.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique eon_approx, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== eon_approx.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique eon_approx, pass p0, pixel shader ps_eon_approx (ps_3_0)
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
    vec3 view_world;
};
uniform float roughness;
uniform vec3 albedo;
const float PI = 3.14159265358979;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

float eon_albedo_exact(float mu, float r)
{
    float ha_fon = 1.0 / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * r);
    float b_fon = r * ha_fon;
    float si = sqrt(1.0 - mu * mu);
    float g = si * (acos(mu) - si * mu) + 2.0 / 3.0 * (si / mu * (1.0 - si * si * si) - si);
    return ha_fon + b_fon / PI * g;
}

float eon_albedo_approx(float mu, float r)
{
    float mu_comp = 1.0 - mu;
    float g_over_pi = mu_comp * (0.0571085289 + mu_comp * (0.491881867 + mu_comp * (-0.332181442 + mu_comp * 0.0714429953)));
    return (1.0 + r * g_over_pi) / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * r);
}

vec3 eon_diffuse(vec3 normal, vec3 light, vec3 view, bool exact)
{
    float mu_i = clamp(dot(normal, light), 0.0, 1.0);
    float mu_o = clamp(dot(normal, view), 0.0, 1.0);
    float s = dot(light, view) - mu_i * mu_o;
    float s_over_t = s > 0.0 ? s / max(mu_i, mu_o) : s;
    float ha_fon = 1.0 / (1.0 + (0.5 - 2.0 / (3.0 * PI)) * roughness);
    vec3 f_ss = albedo * ha_fon * (1.0 + roughness * s_over_t);
    float e_o = exact ? eon_albedo_exact(mu_o, roughness) : eon_albedo_approx(mu_o, roughness);
    float e_i = exact ? eon_albedo_exact(mu_i, roughness) : eon_albedo_approx(mu_i, roughness);
    float e_avg = ha_fon * (1.0 + (2.0 / 3.0 - 28.0 / (15.0 * PI)) * roughness);
    vec3 albedo_ms = albedo * albedo * e_avg / (1.0 - albedo * (1.0 - e_avg));
    vec3 f_ms = albedo_ms * max(1.0e-07, 1.0 - e_o) * max(1.0e-07, 1.0 - e_i) / max(1.0e-07, 1.0 - e_avg);
    return mu_i * (f_ss + f_ms);
}

vec4 ps_eon_approx(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    vec3 view = normalize(input_.view_world);
    return vec4(eon_diffuse(normal, light, view, false), 1.0);
}

void main()
{
    vec4 fx_result = ps_eon_approx(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
// ==== lambert.p0.vert
#version 100
// fxtool: oren_nayar.fx, technique lambert, pass p0, vertex shader vs_main (vs_3_0)
precision highp float;
precision highp int;

struct ps_in {
    vec4 pos_clip;
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 light_pos_world;
uniform vec3 eye_pos_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

ps_in vs_main(vs_in input_)
{
    ps_in output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * input_.normal_object;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    ps_in fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== lambert.p0.frag
#version 100
// fxtool: oren_nayar.fx, technique lambert, pass p0, pixel shader ps_lambert (ps_3_0)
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
    vec3 view_world;
};
uniform vec3 albedo;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

vec4 ps_lambert(ps_in input_)
{
    vec3 normal = normalize(input_.normal_world);
    vec3 light = normalize(input_.light_world);
    return vec4(albedo * clamp(dot(normal, light), 0.0, 1.0), 1.0);
}

void main()
{
    vec4 fx_result = ps_lambert(ps_in(gl_FragCoord, v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragColor = fx_result;
}
