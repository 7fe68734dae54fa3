// ==== vertex_lit_1.p0.vert
#version 330
// fxtool: point_lights.fx, technique vertex_lit_1, pass p0, vertex shader vs_main (vs_2_0)

struct vs_out_gouraud {
    vec4 pos_clip;
    vec4 diffuse;
    vec4 specular;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform vec3 ambient_color = vec3(0.05, 0.05, 0.08);
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 eye_pos_world;
uniform vec3 light_pos_world[4];
uniform vec3 light_color[4];
uniform float light_radius[4];
uniform float specular_power = 32.0;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec4 v_COLOR0;
out vec4 v_COLOR1;

float distance_falloff(float dist, float radius)
{
    float window = clamp(1.0 - dist / radius * (dist / radius), 0.0, 1.0);
    return window * window;
}

float blinn_phong(vec3 normal_world, vec3 light_world, vec3 view_world, float power)
{
    vec3 halfway_world = normalize(light_world + view_world);
    float n_dot_h = clamp(dot(normal_world, halfway_world), 0.0, 1.0);
    return dot(normal_world, light_world) > 0.0 ? pow(abs(n_dot_h), power) : 0.0;
}

vs_out_gouraud vs_main(vs_in input_)
{
    // compile-time arguments of the pass
    const float light_count = 1.0;
    const bool use_specular = true;
    vs_out_gouraud output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    vec3 normal_world = normalize(mat3(object_to_world) * input_.normal_object);
    vec3 view_world = normalize(eye_pos_world - pos_world.xyz);
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.diffuse = vec4(ambient_color, 1.0);
    output_.specular = vec4(0.0);
    for (float i = 0.0; i < light_count; i++)
    {
        vec3 light_world = light_pos_world[int(i)] - pos_world.xyz;
        float falloff = distance_falloff(length(light_world), light_radius[int(i)]);
        light_world = normalize(light_world);
        output_.diffuse.xyz += light_color[int(i)] * (clamp(dot(normal_world, light_world), 0.0, 1.0) * falloff);
        if (use_specular)
        {
            float specular = blinn_phong(normal_world, light_world, view_world, specular_power);
            output_.specular.xyz += light_color[int(i)] * (specular * falloff);
        }
    }
    return output_;
}

void main()
{
    vs_out_gouraud fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_COLOR0 = fx_result.diffuse;
    v_COLOR1 = fx_result.specular;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== vertex_lit_1.p0.frag
#version 330
// fxtool: point_lights.fx, technique vertex_lit_1, pass p0, pixel shader ps_gouraud (ps_2_0)

uniform vec3 albedo = vec3(0.8, 0.8, 0.8);
in vec4 v_COLOR0;
in vec4 v_COLOR1;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_gouraud(vec4 diffuse, vec4 specular)
{
    return vec4(albedo * diffuse.xyz + specular.xyz, 1.0);
}

void main()
{
    vec4 fx_result = ps_gouraud(v_COLOR0, v_COLOR1);
    o_COLOR0 = fx_result;
}
// ==== vertex_lit_4_diffuse.p0.vert
#version 330
// fxtool: point_lights.fx, technique vertex_lit_4_diffuse, pass p0, vertex shader vs_main (vs_2_0)

struct vs_out_gouraud {
    vec4 pos_clip;
    vec4 diffuse;
    vec4 specular;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform vec3 ambient_color = vec3(0.05, 0.05, 0.08);
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform vec3 eye_pos_world;
uniform vec3 light_pos_world[4];
uniform vec3 light_color[4];
uniform float light_radius[4];
uniform float specular_power = 32.0;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec4 v_COLOR0;
out vec4 v_COLOR1;

float distance_falloff(float dist, float radius)
{
    float window = clamp(1.0 - dist / radius * (dist / radius), 0.0, 1.0);
    return window * window;
}

float blinn_phong(vec3 normal_world, vec3 light_world, vec3 view_world, float power)
{
    vec3 halfway_world = normalize(light_world + view_world);
    float n_dot_h = clamp(dot(normal_world, halfway_world), 0.0, 1.0);
    return dot(normal_world, light_world) > 0.0 ? pow(abs(n_dot_h), power) : 0.0;
}

vs_out_gouraud vs_main(vs_in input_)
{
    // compile-time arguments of the pass
    const float light_count = 4.0;
    const bool use_specular = false;
    vs_out_gouraud output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    vec3 normal_world = normalize(mat3(object_to_world) * input_.normal_object);
    vec3 view_world = normalize(eye_pos_world - pos_world.xyz);
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.diffuse = vec4(ambient_color, 1.0);
    output_.specular = vec4(0.0);
    for (float i = 0.0; i < light_count; i++)
    {
        vec3 light_world = light_pos_world[int(i)] - pos_world.xyz;
        float falloff = distance_falloff(length(light_world), light_radius[int(i)]);
        light_world = normalize(light_world);
        output_.diffuse.xyz += light_color[int(i)] * (clamp(dot(normal_world, light_world), 0.0, 1.0) * falloff);
        if (use_specular)
        {
            float specular = blinn_phong(normal_world, light_world, view_world, specular_power);
            output_.specular.xyz += light_color[int(i)] * (specular * falloff);
        }
    }
    return output_;
}

void main()
{
    vs_out_gouraud fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_COLOR0 = fx_result.diffuse;
    v_COLOR1 = fx_result.specular;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== vertex_lit_4_diffuse.p0.frag
#version 330
// fxtool: point_lights.fx, technique vertex_lit_4_diffuse, pass p0, pixel shader ps_gouraud (ps_2_0)

uniform vec3 albedo = vec3(0.8, 0.8, 0.8);
in vec4 v_COLOR0;
in vec4 v_COLOR1;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_gouraud(vec4 diffuse, vec4 specular)
{
    return vec4(albedo * diffuse.xyz + specular.xyz, 1.0);
}

void main()
{
    vec4 fx_result = ps_gouraud(v_COLOR0, v_COLOR1);
    o_COLOR0 = fx_result;
}
// ==== pixel_lit.p0.vert
#version 330
// fxtool: point_lights.fx, technique pixel_lit, pass p0, vertex shader vs_per_pixel (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec3 pos_world;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

vs_out vs_per_pixel(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.pos_world = (object_to_world * input_.pos_object).xyz;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_per_pixel(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.pos_world;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== pixel_lit.p0.frag
#version 330
// fxtool: point_lights.fx, technique pixel_lit, pass p0, pixel shader ps_per_pixel (ps_3_0)

struct ps_in {
    vec3 pos_world;
    vec3 normal_world;
};
uniform vec3 ambient_color = vec3(0.05, 0.05, 0.08);
uniform vec3 eye_pos_world;
uniform vec3 light_pos_world[4];
uniform vec3 light_color[4];
uniform float light_radius[4];
uniform float light_count_active = 2.0;
uniform vec3 albedo = vec3(0.8, 0.8, 0.8);
uniform float specular_power = 32.0;
in vec3 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

float distance_falloff(float dist, float radius)
{
    float window = clamp(1.0 - dist / radius * (dist / radius), 0.0, 1.0);
    return window * window;
}

float blinn_phong(vec3 normal_world, vec3 light_world, vec3 view_world, float power)
{
    vec3 halfway_world = normalize(light_world + view_world);
    float n_dot_h = clamp(dot(normal_world, halfway_world), 0.0, 1.0);
    return dot(normal_world, light_world) > 0.0 ? pow(abs(n_dot_h), power) : 0.0;
}

vec4 ps_per_pixel(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    vec3 view_world = normalize(eye_pos_world - input_.pos_world);
    vec3 color = ambient_color * albedo;
    for (float i = 0.0; i < 4.0; i++)
    {
        if (i >= light_count_active)
        {
            break;
        }
        vec3 light_world = light_pos_world[int(i)] - input_.pos_world;
        float dist = length(light_world);
        if (dist >= light_radius[int(i)])
        {
            continue;
        }
        light_world /= dist;
        float falloff = distance_falloff(dist, light_radius[int(i)]);
        float specular = blinn_phong(normal_world, light_world, view_world, specular_power);
        color += light_color[int(i)] * (albedo * clamp(dot(normal_world, light_world), 0.0, 1.0) + specular) * falloff;
    }
    return vec4(color, 1.0);
}

void main()
{
    vec4 fx_result = ps_per_pixel(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    o_COLOR0 = fx_result;
}
