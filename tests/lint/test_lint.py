"""Tests of `fxtool lint`: every rule's fixture (hand-marked expectations and snapshot), the seed listings,
output formats (SARIF validated against the 2.1.0 schema), selection, configuration, noqa, fixes, exit codes."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import REPO, assert_snapshot, main_in_process
from helpers import UPDATE_SNAPSHOTS as UPDATE

from fxtool.codes import E_INTERNAL
from fxtool.lint import engine, output, registry
from fxtool.lint.config import Config, ConfigCache, collect_files, matches_pattern

ROOT = REPO
FIXTURES = Path(__file__).resolve().parent / "fixtures"
SAMPLES = ROOT / "samples"
_EXPECT = re.compile(r"expect:\s*((?:[A-Z]\d{3}[\s,]*)+)")


run_cli = main_in_process  # (exit code, stdout, stderr) of fxtool ARGV in this process


def expected_markers(path: Path) -> list:
    """(line, code) pairs written by hand as `// expect: CODE` in a fixture."""
    out = []
    for i, line in enumerate(path.read_text().splitlines(), 1):
        m = _EXPECT.search(line)
        if m:
            out.extend((i, c) for c in re.findall(r"[A-Z]\d{3}", m.group(1)))
    return sorted(out)


def lint(path, select=None, **cfg):
    opts = engine.Options(select=list(select or []))
    return engine.lint_file(str(path), Config(**cfg), opts)


def rel(path: Path) -> str:
    return os.path.relpath(path, ROOT).replace(os.sep, "/")


# ---------------------------------------------------------------------------- registry
def test_every_rule_has_module_doc_fixture_snapshot_and_docs_page():
    rules = registry.all_rules()
    assert len(rules) == len(registry.RULE_MODULES) == 28
    for code, r in rules.items():
        assert re.fullmatch(r"[NSCH]\d{3}", code)
        for section in ("## What it does", "## Why is this bad?", "## Example"):
            assert section in r.doc, (code, section)
        assert (FIXTURES / f"{code}.fx").is_file(), code
        assert (FIXTURES / f"{code}.snap").is_file() or UPDATE, code
        assert (ROOT / "docs" / "rules" / f"{code}.md").is_file(), code


def test_docs_pages_match_rule_docstrings():
    from fxtool.lint.docs import pages
    for name, text in pages().items():
        assert (ROOT / "docs" / "rules" / name).read_text() == text, f"docs/rules/{name} is stale"


def test_selection_most_specific_wins():
    codes = ["C001", "C003", "N001", "H002"]
    assert registry.select(codes, ["ALL"]) == set(codes)
    assert registry.select(codes, ["C"], ["C003"]) == {"C001"}
    assert registry.select(codes, ["ALL"], ["C"], ["C003"]) == {"C003", "N001", "H002"}
    assert registry.select(codes, ["N"], [], ["H0"]) == {"N001", "H002"}


# ---------------------------------------------------------------------------- fixtures and snapshots
FIXTURE_CODES = sorted(p.stem for p in FIXTURES.glob("*.fx"))


@pytest.mark.parametrize("code", FIXTURE_CODES)
def test_fixture_findings_match_hand_markers_and_snapshot(code):
    path = FIXTURES / f"{code}.fx"
    select = [code, "C003"] if code == "C100" else [code]
    res = lint(rel(path), select)
    assert not res.failed, res.diagnostics
    got = sorted((d.span.line, d.code) for d in res.diagnostics)
    assert got == expected_markers(path)
    # the fixture must contain near-miss negatives, not only positives
    assert len(path.read_text().splitlines()) > len(got) + 10
    snap = FIXTURES / f"{code}.snap"
    text = output.render_concise([res])
    assert_snapshot(snap, text, "tests/lint/test_lint.py")


# ---------------------------------------------------------------------------- the seed listings
def test_seed_part2_is_clean_with_every_rule():
    res = lint(SAMPLES / "seed" / "part2_white.fx")
    assert not res.failed
    assert res.diagnostics == []


def test_seed_part1_naming_findings():
    path = SAMPLES / "part1_naming.fx"
    if not path.exists():
        path = SAMPLES / "seed" / "part1_naming.fx"
    res = lint(path)
    got = sorted((d.span.line, d.code, d.message.split("'")[1]) for d in res.diagnostics)
    # Derived by hand from the listing: wvp/world carry WORLDVIEWPROJECTION/WORLD, pos/normal have
    # geometric semantics or stems and no suffix, IN/OUT are the short names, lightDir ends in 'dir'.
    assert got == [
        (3, "N002", "wvp"), (4, "N002", "world"), (5, "N001", "lightDir"),
        (8, "N001", "pos"), (9, "N001", "normal"), (13, "N001", "pos"), (14, "N001", "normal"),
        (17, "N005", "IN"), (19, "N005", "OUT"), (25, "N001", "normal"),
    ]
    fixes = {(d.span.line, d.message.split("'")[1]): d.fix for d in res.diagnostics if d.fix}
    # the output struct's fields and the pixel shader's input have spaces the analysis knows (clip from
    # wvp's semantic, world from world's), so they are renamed; the inputs from the application are not
    assert set(fixes) == {(3, "wvp"), (4, "world"), (17, "IN"), (19, "OUT"), (13, "pos"), (14, "normal"),
                          (25, "normal")}


def test_seed_oren_nayar_rewrite_hazards():
    path = SAMPLES / "oren_nayar.fx"
    text = path.read_text().splitlines()
    res = lint(path, ["H"])
    got = sorted((d.span.line, d.code) for d in res.diagnostics)
    light_plane = next(i for i, t in enumerate(text, 1) if "light_plane = normalize" in t)
    view_plane = next(i for i, t in enumerate(text, 1) if "view_plane = normalize" in t)
    division = next(i for i, t in enumerate(text, 1) if "/ max(cos_theta.x, cos_theta.y)" in t)
    assert got == [(light_plane, "H001"), (view_plane, "H001"), (division, "H002")]
    # the rest of the file is conventional except the listing's own unsuffixed normal/light/view locals and
    # the two projected vectors, all in world space (the inputs' suffixes say so)
    others = sorted((d.span.line, d.code) for d in lint(path).diagnostics if not d.code.startswith("H"))
    assert [c for _, c in others] == ["N001"] * 5
    assert [text[line - 1].split()[1] for line, _ in others] == ["normal", "light", "view", "light_plane",
                                                                 "view_plane"]


def test_guarded_dot_form_is_not_flagged_but_the_unguarded_division_is():
    src = """
