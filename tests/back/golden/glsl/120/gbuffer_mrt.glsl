// ==== gbuffer.fill.vert
#version 120
// fxtool: gbuffer_mrt.fx, technique gbuffer, pass fill, vertex shader vs_main (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_view;
    float depth_view;
};
struct vs_in {
    vec4 pos_object;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform mat4 object_to_view;
uniform mat4 object_to_clip;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_NORMAL0;  // location 1
attribute vec2 a_TEXCOORD0;  // location 2
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying float v_TEXCOORD2;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = object_to_clip * input_.pos_object;
    output_.uv_texture = input_.uv_texture;
    output_.normal_view = mat3(object_to_view) * input_.normal_object;
    output_.depth_view = (object_to_view * input_.pos_object).z;
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_view;
    v_TEXCOORD2 = fx_result.depth_view;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== gbuffer.fill.frag
#version 120
// fxtool: gbuffer_mrt.fx, technique gbuffer, pass fill, pixel shader ps_main (ps_3_0)

struct ps_out {
    vec4 albedo_gloss;
    vec4 normal_depth;
};
struct ps_in {
    vec2 uv_texture;
    vec3 normal_view;
    float depth_view;
};
uniform float far_plane = 500.0;
uniform vec3 albedo_tint = vec3(1.0, 1.0, 1.0);
uniform float gloss = 0.5;
uniform sampler2D albedo_sampler;  // unit 0
uniform sampler2D cavity_sampler;  // unit 1
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying float v_TEXCOORD2;

void apply_cavity(inout vec3 albedo, inout float surface_gloss, float cavity)
{
    albedo *= cavity;
    surface_gloss *= cavity * cavity;
}

void encode_gbuffer(vec3 albedo, float surface_gloss, vec3 normal_view, float depth_view, out vec4 albedo_gloss, out vec4 normal_depth)
{
    albedo_gloss = vec4(albedo, surface_gloss);
    normal_depth.xyz = normal_view * 0.5 + 0.5;
    normal_depth.w = depth_view / far_plane;
}

ps_out ps_main(ps_in input_)
{
    ps_out output_;
    vec3 albedo = texture2D(albedo_sampler, input_.uv_texture).xyz * albedo_tint;
    float surface_gloss = gloss;
    apply_cavity(albedo, surface_gloss, texture2D(cavity_sampler, input_.uv_texture).x);
    encode_gbuffer(albedo, surface_gloss, normalize(input_.normal_view), input_.depth_view, output_.albedo_gloss, output_.normal_depth);
    return output_;
}

void main()
{
    ps_out fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1, v_TEXCOORD2));
    gl_FragData[0] = fx_result.albedo_gloss;
    gl_FragData[1] = fx_result.normal_depth;
}
