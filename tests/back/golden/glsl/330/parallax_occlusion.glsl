// ==== parallax_occlusion.p0.vert
#version 330
// fxtool: parallax_occlusion.fx, technique parallax_occlusion, pass p0, vertex shader vs_main (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 view_tangent;
    vec3 light_tangent;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec3 tangent_object;
    vec3 binormal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_clip;
uniform mat4 world_to_object;
uniform vec3 eye_pos_world;
uniform vec3 light_world = vec3(-0.3, 0.8, 0.5);
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec3 a_NORMAL0;
layout(location = 2) in vec3 a_TANGENT0;
layout(location = 3) in vec3 a_BINORMAL0;
layout(location = 4) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec3 v_TEXCOORD2;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    mat3 tangent_to_object = mat3(input_.tangent_object, input_.binormal_object, input_.normal_object);
    mat3 object_to_tangent = transpose(tangent_to_object);
    vec3 eye_pos_object = (world_to_object * vec4(eye_pos_world, 1.0)).xyz;
    vec3 light_object = mat3(world_to_object) * light_world;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.view_tangent = object_to_tangent * (eye_pos_object - input_.pos_object.xyz);
    output_.light_tangent = object_to_tangent * light_object;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TANGENT0, a_BINORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.view_tangent;
    v_TEXCOORD2 = fx_result.light_tangent;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== parallax_occlusion.p0.frag
#version 330
// fxtool: parallax_occlusion.fx, technique parallax_occlusion, pass p0, pixel shader ps_main (ps_3_0)

struct ps_in {
    vec2 uv_texture;
    vec3 view_tangent;
    vec3 light_tangent;
};
uniform float height_scale = 0.04;
uniform float min_steps = 8.0;
uniform float max_steps = 32.0;
const float refine_steps = 4.0;
uniform sampler2D color_sampler;  // unit 0
uniform sampler2D height_sampler;  // unit 1
in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_main(ps_in input_)
{
    vec3 view_tangent = normalize(input_.view_tangent);
    vec2 ddx_texture = dFdx(input_.uv_texture);
    vec2 ddy_texture = -dFdy(input_.uv_texture);
    float step_count = trunc(mix(max_steps, min_steps, clamp(view_tangent.z, 0.0, 1.0)));
    float layer_step = 1.0 / step_count;
    vec2 delta_texture = -view_tangent.xy / max(view_tangent.z, 0.1) * height_scale * layer_step;
    vec2 uv_texture = input_.uv_texture;
    float layer_height = 1.0;
    float surface_height = textureLod(height_sampler, vec4(uv_texture, 0.0, 0.0).xy, vec4(uv_texture, 0.0, 0.0).w).x;
    float step_index = 0.0;
    while (step_index < step_count)
    {
        if (surface_height >= layer_height)
        {
            break;
        }
        layer_height -= layer_step;
        uv_texture += delta_texture;
        surface_height = textureLod(height_sampler, vec4(uv_texture, 0.0, 0.0).xy, vec4(uv_texture, 0.0, 0.0).w).x;
        step_index++;
    }
    vec2 delta = delta_texture;
    float delta_height = layer_step;
    float refine_index = 0.0;
    do
    {
        delta *= 0.5;
        delta_height *= 0.5;
        float direction = surface_height >= layer_height ? -1.0 : 1.0;
        uv_texture += direction * delta;
        layer_height -= direction * delta_height;
        surface_height = textureLod(height_sampler, vec4(uv_texture, 0.0, 0.0).xy, vec4(uv_texture, 0.0, 0.0).w).x;
        refine_index++;
    }
    while (refine_index < refine_steps);
    vec3 albedo = textureGrad(color_sampler, uv_texture, ddx_texture, ddy_texture).xyz;
    float n_dot_l = clamp(normalize(input_.light_tangent).z, 0.0, 1.0);
    return vec4(albedo * (0.2 + 0.8 * n_dot_l), 1.0);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    o_COLOR0 = fx_result;
}