float4 ps_main(float3 n_in : TEXCOORD0, float3 l_in : TEXCOORD1, float3 v_in : TEXCOORD2) : COLOR {
   float3 normal_world = normalize(n_in); float3 light_world = normalize(l_in); float3 view_world = normalize(v_in);
   float n_dot_l = saturate(dot(normal_world, light_world));
   float n_dot_v = saturate(dot(normal_world, view_world));
   float s = dot(light_world, view_world) - n_dot_l * n_dot_v;
   float guarded = max(0, s) / max(max(n_dot_l, n_dot_v), 1e-6);
   float bare = max(0, s) / max(n_dot_l, n_dot_v);
   return float4(guarded, bare, 0, 1);
}
technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }
"""
    res = engine.lint_text(src, "dot_form.fx", Config(), engine.Options(select=["H"]))
    assert [(d.span.line, d.code) for d in res.diagnostics] == [(8, "H002")]


def test_all_samples_lint_without_tracebacks():
    cache = ConfigCache()
    for path in collect_files([str(SAMPLES)], cache):
        res = engine.lint_file(path, cache.for_file(path), engine.Options())
        for d in res.diagnostics:
            assert d.span.file == path
        if res.failed:
            assert all(d.severity == "error" for d in res.diagnostics)


# ---------------------------------------------------------------------------- CLI, formats, exit codes
def test_exit_codes_and_text_format():
    rc, out, _ = run_cli("lint", str(SAMPLES / "seed" / "part2_white.fx"))
    assert rc == 0 and "All checks passed!" in out
    rc, out, _ = run_cli("lint", "--select", "N002", rel(FIXTURES / "N002.fx"), cwd=ROOT)
    assert rc == 1
    lines = out.splitlines()
    assert lines[0] == ("tests/lint/fixtures/N002.fx:2:10: warning[N002]: [~] matrix 'wvp' with semantic "
                        "WORLDVIEWPROJECTION should be named 'object_to_clip'")
    assert lines[1] == "    2 | float4x4 wvp : WORLDVIEWPROJECTION;             // expect: N002"
    assert lines[2] == " " * 17 + "^^^"
    assert "Found 4 warnings." in out and "[~] 3 fixable with `--fix --unsafe-fixes`" in out
    rc, out, _ = run_cli("lint", "--select", "N002", "--color", "always", rel(FIXTURES / "N002.fx"), cwd=ROOT)
    assert "\x1b[" in out


def test_errors_are_findings_and_exit_1_unreadable_input_exit_2():
    broken = SAMPLES / "seed" / "part3_verbatim_broken.fx"
    rc, out, _ = run_cli("lint", "--output-format", "concise", str(broken))
    assert rc == 1
    # the error, and what the rest of the listing has: light_pos has no space suffix, light_color is unused
    # (the listing reads light_world where it meant it)
    assert out.splitlines() == [f"{broken}:4:8: warning[N001]: vector 'light_pos' ('pos') has no space suffix "
                                "(_object, _world, _view, _clip, ...)",
                                f"{broken}:5:8: warning[C001]: uniform 'light_color' is never used",
                                f"{broken}:34:20: error[E0200]: undeclared identifier 'light_world'"]
    rc, out, _ = run_cli("lint", "--output-format", "json", "does/not/exist.fx")
    assert rc == 2 and json.loads(out)[0]["code"] == "E0006"
    rc, _, err = run_cli("lint", "--select", "Q9", str(broken))
    assert rc == 2 and "unknown rule selector 'Q9'" in err
    rc, _, _ = run_cli("lint", "--output-format", "xml", str(broken))
    assert rc == 2


def test_binary_and_empty_inputs(tmp_path):
    (tmp_path / "bin.fx").write_bytes(b"\x00\x01\x02")
    (tmp_path / "empty.fx").write_text("")
    rc, out, _ = run_cli("lint", "--output-format", "concise", str(tmp_path / "bin.fx"))
    assert rc == 2 and "E0005" in out
    rc, out, _ = run_cli("lint", "--output-format", "concise", str(tmp_path / "empty.fx"))
    assert rc == 0 and out == ""


def test_json_format():
    rc, out, _ = run_cli("lint", "--select", "N003", "--output-format", "json", rel(FIXTURES / "N003.fx"), cwd=ROOT)
    items = json.loads(out)
    assert rc == 1 and [i["location"]["row"] for i in items] == [2, 3, 4, 13]
    first = items[0]
    assert first["code"] == "N003" and first["name"] == "matrix-abbreviation"
    assert first["location"] == {"row": 2, "column": 10} and first["end_location"] == {"row": 2, "column": 13}
    # the fix renames the declaration and the one reference (line 15, `mul(pos_object, mvp)`)
    assert [(e["location"]["row"], e["content"]) for e in first["fix"]["edits"]] == [(2, "object_to_clip"),
                                                                                     (15, "object_to_clip")]


def _sarif_validator():
    import jsonschema
    schema = json.loads((Path(__file__).parent / "sarif-schema-2.1.0.json").read_text())
    return jsonschema.Draft7Validator(schema)


def test_sarif_validates_against_the_2_1_0_schema():
    rc, out, _ = run_cli("lint", "--output-format", "sarif", rel(FIXTURES / "N005.fx"), rel(FIXTURES / "H002.fx"),
                         str(SAMPLES / "seed" / "part3_verbatim_broken.fx"), cwd=ROOT)
    assert rc == 1
    log = json.loads(out)
    v = _sarif_validator()
    errors = list(v.iter_errors(log))
    assert errors == [], errors[:3]
    run = log["runs"][0]
    ids = [r["id"] for r in run["tool"]["driver"]["rules"]]
    for res in run["results"]:
        assert ids[res["ruleIndex"]] == res["ruleId"]
    assert {r["ruleId"] for r in run["results"]} >= {"N005", "H002", "E0200"}
    n005 = next(r for r in run["results"] if r["ruleId"] == "N005")
    assert n005["locations"][0]["physicalLocation"]["region"]["startLine"] == 13
    assert n005["fixes"][0]["artifactChanges"][0]["replacements"]


def test_every_format_carries_the_include_chain_of_an_error_in_a_header(tmp_path):
    (tmp_path / "e.fx").write_text('// the effect\n#include "lights.fxh"\n')
    (tmp_path / "lights.fxh").write_text('\n\n#include "missing.fxh"\n')
    args = ("lint", "e.fx")
    rc, out, _ = run_cli(*args, cwd=tmp_path)
    assert rc == 1
    assert "lights.fxh:3:1: error[E0102]" in out and "  note: e.fx:2:1: included from e.fx:2" in out
    rc, out, _ = run_cli(*args, "--output-format", "json", cwd=tmp_path)
    (item,) = json.loads(out)
    assert (item["filename"], item["location"]["row"]) == ("lights.fxh", 3)
    assert [(n["filename"], n["location"]["row"], n["message"]) for n in item["notes"]] == [
        ("e.fx", 2, "included from e.fx:2")]
    rc, out, _ = run_cli(*args, "--output-format", "sarif", cwd=tmp_path)
    log = json.loads(out)
    assert list(_sarif_validator().iter_errors(log)) == []
    (related,) = log["runs"][0]["results"][0]["relatedLocations"]
    assert related["physicalLocation"]["artifactLocation"]["uri"] == "e.fx"
    assert related["physicalLocation"]["region"]["startLine"] == 2


def test_the_sarif_schema_rejects_malformed_logs():
    v = _sarif_validator()
    good = output.sarif([lint(rel(FIXTURES / "H001.fx"), ["H001"])], "0")
    assert v.is_valid(good)
    bad_level = json.loads(json.dumps(good))
    bad_level["runs"][0]["results"][0]["level"] = "severe"
    no_driver_name = json.loads(json.dumps(good))
    del no_driver_name["runs"][0]["tool"]["driver"]["name"]
    zero_line = json.loads(json.dumps(good))
    zero_line["runs"][0]["results"][0]["locations"][0]["physicalLocation"]["region"]["startLine"] = 0
    for bad in (bad_level, no_driver_name, zero_line, {"runs": []}):
        assert not v.is_valid(bad)


def test_github_format_and_statistics():
    rc, out, _ = run_cli("lint", "--select", "C013", "--output-format", "github", rel(FIXTURES / "C013.fx"), cwd=ROOT)
    lines = out.splitlines()
    assert rc == 1 and len(lines) == 4
    assert lines[0] == ("::warning title=fxtool (C013),file=tests/lint/fixtures/C013.fx,line=7,col=7,endLine=7,"
                        "endColumn=13::tests/lint/fixtures/C013.fx:7:7: C013 unreachable code after return")
    rc, out, _ = run_cli("lint", "--statistics", "--select", "N", rel(FIXTURES / "N001.fx"),
                         rel(FIXTURES / "N003.fx"), cwd=ROOT)
    # N003.fx also has `world : WORLD` (N002) and `wvp2` (N004)
    # a header; the findings --fix fixes, and those only --unsafe-fixes does (N003's uniforms); a total
    assert out.splitlines() == ["count  code   fixable  unsafe  rule",
                                "    7  N001         2          vector-space-suffix",
                                "    4  N003         1       3  matrix-abbreviation",
                                "    1  N002                    matrix-semantic-name",
                                "    1  N004                    matrix-from-to-name",
                                "-" * 35,
                                "   13  total        3       3",
                                "fixable: [*] with --fix; unsafe: [~] only with --fix --unsafe-fixes (renames of "
                                "names the application looks up)"]


def test_rule_command():
    rc, out, _ = run_cli("rule", "S001")
    assert rc == 0 and out.startswith("# matrix-space-mismatch (S001)") and "## Why is this bad?" in out
    rc, out, _ = run_cli("rule", "--all")
    assert rc == 0 and len(out.splitlines()) == 28 and out.splitlines()[0].startswith("C001  unused-uniform")
    rc, _, err = run_cli("rule", "X999")
    assert rc == 2 and "unknown rule" in err


def test_cold_start_does_not_import_numpy():
    code = ("import sys; from fxtool.cli import main; rc = main(['lint', %r]); "
            "sys.exit(10 if 'numpy' in sys.modules else rc)" % str(SAMPLES / "seed" / "part2_white.fx"))
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr + r.stdout


# ---------------------------------------------------------------------------- suppression
def test_file_wide_noqa(tmp_path):
    src = (FIXTURES / "C003.fx").read_text()
    p = tmp_path / "a.fx"
    p.write_text("// fxtool: noqa\n" + src)
    assert lint(p, ["C003"]).diagnostics == []
    p.write_text("// fxtool: noqa: N001\n" + src)
    codes = [d.code for d in lint(p, ["C003", "C100"]).diagnostics]
    assert codes.count("C003") == 4 and codes.count("C100") == 1


# ---------------------------------------------------------------------------- configuration
def test_pyproject_config_found_upward_with_per_file_ignores_and_excludes(tmp_path):
    (tmp_path / "pyproject.toml").write_text("""
