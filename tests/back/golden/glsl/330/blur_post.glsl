// ==== gaussian_blur.horizontal.vert
#version 330
// fxtool: blur_post.fx, technique gaussian_blur, pass horizontal, vertex shader vs_fullscreen (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
};
struct vs_in {
    vec4 pos_clip;
    vec2 uv_texture;
};
uniform vec2 texel_size = vec2(1.0 / 1280.0, 1.0 / 720.0);
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

vs_out vs_fullscreen(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = input_.pos_clip;
    output_.uv_texture = input_.uv_texture + 0.5 * texel_size;
    return output_;
}

void main()
{
    vs_out fx_result = vs_fullscreen(vs_in(a_POSITION0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== gaussian_blur.horizontal.frag
#version 330
// fxtool: blur_post.fx, technique gaussian_blur, pass horizontal, pixel shader ps_blur (ps_3_0)

struct ps_in {
    vec2 uv_texture;
};
uniform vec2 texel_size = vec2(1.0 / 1280.0, 1.0 / 720.0);
uniform float blur_radius = 1.5;
uniform float blur_lod = 0.0;
uniform sampler2D source_sampler;  // unit 0
const float blur_weights[5] = float[5](0.227027027, 0.1945945946, 0.1216216216, 0.0540540541, 0.0162162162);
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_blur(ps_in input_)
{
    // compile-time arguments of the pass
    const vec2 direction = vec2(1.0, 0.0);
    vec4 color = textureLod(source_sampler, vec4(input_.uv_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture, 0.0, blur_lod).w) * blur_weights[0];
    for (float i = 1.0; i < 5.0; ++i)
    {
        vec2 offset_texture = direction * texel_size * (i * blur_radius);
        color += textureLod(source_sampler, vec4(input_.uv_texture + offset_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture + offset_texture, 0.0, blur_lod).w) * blur_weights[int(i)];
        color += textureLod(source_sampler, vec4(input_.uv_texture - offset_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture - offset_texture, 0.0, blur_lod).w) * blur_weights[int(i)];
    }
    return color;
}

void main()
{
    vec4 fx_result = ps_blur(ps_in(v_TEXCOORD0));
    o_COLOR0 = fx_result;
}
// ==== gaussian_blur.vertical.vert
#version 330
// fxtool: blur_post.fx, technique gaussian_blur, pass vertical, vertex shader vs_fullscreen (vs_3_0)

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
};
struct vs_in {
    vec4 pos_clip;
    vec2 uv_texture;
};
uniform vec2 texel_size = vec2(1.0 / 1280.0, 1.0 / 720.0);
layout(location = 0) in vec4 a_POSITION0;
layout(location = 1) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;

vs_out vs_fullscreen(vs_in input_)
{
    vs_out output_;
    output_.pos_clip = input_.pos_clip;
    output_.uv_texture = input_.uv_texture + 0.5 * texel_size;
    return output_;
}

void main()
{
    vs_out fx_result = vs_fullscreen(vs_in(a_POSITION0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== gaussian_blur.vertical.frag
#version 330
// fxtool: blur_post.fx, technique gaussian_blur, pass vertical, pixel shader ps_blur (ps_3_0)

struct ps_in {
    vec2 uv_texture;
};
uniform vec2 texel_size = vec2(1.0 / 1280.0, 1.0 / 720.0);
uniform float blur_radius = 1.5;
uniform float blur_lod = 0.0;
uniform sampler2D source_sampler;  // unit 0
const float blur_weights[5] = float[5](0.227027027, 0.1945945946, 0.1216216216, 0.0540540541, 0.0162162162);
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

vec4 ps_blur(ps_in input_)
{
    // compile-time arguments of the pass
    const vec2 direction = vec2(0.0, 1.0);
    vec4 color = textureLod(source_sampler, vec4(input_.uv_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture, 0.0, blur_lod).w) * blur_weights[0];
    for (float i = 1.0; i < 5.0; ++i)
    {
        vec2 offset_texture = direction * texel_size * (i * blur_radius);
        color += textureLod(source_sampler, vec4(input_.uv_texture + offset_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture + offset_texture, 0.0, blur_lod).w) * blur_weights[int(i)];
        color += textureLod(source_sampler, vec4(input_.uv_texture - offset_texture, 0.0, blur_lod).xy, vec4(input_.uv_texture - offset_texture, 0.0, blur_lod).w) * blur_weights[int(i)];
    }
    return color;
}

void main()
{
    vec4 fx_result = ps_blur(ps_in(v_TEXCOORD0));
    o_COLOR0 = fx_result;
}
