"""Generates large, realistic effect sources for benchmarks and scaling tests."""


def generated_effect(n_funcs: int) -> str:
    """About 10 lines per function: lighting helpers with loops, branches and intrinsics, plus a technique."""
    parts = ["float4x4 object_to_clip : WORLDVIEWPROJECTION;", "float3 light_dir_world;"]
    for i in range(n_funcs):
        parts.append(f"""
float3 shade_{i}(float3 normal_world, float3 view_world, float k)
{{
    float3 h_world = normalize(light_dir_world + view_world);
    float d = saturate(dot(normal_world, light_dir_world));
    float s = pow(saturate(dot(normal_world, h_world)), 16.0 + k * {i % 7});
    [unroll] for (int j = 0; j < 2; j++) {{ d += 0.01 * j; }}
    if (d > 0.5) {{ s *= 0.5; }} else {{ s = s * 2; }}
    return float3(d, s, k) * {i % 5 + 1}.0;
}}""")
    return "\n".join(parts) + "\n"


def effect_of_lines(n_lines: int) -> str:
    return generated_effect(max(1, n_lines // 10))


def macro_heavy_source(n_lines: int) -> str:
    """A function every 10 lines, a function-like macro on many lines and an #if block: preprocessor load."""
    lines = ["#define SCALE 2.0", "#define MUL(a, b) ((a) * (b))", "#define USE_FOG 1"]
    for i in range(n_lines):
        k = i % 10
        if k == 0:
            lines.append(f"float4 f{i}(float3 pos_object : POSITION) : COLOR0 {{ // {i}")
        elif k == 9:
            lines.append("}")
        elif k == 5:
            lines.append(f"    float v{i} = MUL(pos_object.x, SCALE) + 1.0;")
        elif k == 6:
            lines.append("#if USE_FOG\n    v = lerp(v, fog, 0.5);\n#endif")
        else:
            lines.append(f"    float3 n{i} = normalize(mul(pos_object, (float3x3)object_to_world)) * {i}.0;")
    return "\n".join(lines) + "\n"