[tool.fxtool.lint]
select = ["C", "N"]
ignore = ["C003"]
per-file-ignores = { "legacy/*.fx" = ["N"] }
exclude = ["vendor/", "*.gen.fx"]
""")
    for sub in ("src", "legacy", "vendor"):
        (tmp_path / sub).mkdir()
        shutil.copy(FIXTURES / "N005.fx", tmp_path / sub / "a.fx")
    shutil.copy(FIXTURES / "C003.fx", tmp_path / "src" / "b.fx")
    shutil.copy(FIXTURES / "N005.fx", tmp_path / "src" / "c.gen.fx")
    (tmp_path / "src" / "notes.txt").write_text("not an effect")
    cache = ConfigCache()
    files = collect_files([str(tmp_path)], cache)
    assert [os.path.relpath(f, tmp_path) for f in files] == [os.path.join("legacy", "a.fx"),
                                                             os.path.join("src", "a.fx"), os.path.join("src", "b.fx")]
    results = {os.path.relpath(f, tmp_path): engine.lint_file(f, cache.for_file(f), engine.Options()) for f in files}
    assert {d.code for d in results[os.path.join("src", "a.fx")].diagnostics} == {"N005"}
    assert results[os.path.join("legacy", "a.fx")].diagnostics == []
    assert results[os.path.join("src", "b.fx")].diagnostics == []  # only C003 findings, ignored
    # the command line extends the configuration
    rc, out, _ = run_cli("lint", "--output-format", "concise", "--extend-select", "C003", str(tmp_path / "src"))
    assert rc == 1 and out.count("[C003]") == 4


def test_fxtool_toml_spaces_and_stems(tmp_path):
    (tmp_path / "fxtool.toml").write_text('[lint]\nspaces = ["object", "world", "light"]\n'
                                          'extend-vector-stems = ["ray"]\n')
    (tmp_path / "a.fx").write_text("""
