"""Scene manifests (format, diagnostics at the TOML line) and planning (the cheap merge, exact counts)."""
import json
import textwrap

import pytest

from fxtool.cli import main
from fxtool.diagnostics import FxError
from fxtool.scene import load, plan
from fxtool.scene.plan import combinations, variant_name

EFFECT = """\
#include "common.fxh"
float4 tint;
float4 ps_main(float2 uv : TEXCOORD0) : COLOR
{
#if FOG
   return tint * uv.x * FOG_SCALE;
#else
   return tint;
#endif
}
technique Ocean_hi { pass p0 { PixelShader = compile ps_2_0 ps_main(); }
                     pass p1 { PixelShader = compile ps_2_0 ps_main(); } }
technique Other { pass p0 { PixelShader = compile ps_2_0 ps_main(); } }
"""


def write_scene(tmp_path, manifest: str, effect: str = EFFECT, header: str = "#define FOG_SCALE 2\n"):
    (tmp_path / "fx" / "include").mkdir(parents=True, exist_ok=True)
    (tmp_path / "fx" / "water.fx").write_text(effect)
    (tmp_path / "fx" / "include" / "common.fxh").write_text(header)
    (tmp_path / "scene.toml").write_text(textwrap.dedent(manifest))
    return tmp_path / "scene.toml"


BASE = """\
    [scene]
    targets = ["330", "300es"]
    out = "build/shaders"
    include_dirs = ["fx/include"]
    defines = { QUALITY = ["1", "2", "3"] }

    [[effect]]
    path = "fx/water.fx"
    techniques = ["Ocean*"]
    passes = ["*"]
    defines = { FOG = [false, "1"], SHADOWS = ["0", "1"] }
    exclude = [{ FOG = "1", SHADOWS = "0" }]
    uniforms = { tint = [0.5, 0.6, 0.7, 1.0] }
"""


def test_plan_merges_never_mentioned_defines_and_counts_exactly(tmp_path):
    p = plan(load(str(write_scene(tmp_path, BASE))))
    # 3 QUALITY x 2 FOG x 2 SHADOWS = 12 combinations; FOG=1,SHADOWS=0 excludes 3; QUALITY and SHADOWS are
    # never mentioned, so the 9 left are 2 forms (FOG undefined / FOG=1); Ocean_hi has 2 passes, 2 targets.
    assert p.counts == {"requested": 48, "excluded": 12, "merged": 28, "unique": 8}
    assert sorted(v.name for v in p.variants) == ["FOG=1,tint=0.5_0.6_0.7_1.0", "tint=0.5_0.6_0.7_1.0"]
    fog = next(v for v in p.variants if v.shown["FOG"] == "1")
    assert fog.defines["SHADOWS"] == "1"  # the representative avoids the excluded SHADOWS=0
    assert fog.scanned == [("Ocean_hi", "p0"), ("Ocean_hi", "p1")]
    whats = {s["what"] for s in p.skipped}
    assert {"fx/water.fx: define QUALITY", "fx/water.fx: define SHADOWS", "fx/water.fx: technique Other"} <= whats


def test_a_define_mentioned_only_by_an_include_is_kept(tmp_path):
    manifest = BASE.replace("SHADOWS = [", "SHADOWS_X = [").replace("SHADOWS = \"0\"", "SHADOWS_X = \"0\"")
    m = write_scene(tmp_path, manifest, header="#define FOG_SCALE 2\n#ifdef SHADOWS_X\n#endif\n")
    p = plan(load(str(m)))
    assert len(p.variants) == 3  # FOG x SHADOWS_X, minus the excluded one


def test_token_pasting_disables_the_cheap_merge(tmp_path):
    m = write_scene(tmp_path, BASE, header="#define CAT(a, b) a ## b\n#define FOG_SCALE 2\n")
    p = plan(load(str(m)))
    assert len(p.variants) == 9  # any define may be formed by ##: nothing merged by the text test


def test_second_entry_for_the_same_file_adds_a_selection(tmp_path):
    m = write_scene(tmp_path, """\
        [scene]
        targets = ["330"]
        [[effect]]
        path = "fx/water.fx"
        techniques = ["Ocean_hi"]
        passes = ["p0"]
        [[effect]]
        path = "fx/*.fx"
        techniques = ["Other"]
    """)
    p = plan(load(str(m)))
    assert len(p.variants) == 1
    assert p.variants[0].scanned == [("Ocean_hi", "p0"), ("Other", "p0")]
    assert p.counts["unique"] == 2


