"""Fix safety as ruff has it: renames of names the host application looks up are unsafe (--unsafe-fixes)."""
from __future__ import annotations

import json
import shutil

from helpers import REPO
from test_lint import run_cli

from fxtool.lint import engine
from fxtool.lint.config import Config

NVIDIA = REPO / "tests" / "corpus" / "nvidia"

EFFECT = """float4x4 wvp : WORLDVIEWPROJECTION;
struct VS_INPUT { float4 pos : POSITION; };
float4 vs_main(VS_INPUT IN) : POSITION { float4 p = mul(IN.pos, wvp); return p; }
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }
"""


def _fixes(text, path="e.fx", **opts):
    res = engine.lint_text(text, path, Config(), engine.Options(**opts))
    return {d.fix.message: d.fix.safe for d in res.diagnostics if d.fix is not None}


def test_uniform_renames_are_unsafe_and_local_renames_safe():
    fixes = _fixes(EFFECT)
    assert fixes["rename 'wvp' to 'object_to_clip'"] is False
    assert fixes["rename 'IN' to 'input'"] is True
    safe, _ = engine.fix_text(EFFECT, "e.fx", Config(), engine.Options())
    assert "float4x4 wvp :" in safe and "VS_INPUT input)" in safe
    unsafe, _ = engine.fix_text(EFFECT, "e.fx", Config(), engine.Options(unsafe_fixes=True))
    assert "float4x4 object_to_clip :" in unsafe and "mul(input.pos, object_to_clip)" in unsafe


def test_a_uniform_structs_fields_are_host_visible():
    src = """struct Light { float3 dir; };
Light light;
struct VS_OUT { float4 pos : POSITION; float3 dir : TEXCOORD0; };
VS_OUT vs_main(float4 pos_object : POSITION) { VS_OUT o; o.pos = pos_object; o.dir = light.dir; return o; }
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }
"""
    res = engine.lint_text(src, "s.fx", Config(), engine.Options(select=["N001"]))
    by_line = {(d.span.line, d.span.col): d.fix for d in res.diagnostics}
    light_dir = by_line.get((1, 23))
    assert light_dir is None or light_dir.safe is False
    assert all(f.safe for (line, _), f in by_line.items() if line == 3 and f is not None)


def test_plain_shader_files_uniform_parameters_are_unsafe():
    src = "float4 main(float4 pos : POSITION, uniform float4x4 wvp) : POSITION { return mul(pos, wvp); }\n"
    assert _fixes(src, select=["N002", "N003"]) == {"rename 'wvp' to 'object_to_clip'": False}


def test_cli_fix_json_and_diff_respect_safety(tmp_path):
    p = tmp_path / "e.fx"
    p.write_text(EFFECT)
    rc, out, _ = run_cli("lint", "--output-format", "json", str(p))
    applicability = {f["fix"]["message"]: f["fix"]["applicability"] for f in json.loads(out) if f["fix"]}
    assert applicability["rename 'wvp' to 'object_to_clip'"] == "unsafe"
    assert applicability["rename 'IN' to 'input'"] == "safe"
    rc, out, _ = run_cli("lint", "--diff", str(p))
    assert "+float4 vs_main(VS_INPUT input)" in out and "object_to_clip" not in out
    rc, out, _ = run_cli("lint", "--diff", "--unsafe-fixes", str(p))
    assert "+float4x4 object_to_clip : WORLDVIEWPROJECTION;" in out
    assert p.read_text() == EFFECT


def _host_names(folder) -> dict:
    """Every file's uniforms, textures, samplers, techniques and passes, from the reflection."""
    import fxtool
    from fxtool.proc.reflect import effect_to_dict
    out = {}
    for f in sorted(folder.glob("*.fx")):
        try:
            d = effect_to_dict(fxtool.load(str(f)))
        except fxtool.FxError:
            continue
        out[f.name] = ([u["name"] for k in ("uniforms", "textures", "samplers") for u in d[k]]
                       + [t["name"] + "/" + p["name"] for t in d["techniques"] for p in t["passes"]])
    return out


def test_fix_on_the_nvidia_library_keeps_every_host_visible_name(tmp_path):
    safe, unsafe = tmp_path / "safe", tmp_path / "unsafe"
    shutil.copytree(NVIDIA, safe)
    shutil.copytree(NVIDIA, unsafe)
    before = _host_names(NVIDIA)
    run_cli("lint", "--fix", "--exit-zero", str(safe))
    changed = sum((safe / f.name).read_text() != f.read_text() for f in NVIDIA.glob("*.fx"))
    assert changed > 0  # the safe fixes did something
    assert _host_names(safe) == before
    run_cli("lint", "--fix", "--unsafe-fixes", "--exit-zero", str(unsafe))
    after = _host_names(unsafe)
    renamed = [f for f in before if after.get(f) != before[f]]
    assert len(renamed) > 10, renamed