float3 ray;
float3 shadow_pos_light;
float3 clip_pos;
float4 ps_main() : COLOR { return float4(ray + shadow_pos_light + clip_pos, 1); }
technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }
""")
    cfg = ConfigCache().for_file(str(tmp_path / "a.fx"))
    res = engine.lint_file(str(tmp_path / "a.fx"), cfg, engine.Options(select=["N001"]))
    assert [d.message.split("'")[1] for d in res.diagnostics] == ["ray", "clip_pos"]


def test_bad_config_is_a_usage_error(tmp_path):
    (tmp_path / "fxtool.toml").write_text("[lint]\nselect = 3\n")
    shutil.copy(FIXTURES / "C003.fx", tmp_path / "a.fx")
    rc, _, err = run_cli("lint", str(tmp_path / "a.fx"))
    assert rc == 2 and "invalid lint configuration" in err
    (tmp_path / "fxtool.toml").write_text("[lint]\nselectt = ['C']\n")
    rc, _, err = run_cli("lint", str(tmp_path / "a.fx"))
    assert rc == 2 and "unknown key 'selectt'" in err


def test_gitignore_style_patterns():
    assert matches_pattern("vendor/x/a.fx", "vendor/")
    assert not matches_pattern("src/vendor.fx", "vendor/")
    assert matches_pattern("src/a.gen.fx", "*.gen.fx")
    assert matches_pattern("src/deep/a.fx", "src/**/*.fx")
    assert matches_pattern("src/a.fx", "src/**/*.fx")
    assert not matches_pattern("other/a.fx", "src/*.fx")


# ---------------------------------------------------------------------------- fixes
def test_fix_renames_every_reference_and_writes_atomically(tmp_path):
    p = tmp_path / "p1.fx"
    shutil.copy(SAMPLES / "part1_naming.fx", p)
    before = p.read_text()
    rc, out, err = run_cli("lint", "--diff", "--unsafe-fixes", str(p))
    assert rc == 1 and p.read_text() == before
    assert "-float4x4 wvp : WORLDVIEWPROJECTION;" in out and "+float4x4 object_to_clip : WORLDVIEWPROJECTION;" in out
    rc, out, _ = run_cli("lint", "--fix", "--unsafe-fixes", "--output-format", "concise", str(p))
    after = p.read_text()
    expected = (before.replace("float4x4 wvp :", "float4x4 object_to_clip :")
                .replace("float4x4 world :", "float4x4 object_to_world :")
                .replace("VS_INPUT IN)", "VS_INPUT input)").replace("VS_OUTPUT OUT;", "VS_OUTPUT output;")
                .replace("OUT.pos = mul(IN.pos, wvp);", "output.pos_clip = mul(input.pos, object_to_clip);")
                .replace("OUT.normal = mul(IN.normal, (float3x3)world);",
                         "output.normal_world = mul(input.normal, (float3x3)object_to_world);")
                .replace("return OUT;", "return output;")
                # the output fields' and the pixel shader input's spaces are known (N001 from inferred spaces)
                .replace("float4 pos : POSITION;\n   float3 normal : TEXCOORD0;",
                         "float4 pos_clip : POSITION;\n   float3 normal_world : TEXCOORD0;")
                .replace("float3 normal : TEXCOORD0) : COLOR", "float3 normal_world : TEXCOORD0) : COLOR")
                .replace("dot(normalize(normal), lightDir)", "dot(normalize(normal_world), lightDir)"))
    assert after == expected
    assert rc == 1 and "[N002]" not in out and "[N005]" not in out and "[N001]" in out
    assert [f.name for f in tmp_path.iterdir()] == ["p1.fx"]  # no temp file left behind
    import fxtool
    fxtool.load(str(p))  # still a valid effect


def test_fix_skips_unsafe_renames(tmp_path):
    # world_matrix : WORLD cannot become object_to_world (taken); mvp and worldViewProj both want object_to_clip
    for code in ("N002", "N003", "N005"):
        p = tmp_path / f"{code}.fx"
        shutil.copy(FIXTURES / f"{code}.fx", p)
        run_cli("lint", "--fix", "--unsafe-fixes", "--select", code, str(p))
        res = lint(p, [code])
        import fxtool
        fxtool.load(str(p))
        left = [d.message.split("'")[1] for d in res.diagnostics]
        assert left == {"N002": ["world_matrix"], "N003": ["worldViewProj"], "N005": ["i"]}[code]
    text = (tmp_path / "N003.fx").read_text()
    assert "mul(pos_object, object_to_clip) + mul(pos_object, worldViewProj)" in text
    assert "float4x4 object_to_view = mul(object_to_world, world_to_view);" in text


def test_pre_commit_hooks_file():
    import yaml
    hooks = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text())
    ids = {h["id"]: h for h in hooks}
    assert set(ids) == {"fxtool-lint", "fxtool-lint-fix"}
    for h in hooks:
        assert h["language"] == "python" and re.search(h["files"], "a/b.fxh") and not re.search(h["files"], "a.py")
        # pre-commit appends the staged file names to the entry
        argv = h["entry"].split()[1:] + [str(SAMPLES / "seed" / "part2_white.fx")]
        assert argv[0] == "lint" and run_cli(*argv)[0] == 0


def test_mutated_inputs_never_raise():
    import random
    rng = random.Random(11)
    files = sorted(FIXTURES.glob("*.fx")) + sorted(SAMPLES.rglob("*.fx"))
    inserts = ["return;", "discard;", "}", "{", "float3 x;", "x", "/ 0", ".xyzw", "(", "IN", "// noqa"]
    for _ in range(300):
        f = rng.choice(files)
        toks = f.read_text().split(" ")
        i = rng.randrange(len(toks))
        op = rng.randrange(4)
        if op == 0:
            del toks[i]
        elif op == 1:
            toks[i] = rng.choice(toks)
        elif op == 2:
            toks = toks[:i]
        else:
            toks.insert(i, rng.choice(inserts))
        res = engine.lint_text(" ".join(toks), str(f), Config(), engine.Options())
        assert not any(d.code == E_INTERNAL for d in res.diagnostics), res.diagnostics


def test_no_rename_fix_through_a_macro():
    src = """#define MATRIX wvp