def test_plan_of_a_2_to_the_40_space_enumerates_only_what_it_keeps(tmp_path):
    names = [f"D{i:02d}" for i in range(40)]
    used = names[:13]  # the effect mentions 13 of the 40 axes: 8192 forms are kept
    body = "".join(f"#ifdef {n}\n   c += {i};\n#endif\n" for i, n in enumerate(used))
    effect = ("float4 ps_main() : COLOR\n{\n   float c = 0;\n" + body + "   return c;\n}\n"
              "technique t { pass p0 { PixelShader = compile ps_3_0 ps_main(); } }\n")
    defines = ", ".join(f'{n} = [false, "1"]' for n in names)
    m = write_scene(tmp_path, f"""\
        [scene]
        targets = ["330"]
        [[effect]]
        path = "fx/water.fx"
        defines = {{ {defines} }}
        exclude = [{{ D00 = "1", D01 = "1" }}]
    """, effect=effect)
    p = plan(load(str(m)))
    assert p.counts["requested"] == 2 ** 40
    assert p.counts["excluded"] == 2 ** 38
    assert len(p.variants) == 2 ** 13 - 2 ** 11
    assert p.counts["unique"] == len(p.variants)
    assert p.counts["merged"] == 2 ** 40 - 2 ** 38 - len(p.variants)


def test_excluded_count_is_inclusion_exclusion_and_representative_avoids_rules():
    axes = {"A": ("0", "1"), "B": ("0", "1", "2"), "U": ("x", "y")}
    rules = [{"A": "1"}, {"B": "2"}, {"A": "1", "B": "2"}, {"U": "x", "A": "0"}]
    kept, excluded, merged = combinations(axes, rules, lambda n: n != "U")
    brute = [dict(zip(axes, c)) for c in __import__("itertools").product(*axes.values())]
    bad = [c for c in brute if any(all(c[k] == v for k, v in r.items()) for r in rules)]
    assert excluded == len(bad)
    full = [{**mentioned, **rep} for mentioned, rep in kept]
    assert len(full) + excluded + merged == len(brute)
    assert all(not any(all(c[k] == v for k, v in r.items()) for r in rules) for c in full)
    assert [c["U"] for c in full] == ["y", "y"]  # A=0 forbids U=x


def test_variant_names_are_readable_or_hashed():
    assert variant_name({}, {}) == "default"
    assert variant_name({"FOG": "1", "X": None}, {"n": 2}) == "FOG=1,n=2"
    long = variant_name({f"D{i}": "1" for i in range(30)}, {})
    assert len(long) <= 64 and "~" in long
    assert variant_name({"A": "a b"}, {}) != variant_name({"A": "a-b"}, {})


@pytest.mark.parametrize("body, code, line", [
    ("[scene]\ntargets = [\"330\"\n", "E0900", 2),
    ("[scene]\ntargets = [\"330\"]\nfoo = 1\n[[effect]]\npath = \"fx/water.fx\"\n", "E0901", 3),
    ("[scene]\ntargets = [\"450\"]\n[[effect]]\npath = \"fx/water.fx\"\n", "E0902", 2),
    ("[scene]\n[[effect]]\npath = \"fx/water.fx\"\n[[effect]]\n\npath = \"fx/none*.fx\"\n", "E0903", 6),
    ("[scene]\n[[effect]]\npath = \"../x.fx\"\n", "E0903", 3),
    ("[scene]\n[[effect]]\npath = \"fx/water.fx\"\ndefines = { FOG = [{a = 1}] }\n", "E0904", 4),
    ("[scene]\n[[effect]]\npath = \"fx/water.fx\"\ndefines = { FOG = [false, \"1\"] }\n"
     "exclude = [{ FOG = \"2\" }]\n", "E0905", 5),
    ("[scene]\n[[effect]]\npath = \"fx/water.fx\"\nexclude = [{ NOPE = \"2\" }]\n", "E0905", 4),
    ("[scene]\n[[effect]]\npath = \"fx/water.fx\"\nuniforms = { tint = \"red\" }\n", "E0906", 4),
    ("[scene]\n[[effect]]\ntechniques = [\"x\"]\n", "E0901", 2),
])
def test_manifest_errors_are_diagnostics_at_the_toml_line(tmp_path, capsys, body, code, line):
    m = write_scene(tmp_path, "")
    m.write_text(body)
    with pytest.raises(FxError) as e:
        load(str(m))
    d = e.value.diagnostics[0]
    assert (d.code, d.line) == (code, line)
    assert main(["scene", "plan", str(m)]) == 2
    err = capsys.readouterr().err
    assert f"error[{code}]" in err and f"{line:>5} | " in err and "Traceback" not in err


def test_plan_json_lists_variants_without_emitting(tmp_path, capsys):
    m = write_scene(tmp_path, BASE)
    assert main(["scene", "plan", str(m), "--output-format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["counts"]["unique"] == len(out["variants"]) == 8
    assert {(v["technique"], v["pass"], v["target"]) for v in out["variants"]} == {
        (t, p, g) for t in ["Ocean_hi"] for p in ["p0", "p1"] for g in ["330", "300es"]}
    assert not (tmp_path / "build").exists()


def test_scene_usage_errors_exit_2(tmp_path, capsys):
    assert main(["scene"]) == 2
    with pytest.raises(SystemExit) as e:
        main(["scene", "build", "x.toml", "-j", "0"])
    assert e.value.code == 2
    with pytest.raises(SystemExit) as e:
        main(["scene", "gc", "--cache", str(tmp_path), "--max-size", "lots"])
    assert e.value.code == 2
