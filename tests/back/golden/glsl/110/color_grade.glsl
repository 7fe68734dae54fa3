// ==== grade_posterize.p0.vert
#version 110
// fxtool: color_grade.fx, technique grade_posterize, pass p0, vertex shader vs_fullscreen (vs_3_0)

attribute vec4 a_POSITION0;  // location 0
attribute vec2 a_TEXCOORD0;  // location 1
varying vec2 v_TEXCOORD0;

vec4 vs_fullscreen(vec4 pos_clip, inout vec2 uv_texture)
{
    return pos_clip;
}

void main()
{
    vec2 fx_arg1 = a_TEXCOORD0;
    vec4 fx_result = vs_fullscreen(a_POSITION0, fx_arg1);
    v_TEXCOORD0 = fx_arg1;
    gl_Position = fx_result;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== grade_posterize.p0.frag
#version 110
// fxtool: color_grade.fx, technique grade_posterize, pass p0, pixel shader ps_main (ps_3_0)

vec3 fx_mul_3x4_v(vec3 c0, vec3 c1, vec3 c2, vec3 c3, vec4 v) { return c0 * v.x + c1 * v.y + c2 * v.z + c3 * v.w; }

const vec3 LUMA_WEIGHTS = vec3(0.2126, 0.7152, 0.0722);
uniform vec3 color_matrix[4];  // float3x4: 4 columns per matrix
uniform float saturation;
uniform float exposure;
const float posterize_levels = 31.0;
const float vignette_strength = 0.5;
const float epsilon = 0.001;
const bool use_vignette = true;
uniform sampler2D scene_sampler;  // unit 0
uniform sampler3D lut_sampler;  // unit 1
varying vec2 v_TEXCOORD0;

float luminance(vec3 color)
{
    return dot(color, LUMA_WEIGHTS);
}

vec3 grade(vec3 color)
{
    vec3 graded = fx_mul_3x4_v(color_matrix[0], color_matrix[1], color_matrix[2], color_matrix[3], vec4(color * exposure, 1.0));
    return mix(vec3(luminance(graded)), graded, vec3(saturation));
}

vec4 grade(vec4 color)
{
    return vec4(grade(color.xyz), color.w);
}

vec3 tone_map(vec3 color)
{
    float luma = max(luminance(color), 0.0);
    float mapped_luma = luma / (1.0 + luma);
    return color * (mapped_luma / max(luma, epsilon));
}

vec4 ps_main(vec2 uv_texture)
{
    // compile-time arguments of the pass
    const bool use_lut = false;
    vec4 color = grade(texture2D(scene_sampler, uv_texture));
    vec3 mapped = tone_map(color.xyz);
    if (use_lut)
    {
        mapped = texture3D(lut_sampler, clamp(mapped, 0.0, 1.0)).xyz;
    }
    else
    {
        for (float channel = 0.0; channel < 3.0; ++channel)
        {
            mapped[int(channel)] = floor(mapped[int(channel)] * posterize_levels + 0.5) / posterize_levels;
        }
    }
    if (use_vignette)
    {
        vec2 from_center_texture = uv_texture - 0.5;
        mapped *= 1.0 - vignette_strength * dot(from_center_texture, from_center_texture) * 2.0;
    }
    return vec4(mapped, color.w);
}

void main()
{
    vec4 fx_result = ps_main(v_TEXCOORD0);
    gl_FragColor = fx_result;
}
// ==== grade_lut.p0.vert
#version 110
// fxtool: color_grade.fx, technique grade_lut, pass p0, vertex shader vs_fullscreen (vs_3_0)

attribute vec4 a_POSITION0;  // location 0
attribute vec2 a_TEXCOORD0;  // location 1
varying vec2 v_TEXCOORD0;

vec4 vs_fullscreen(vec4 pos_clip, inout vec2 uv_texture)
{
    return pos_clip;
}

void main()
{
    vec2 fx_arg1 = a_TEXCOORD0;
    vec4 fx_result = vs_fullscreen(a_POSITION0, fx_arg1);
    v_TEXCOORD0 = fx_arg1;
    gl_Position = fx_result;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== grade_lut.p0.frag
#version 110
// fxtool: color_grade.fx, technique grade_lut, pass p0, pixel shader ps_main (ps_3_0)

vec3 fx_mul_3x4_v(vec3 c0, vec3 c1, vec3 c2, vec3 c3, vec4 v) { return c0 * v.x + c1 * v.y + c2 * v.z + c3 * v.w; }

const vec3 LUMA_WEIGHTS = vec3(0.2126, 0.7152, 0.0722);
uniform vec3 color_matrix[4];  // float3x4: 4 columns per matrix
uniform float saturation;
uniform float exposure;
const float posterize_levels = 31.0;
const float vignette_strength = 0.5;
const float epsilon = 0.001;
const bool use_vignette = true;
uniform sampler2D scene_sampler;  // unit 0
uniform sampler3D lut_sampler;  // unit 1
varying vec2 v_TEXCOORD0;

float luminance(vec3 color)
{
    return dot(color, LUMA_WEIGHTS);
}

vec3 grade(vec3 color)
{
    vec3 graded = fx_mul_3x4_v(color_matrix[0], color_matrix[1], color_matrix[2], color_matrix[3], vec4(color * exposure, 1.0));
    return mix(vec3(luminance(graded)), graded, vec3(saturation));
}

vec4 grade(vec4 color)
{
    return vec4(grade(color.xyz), color.w);
}

vec3 tone_map(vec3 color)
{
    float luma = max(luminance(color), 0.0);
    float mapped_luma = luma / (1.0 + luma);
    return color * (mapped_luma / max(luma, epsilon));
}

vec4 ps_main(vec2 uv_texture)
{
    // compile-time arguments of the pass
    const bool use_lut = true;
    vec4 color = grade(texture2D(scene_sampler, uv_texture));
    vec3 mapped = tone_map(color.xyz);
    if (use_lut)
    {
        mapped = texture3D(lut_sampler, clamp(mapped, 0.0, 1.0)).xyz;
    }
    else
    {
        for (float channel = 0.0; channel < 3.0; ++channel)
        {
            mapped[int(channel)] = floor(mapped[int(channel)] * posterize_levels + 0.5) / posterize_levels;
        }
    }
    if (use_vignette)
    {
        vec2 from_center_texture = uv_texture - 0.5;
        mapped *= 1.0 - vignette_strength * dot(from_center_texture, from_center_texture) * 2.0;
    }
    return vec4(mapped, color.w);
}

void main()
{
    vec4 fx_result = ps_main(v_TEXCOORD0);
    gl_FragColor = fx_result;
}