float4x4 wvp : WORLDVIEWPROJECTION;
float4 vs_main(float4 pos_object : POSITION) : POSITION { return mul(pos_object, MATRIX); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }
"""
    res = engine.lint_text(src, "macro.fx", Config(), engine.Options(select=["N002"]))
    assert [(d.code, d.fix) for d in res.diagnostics] == [("N002", None)]
    direct = src.replace("MATRIX)", "wvp)")
    res = engine.lint_text(direct, "macro.fx", Config(), engine.Options(select=["N002"]))
    assert [(sp.line, new) for sp, new in res.diagnostics[0].fix.edits] == [(2, "object_to_clip"),
                                                                           (3, "object_to_clip")]


def test_library_check_api_on_the_seed_rewrite():
    """fxtool.lint.check: the hazards of the seed's rewrite are exactly its two normalize lines and the division."""
    import fxtool
    from fxtool import lint
    e = fxtool.load(str(SAMPLES / "oren_nayar.fx"))
    assert [(d.code, d.line) for d in lint.check(e, select=["H"])] == [("H001", 55), ("H001", 56), ("H002", 59)]
    assert all(d.code.startswith("N") for d in lint.check(e, select=["N"]))


def _lint_stdin(data: bytes, *argv, cwd=None):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    r = subprocess.run([sys.executable, "-m", "fxtool", "lint", "-", *argv], input=data, capture_output=True,
                       env=env, cwd=cwd, timeout=60)
    return r.returncode, r.stdout.decode(), r.stderr.decode()


