// ==== oren_nayar_rewrite.p0.vert
#version 330
// fxtool: oren_nayar.fx, technique oren_nayar_rewrite, pass p0, vertex shader vs_main (vs_3_0)

struct vs_out {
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
uniform vec3 light_pos_world = vec3(0.0, 10.0, 10.0);
uniform vec3 eye_pos_world;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec3 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec3 v_TEXCOORD2;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    output_.light_world = light_pos_world - pos_world.xyz;
    output_.view_world = eye_pos_world - pos_world.xyz;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.normal_world;
    v_TEXCOORD1 = fx_result.light_world;
    v_TEXCOORD2 = fx_result.view_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== oren_nayar_rewrite.p0.frag
#version 330
// fxtool: oren_nayar.fx, technique oren_nayar_rewrite, pass p0, pixel shader ps_main (ps_3_0)

struct ps_in {
    vec3 normal_world;
    vec3 light_world;
    vec3 view_world;
};
uniform vec3 light_color = vec3(1.0, 1.0, 1.0);
uniform vec3 albedo = vec3(0.8, 0.8, 0.8);
uniform float roughness = 0.5;
in vec3 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_main(ps_in input_)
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
    return vec4(albedo * light_color * diffuse, 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    o_COLOR0 = fx_result;
}
