// ==== sphere_impostors.p0.vert
#version 330
// fxtool: sphere_impostor.fx, technique sphere_impostors, pass p0, vertex shader vs_main (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec3 pos_view;
    vec3 center_view;
    vec4 color;
};
struct vs_in {
    vec4 center_world;
    vec2 corner_view;
    vec4 color;
};
uniform mat4 world_to_view;
uniform mat4 view_to_clip;
uniform float sphere_radius = 0.25;
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec2 a_TEXCOORD0;
layout(location = 2) in vec4 a_COLOR0;
out vec3 v_TEXCOORD0;
out vec3 v_TEXCOORD1;
out vec4 v_COLOR0;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    vec3 center_view = (world_to_view * input_.center_world).xyz;
    vec3 pos_view = center_view;
    pos_view.xy += input_.corner_view * (sphere_radius * 1.5);
    pos_view.z -= sphere_radius;
    output_.pos_clip = view_to_clip * vec4(pos_view, 1.0);
    output_.pos_view = pos_view;
    output_.center_view = center_view;
    output_.color = input_.color;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_TEXCOORD0, a_COLOR0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.pos_view;
    v_TEXCOORD1 = fx_result.center_view;
    v_COLOR0 = fx_result.color;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== sphere_impostors.p0.frag
#version 330
// fxtool: sphere_impostor.fx, technique sphere_impostors, pass p0, pixel shader ps_main (ps_3_0)

struct ps_out {
    vec4 color;
    float depth;
};
struct ps_in {
    vec3 pos_view;
    vec3 center_view;
    vec4 color;
};
uniform mat4 view_to_clip;
uniform vec3 light_view = vec3(0.3, 0.5, -0.8);
uniform float sphere_radius = 0.25;
in vec3 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec4 v_COLOR0;
layout(location = 0) out vec4 o_COLOR0;

ps_out ps_main(ps_in input_)
{
    ps_out output_;
    vec3 ray_view = normalize(input_.pos_view);
    float b = dot(ray_view, input_.center_view);
    float c = dot(input_.center_view, input_.center_view) - sphere_radius * sphere_radius;
    float discriminant = b * b - c;
    if (discriminant < 0.0)
    {
        discard;
    }
    vec3 hit_view = ray_view * (b - sqrt(discriminant));
    vec3 normal_view = (hit_view - input_.center_view) / sphere_radius;
    float n_dot_l = clamp(dot(normal_view, normalize(light_view)), 0.0, 1.0);
    output_.color = vec4(input_.color.xyz * (0.2 + 0.8 * n_dot_l), input_.color.w);
    vec4 hit_clip = view_to_clip * vec4(hit_view, 1.0);
    output_.depth = hit_clip.z / hit_clip.w;
    return output_;
}

void main()
{
    ps_out fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_COLOR0));
    o_COLOR0 = fx_result.color;
    gl_FragDepth = fx_result.depth;
}
