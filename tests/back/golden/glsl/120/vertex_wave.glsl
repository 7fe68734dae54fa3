// ==== waving_flag.p0.vert
#version 120
// fxtool: vertex_wave.fx, technique waving_flag, pass p0, vertex shader vs_main (vs_2_0)

float fx_trunc(float x) { return sign(x) * floor(abs(x)); }
float fx_fmod(float x, float y) { return x - y * fx_trunc(x / y); }

struct vs_out {
    vec4 pos_clip;
    vec2 uv_texture;
    vec3 normal_world;
};
struct vs_in {
    vec4 pos_object;
    vec2 uv_texture;
};
uniform float time;
uniform mat4 object_to_clip;
uniform mat4 object_to_world;
uniform float wave_amplitude = 0.15;
uniform float wave_frequency = 3.0;
uniform float wave_speed = 2.5;
uniform vec2 sway_object = vec2(0.05, 0.02);
uniform float scroll_speed = 0.1;
uniform float loop_period = 100.0;
attribute vec4 a_POSITION0;  // location 0
attribute vec2 a_TEXCOORD0;  // location 1
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vs_out vs_main(vs_in input_)
{
    vs_out output_;
    float looped_time = fx_fmod(time, loop_period);
    vec4 pos_object = input_.pos_object;
    float amplitude = wave_amplitude * input_.uv_texture.x;
    float phase = pos_object.x * wave_frequency - looped_time * wave_speed;
    float wave_sin;
    float wave_cos;
    wave_sin = sin(phase);
    wave_cos = cos(phase);
    pos_object.z += wave_sin * amplitude;
    pos_object.xz += sway_object * sin(looped_time * 0.7);
    float slope = wave_cos * amplitude * wave_frequency;
    vec3 normal_object = normalize(vec3(slope, 0.0, -1.0));
    output_.pos_clip = object_to_clip * pos_object;
    output_.normal_world = mat3(object_to_world) * normal_object;
    output_.uv_texture = input_.uv_texture;
    output_.uv_texture.y += fract(looped_time * scroll_speed);
    return output_;
}

void main()
{
    vs_out fx_result = vs_main(vs_in(a_POSITION0, a_TEXCOORD0));
    gl_Position = fx_result.pos_clip;
    v_TEXCOORD0 = fx_result.uv_texture;
    v_TEXCOORD1 = fx_result.normal_world;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;  // D3D clip-space z [0, w] -> GL [-w, w]
}
// ==== waving_flag.p0.frag
#version 120
// fxtool: vertex_wave.fx, technique waving_flag, pass p0, pixel shader ps_main (ps_2_0)

struct ps_in {
    vec2 uv_texture;
    vec3 normal_world;
};
uniform vec3 light_world = vec3(0.0, 0.6, 0.8);
uniform sampler2D flag_sampler;  // unit 0
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

vec4 ps_main(ps_in input_)
{
    vec3 normal_world = normalize(input_.normal_world);
    float n_dot_l = abs(dot(normal_world, normalize(light_world)));
    vec4 albedo = texture2D(flag_sampler, input_.uv_texture);
    return vec4(albedo.xyz * (0.25 + 0.75 * n_dot_l), albedo.w);
}

void main()
{
    vec4 fx_result = ps_main(ps_in(v_TEXCOORD0, v_TEXCOORD1));
    gl_FragColor = fx_result;
}
