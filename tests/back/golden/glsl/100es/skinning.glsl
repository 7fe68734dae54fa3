// ==== skinned_2_bones.p0.vert
#version 100
// fxtool: skinning.fx, technique skinned_2_bones, pass p0, vertex shader vs_skin (vs_2_0)
precision highp float;
precision highp int;

vec4 fx_trunc(vec4 x) { return sign(x) * floor(abs(x)); }
vec3 fx_mul_v_4x3(vec4 v, vec4 c0, vec4 c1, vec4 c2) { return vec3(dot(v, c0), dot(v, c1), dot(v, c2)); }
vec3 fx_mul_v_3x3(vec3 v, vec3 c0, vec3 c1, vec3 c2) { return vec3(dot(v, c0), dot(v, c1), dot(v, c2)); }

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 blend_weights;
    vec4 blend_indices;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform vec4 bones[78];  // float4x3[26]: 3 columns per matrix
uniform mat4 object_to_clip;
uniform mat4 object_to_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_BLENDWEIGHT0;  // location 1
attribute vec4 a_BLENDINDICES0;  // location 2
attribute vec3 a_NORMAL0;  // location 3
attribute vec2 a_TEXCOORD0;  // location 4
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vs_out vs_skin(vs_in input_)
{
    // compile-time arguments of the pass
    const float bone_count = 2.0;
    vs_out output_;
    vec4 indices = fx_trunc(input_.blend_indices.zyxw * 255.001953);
    vec3 pos_object = vec3(0.0);
    vec3 normal_object = vec3(0.0);
    float last_weight = 1.0;
    for (float i = 0.0; i < bone_count - 1.0; i++)
    {
        float weight = input_.blend_weights[int(i)];
        last_weight -= weight;
        pos_object += fx_mul_v_4x3(input_.pos_object, bones[3 * int(indices[int(i)]) + 0], bones[3 * int(indices[int(i)]) + 1], bones[3 * int(indices[int(i)]) + 2]) * weight;
        normal_object += fx_mul_v_3x3(input_.normal_object, bones[3 * int(indices[int(i)]) + 0].xyz, bones[3 * int(indices[int(i)]) + 1].xyz, bones[3 * int(indices[int(i)]) + 2].xyz) * weight;
    }
    pos_object += fx_mul_v_4x3(input_.pos_object, bones[3 * int(indices[int(bone_count - 1.0)]) + 0], bones[3 * int(indices[int(bone_count - 1.0)]) + 1], bones[3 * int(indices[int(bone_count - 1.0)]) + 2]) * last_weight;
    normal_object += fx_mul_v_3x3(input_.normal_object, bones[3 * int(indices[int(bone_count - 1.0)]) + 0].xyz, bones[3 * int(indices[int(bone_count - 1.0)]) + 1].xyz, bones[3 * int(indices[int(bone_count - 1.0)]) + 2].xyz) * last_weight;
    output_.pos_clip = object_to_clip * vec4(pos_object, 1.0);
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * normal_object;
    output_.uv_texture = input_.uv_texture;
    return output_;
}

void main()
{
    vs_out fx_result = vs_skin(vs_in(a_POSITION0, a_BLENDWEIGHT0, a_BLENDINDICES0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== skinned_2_bones.p0.frag
#version 100
// fxtool: skinning.fx, technique skinned_2_bones, pass p0, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world;
uniform vec3 light_color;
uniform vec3 ambient_color;
uniform sampler2D skin_sampler;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    vec4 albedo = texture2D(skin_sampler, input_.uv_texture);
    return vec4(albedo.xyz * (ambient_color + light_color * n_dot_l), albedo.w);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
// ==== skinned_4_bones.p0.vert
#version 100
// fxtool: skinning.fx, technique skinned_4_bones, pass p0, vertex shader vs_skin (vs_2_0)
precision highp float;
precision highp int;

vec4 fx_trunc(vec4 x) { return sign(x) * floor(abs(x)); }
vec3 fx_mul_v_4x3(vec4 v, vec4 c0, vec4 c1, vec4 c2) { return vec3(dot(v, c0), dot(v, c1), dot(v, c2)); }
vec3 fx_mul_v_3x3(vec3 v, vec3 c0, vec3 c1, vec3 c2) { return vec3(dot(v, c0), dot(v, c1), dot(v, c2)); }

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec3 blend_weights;
    vec4 blend_indices;
    vec3 normal_object;
    vec2 uv_texture;
};
uniform vec4 bones[78];  // float4x3[26]: 3 columns per matrix
uniform mat4 object_to_clip;
uniform mat4 object_to_world;
attribute vec4 a_POSITION0;  // location 0
attribute vec3 a_BLENDWEIGHT0;  // location 1
attribute vec4 a_BLENDINDICES0;  // location 2
attribute vec3 a_NORMAL0;  // location 3
attribute vec2 a_TEXCOORD0;  // location 4
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vs_out vs_skin(vs_in input_)
{
    // compile-time arguments of the pass
    const float bone_count = 4.0;
    vs_out output_;
    vec4 indices = fx_trunc(input_.blend_indices.zyxw * 255.001953);
    vec3 pos_object = vec3(0.0);
    vec3 normal_object = vec3(0.0);
    float last_weight = 1.0;
    for (float i = 0.0; i < bone_count - 1.0; i++)
    {
        float weight = input_.blend_weights[int(i)];
        last_weight -= weight;
        pos_object += fx_mul_v_4x3(input_.pos_object, bones[3 * int(indices[int(i)]) + 0], bones[3 * int(indices[int(i)]) + 1], bones[3 * int(indices[int(i)]) + 2]) * weight;
        normal_object += fx_mul_v_3x3(input_.normal_object, bones[3 * int(indices[int(i)]) + 0].xyz, bones[3 * int(indices[int(i)]) + 1].xyz, bones[3 * int(indices[int(i)]) + 2].xyz) * weight;
    }
    pos_object += fx_mul_v_4x3(input_.pos_object, bones[3 * int(indices[int(bone_count - 1.0)]) + 0], bones[3 * int(indices[int(bone_count - 1.0)]) + 1], bones[3 * int(indices[int(bone_count - 1.0)]) + 2]) * last_weight;
    normal_object += fx_mul_v_3x3(input_.normal_object, bones[3 * int(indices[int(bone_count - 1.0)]) + 0].xyz, bones[3 * int(indices[int(bone_count - 1.0)]) + 1].xyz, bones[3 * int(indices[int(bone_count - 1.0)]) + 2].xyz) * last_weight;
    output_.pos_clip = object_to_clip * vec4(pos_object, 1.0);
    output_.normal_world = mat3(object_to_world[0].xyz, object_to_world[1].xyz, object_to_world[2].xyz) * normal_object;
    output_.uv_texture = input_.uv_texture;
    return output_;
}

void main()
{
    vs_out fx_result = vs_skin(vs_in(a_POSITION0, a_BLENDWEIGHT0, a_BLENDINDICES0, a_NORMAL0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== skinned_4_bones.p0.frag
#version 100
// fxtool: skinning.fx, technique skinned_4_bones, pass p0, pixel shader ps_main (ps_2_0)
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
precision highp sampler2D;
precision highp samplerCube;
#else
precision mediump float;
#endif

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world;
uniform vec3 light_color;
uniform vec3 ambient_color;
uniform sampler2D skin_sampler;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = clamp(dot(normal_world, normalize(light_world)), 0.0, 1.0);
    vec4 albedo = texture2D(skin_sampler, input_.uv_texture);
    return vec4(albedo.xyz * (ambient_color + light_color * n_dot_l), albedo.w);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