def test_standard_input_as_editors_use_it(tmp_path):
    """`fxtool lint - --stdin-filename F`: F names the text for diagnostics, config and relative includes."""
    (tmp_path / "inc.fxh").write_text("float4x4 wvp : WORLDVIEWPROJECTION;\n")
    (tmp_path / "fxtool.toml").write_text('[lint]\nignore = ["N001"]\n')
    src = (SAMPLES / "part1_naming.fx").read_text().replace("float4x4 wvp : WORLDVIEWPROJECTION;", '#include "inc.fxh"')
    name = str(tmp_path / "buffer.fx")
    rc, out, err = _lint_stdin(src.encode(), "--stdin-filename", name, "--output-format", "concise")
    assert rc == 1, err
    lines = out.splitlines()
    # the include resolved next to the named file (wvp comes from it; a header's findings are its own)
    assert "E0102" not in out and not any("'wvp'" in line for line in lines), out
    assert any(f"{name}:4:10: warning[N002]" in line for line in lines), out
    assert lines and all(line.startswith(name) for line in lines)
    assert not any("[N001]" in line for line in lines)  # the configuration next to the named file applies
    # --fix: the fixed buffer on stdout, what remains on stderr
    rc, out, err = _lint_stdin((SAMPLES / "part1_naming.fx").read_bytes(), "--fix", "--unsafe-fixes",
                               "--stdin-filename", "b.fx")
    code = "\n".join(line for line in out.splitlines() if not line.lstrip().startswith("//"))
    assert "float4x4 object_to_clip : WORLDVIEWPROJECTION;" in code and "wvp" not in code
    assert rc == 1 and "[N001]" in err
    # bad input: located diagnostic, exit 2
    rc, out, err = _lint_stdin(b"float x\xff;", "--encoding", "utf-8")
    assert rc == 2 and "<stdin>:1:8: error[E0004]" in out
    rc, out, err = _lint_stdin(b"float x\xff;")  # Windows-1252 by default: the character is a finding
    assert rc == 1 and "<stdin>:1:8: error[E0002]" in out
