// ==== shadow_depth.p0.vert
#version 330
// fxtool: shadow_map.fx, technique shadow_depth, pass p0, vertex shader vs_depth (vs_2_0)

struct vs_out_depth {
    vec4 pos_light_clip;
    vec2 depth_light_clip;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_light_clip;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec2 v_TEXCOORD0;

vs_out_depth vs_depth(vs_in input_)
{
    vs_out_depth output_;
    output_.pos_light_clip = object_to_light_clip * input_.pos_object;
    output_.depth_light_clip = output_.pos_light_clip.zw;
    return output_;
}

void main()
{
    vs_out_depth fx_result = vs_depth(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_light_clip;
    v_TEXCOORD0 = fx_result.depth_light_clip;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== shadow_depth.p0.frag
#version 330
// fxtool: shadow_map.fx, technique shadow_depth, pass p0, pixel shader ps_depth (ps_2_0)

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_depth(vec2 depth_light_clip)
{
    return vec4(depth_light_clip.x / depth_light_clip.y);
}

void main()
{
    vec4 fx_result = ps_depth(v_TEXCOORD0);
    o_COLOR0 = fx_result;
}
// ==== shadow_receiver.p0.vert
#version 330
// fxtool: shadow_map.fx, technique shadow_receiver, pass p0, vertex shader vs_receiver (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec4 pos_shadow_texture;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
};
uniform mat4 object_to_world;
uniform mat4 object_to_clip;
uniform mat4 world_to_shadow_texture;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
out vec4 v_TEXCOORD0;
out vec3 v_TEXCOORD1;

vs_out vs_receiver(vs_in input_)
{
    vs_out output_;
    vec4 pos_world = object_to_world * input_.pos_object;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.pos_shadow_texture = world_to_shadow_texture * pos_world;
    output_.normal_world = mat3(object_to_world) * input_.normal_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_receiver(vs_in(a_POSITION0, a_NORMAL0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.pos_shadow_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== shadow_receiver.p0.frag
#version 330
// fxtool: shadow_map.fx, technique shadow_receiver, pass p0, pixel shader ps_receiver (ps_3_0)

struct ps_in {
    vec4 pos_shadow_texture;
    vec3 normal_world;
};
uniform vec3 light_world = vec3(0.3, 0.9, 0.3);
uniform vec3 light_color = vec3(1.0, 0.95, 0.85);
uniform vec3 ambient_color = vec3(0.15, 0.17, 0.2);
uniform float depth_bias = 0.0015;
uniform vec2 shadow_texel_size = vec2(1.0 / 1024.0, 1.0 / 1024.0);
uniform sampler2D shadow_sampler;  // unit 0
const vec2 pcf_offsets[4] = vec2[4](vec2(vec2(-0.5, -0.5).x, vec2(-0.5, -0.5).y), vec2(vec2(0.5, -0.5).x, vec2(0.5, -0.5).y), vec2(vec2(-0.5, 0.5).x, vec2(-0.5, 0.5).y), vec2(vec2(0.5, 0.5).x, vec2(0.5, 0.5).y));
in vec4 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_receiver(ps_in input_)
{
    vec4 pos_shadow_texture = input_.pos_shadow_texture;
    float depth_receiver = pos_shadow_texture.z / pos_shadow_texture.w - depth_bias;
    float lit_fraction = 0.0;
    for (float i = 0.0; i < 4.0; i++)
    {
        vec4 offset_texture = vec4(pcf_offsets[int(i)] * shadow_texel_size * pos_shadow_texture.w, 0.0, 0.0);
        float depth_occluder = textureProj(shadow_sampler, (pos_shadow_texture + offset_texture)).x;
        lit_fraction += depth_receiver <= depth_occluder ? 0.25 : 0.0;
    }
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    return vec4(ambient_color + light_color * (n_dot_l * lit_fraction), 1.0);
}

void main()
{
    vec4 fx_result = ps_receiver(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    o_COLOR0 = fx_result;
}
