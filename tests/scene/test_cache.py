"""The scene cache: every invalidation case, corrupt entries, gc, and a depfile driving real make/ninja rebuilds."""
import json
import os
import shutil
import subprocess
import sys
import time

import pytest
from helpers import SRC

import fxtool
from fxtool.cli import main

HEADER = "float3 shade_a(float3 c) { return c * 0.5; }\nfloat3 shade_b(float3 c) { return c + 0.25; }\n"
EFFECT = """\
#include "lib.fxh"
float4 tint;
int g_Steps = 2;
float4 ps_a() : COLOR { float4 c = tint; for (int i = 0; i < g_Steps; i++) c.rgb = shade_a(c.rgb); return c; }
float4 ps_b() : COLOR {
#ifdef WARM
   return float4(shade_b(tint.rgb) * float3(1, 0.8, 0.6), 1);
#else
   return float4(shade_b(tint.rgb), 1);
#endif
}
technique a { pass p0 { PixelShader = compile ps_2_0 ps_a(); } }
technique b { pass p0 { PixelShader = compile ps_2_0 ps_b(); } }
"""
MANIFEST = """\
[scene]
targets = ["330"]
out = "out dir"
include_dirs = ["inc"]
[[effect]]
path = "fx/e.fx"
defines = {defines}
uniforms = {uniforms}
"""


def scene(tmp_path, defines="{}", uniforms="{ g_Steps = 1 }"):
    (tmp_path / "fx").mkdir(exist_ok=True)
    (tmp_path / "inc").mkdir(exist_ok=True)
    if not (tmp_path / "fx" / "e.fx").exists():
        (tmp_path / "fx" / "e.fx").write_text(EFFECT)
        (tmp_path / "inc" / "lib.fxh").write_text(HEADER)
    (tmp_path / "scene.toml").write_text(MANIFEST.format(defines=defines, uniforms=uniforms))


def run(tmp_path, *extra):
    status = main(["scene", "build", str(tmp_path / "scene.toml"), "-j", "1", *extra])
    rep = json.loads((tmp_path / "out dir" / "scene-report.json").read_text())
    return status, rep


def built(rep):
    return sorted((o["variant"], o["technique"]) for o in rep["outputs"] if not o["cached"] and not o["same_as"])


def test_no_change_rebuild_parses_nothing(tmp_path, monkeypatch):
    scene(tmp_path)
    status, first = run(tmp_path)
    assert status == 0 and built(first) == [("g_Steps=1", "a"), ("g_Steps=1", "b")]
    import fxtool.front.pipeline as pipeline

    def no_parse(*a, **k):
        raise AssertionError("a no-change rebuild must not parse")
    monkeypatch.setattr(pipeline, "compile_effect", no_parse)
    status, again = run(tmp_path)
    assert status == 0 and built(again) == []
    assert again["counts"]["cache_hits"] == 2 and again["cache"]["jobs_run"] == 0
    assert again["files_written"] == 0
    # outputs deleted by hand come back from the cache, still without parsing
    shutil.rmtree(tmp_path / "out dir" / "fx")
    status, again = run(tmp_path)
    assert status == 0 and (tmp_path / first["outputs"][0]["files"][0]).is_file()


def test_edited_header_rebuilds_exactly_the_passes_it_changes(tmp_path):
    scene(tmp_path)
    run(tmp_path)
    (tmp_path / "inc" / "lib.fxh").write_text(HEADER.replace("c + 0.25", "c + 0.5"))
    status, rep = run(tmp_path)
    assert status == 0 and rep["cache"]["jobs_run"] == 1
    assert built(rep) == [("g_Steps=1", "b")]  # technique a does not call shade_b: its code is unchanged
    assert "0.5" in (tmp_path / next(o for o in rep["outputs"] if o["technique"] == "b")["files"][0]).read_text()


def test_edited_effect_rebuilds_it(tmp_path):
    scene(tmp_path)
    run(tmp_path)
    e = tmp_path / "fx" / "e.fx"
    e.write_text(e.read_text().replace("c * 0.5", "c * 0.75").replace("float4 tint;", "float4 tint;  // edited"))
    status, rep = run(tmp_path)
    assert rep["cache"]["jobs_run"] == 1 and built(rep) == []  # the comment and an unused header line: same code
    e.write_text(e.read_text().replace("c.rgb = shade_a(c.rgb)", "c.rgb = shade_a(c.rgb) * 2"))
    status, rep = run(tmp_path)
    assert built(rep) == [("g_Steps=1", "a")]


def test_new_define_builds_only_the_new_variant(tmp_path):
    scene(tmp_path)
    run(tmp_path)
    scene(tmp_path, defines='{ WARM = [false, "1"] }')
    status, rep = run(tmp_path)
    assert status == 0
    assert built(rep) == [("WARM=1,g_Steps=1", "b")]
    same = [o for o in rep["outputs"] if o["same_as"]]
    assert [(o["variant"], o["technique"]) for o in same] == [("WARM=1,g_Steps=1", "a")]
    assert rep["counts"]["cache_hits"] == 2


def test_changed_fixed_uniform_rebuilds_what_reads_it(tmp_path):
    scene(tmp_path)
    run(tmp_path)
    scene(tmp_path, uniforms="{ g_Steps = 0 }")
    status, rep = run(tmp_path)
    assert built(rep) == [("g_Steps=0", "a")]  # b does not read g_Steps: its output is in the cache
    a = next(o for o in rep["outputs"] if o["technique"] == "a")
    assert a["ops_after"] < a["ops_before"]
    assert "for" not in (tmp_path / a["files"][0]).read_text().split("void main")[0].split("tint;")[1]


def test_new_fxtool_version_rebuilds_everything(tmp_path, monkeypatch):
    scene(tmp_path)
    run(tmp_path)
    monkeypatch.setattr(fxtool, "__version__", "99.0.0")
    status, rep = run(tmp_path)
    assert rep["cache"]["jobs_run"] == 1 and rep["cache"]["jobs_from_cache"] == 0


def test_corrupt_entries_are_detected_and_rebuilt(tmp_path):
    scene(tmp_path)
    _, first = run(tmp_path)
    files = {f: (tmp_path / f).read_bytes() for o in first["outputs"] for f in o["files"]}
    cache = tmp_path / ".fxtool-cache"
    entries = sorted(p for p in cache.rglob("*") if p.is_file() and p.parent.parent.name in ("a", "b"))
    assert len(entries) == 3  # one job entry, two output blobs
    for p in entries:
        data = bytearray(p.read_bytes())
        data[-3] ^= 0x20  # one flipped bit in the payload
        p.write_bytes(bytes(data))
    for f in files:
        (tmp_path / f).unlink()
    status, rep = run(tmp_path)
    assert status == 0 and rep["cache"]["corrupt_entries"] >= 1 and rep["cache"]["jobs_run"] == 1
    assert {f: (tmp_path / f).read_bytes() for f in files} == files
    status, rep = run(tmp_path)  # the rebuilt entries are whole again
    assert rep["cache"]["corrupt_entries"] == 0 and rep["cache"]["jobs_run"] == 0


def test_gc_bounds_the_cache_and_the_build_still_works(tmp_path, capsys):
    scene(tmp_path)
    run(tmp_path)
    scene(tmp_path, uniforms="{ g_Steps = 3 }")
    run(tmp_path)
    cache = tmp_path / ".fxtool-cache"

    def size():
        return sum(p.stat().st_size for p in cache.rglob("*") if p.is_file() and p.name != "CACHEDIR.TAG")
    before = size()
    assert main(["scene", "gc", "--cache", str(cache), "--max-size", str(before // 2)]) == 0
    assert "removed" in capsys.readouterr().out
    assert 0 < size() <= before // 2
    assert main(["scene", "gc", "--cache", str(cache), "--max-size", "0"]) == 0
    assert size() == 0
    status, rep = run(tmp_path)
    assert status == 0 and rep["cache"]["jobs_run"] == 1


def test_concurrent_builds_share_one_cache(tmp_path):
    scene(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    cmd = [sys.executable, "-m", "fxtool", "scene", "build", str(tmp_path / "scene.toml"), "-j", "1"]
    procs = [subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for _ in range(3)]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
    status, rep = run(tmp_path)
    assert rep["cache"]["corrupt_entries"] == 0 and rep["cache"]["jobs_run"] == 0


def test_depfile_lists_the_report_and_every_file_read_with_spaces_escaped(tmp_path):
    scene(tmp_path)
    dep = tmp_path / "scene.d"
    status, _ = run(tmp_path, "--depfile", str(dep), "--report", str(tmp_path / "out dir" / "scene-report.json"))
    text = dep.read_text()
    head, _, rest = text.partition(":")
    assert head == str(tmp_path / "out\\ dir" / "scene-report.json")
    prereqs = {p.strip().replace("\\ ", " ") for p in rest.replace("\\\n", " ").split("  ") if p.strip()}
    assert prereqs == {str(tmp_path / "scene.toml"), str(tmp_path / "fx" / "e.fx"), str(tmp_path / "inc" / "lib.fxh")}


MAKEFILE = """\
REPORT := out\\ dir/scene-report.json
all: $(REPORT)
$(REPORT):
\t{fxtool} scene build scene.toml -j 1 --depfile scene.d --report "out dir/scene-report.json"
-include scene.d
"""
NINJA = """\
rule scene
  command = {fxtool} scene build $in --report $out --depfile $out.d
  depfile = $out.d
  deps = gcc
build out$ dir/scene-report.json: scene scene.toml
"""  # the README's rule


def _tool(tmp_path):
    """A `fxtool` launcher for the build tools, running this checkout."""
    launcher = tmp_path / "fxtool-here"
    launcher.write_text(f"#!/bin/sh\nPYTHONPATH={SRC} exec {sys.executable} -m fxtool \"$@\"\n")
    launcher.chmod(0o755)
    return str(launcher)


def _touch_later(path):
    time.sleep(1.1)  # newer than the report even on a file system with one-second times
    os.utime(path)


@pytest.mark.skipif(shutil.which("make") is None, reason="make not installed")
def test_make_rebuilds_when_a_header_changes_and_not_otherwise(tmp_path):
    scene(tmp_path)
    (tmp_path / "Makefile").write_text(MAKEFILE.format(fxtool=_tool(tmp_path)))

    def make():
        return subprocess.run(["make"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    first = make()
    assert first.returncode == 0 and "scene build" in first.stdout, first.stderr
    again = make()
    assert again.returncode == 0 and "scene build" not in again.stdout
    _touch_later(tmp_path / "inc" / "lib.fxh")
    third = make()
    assert third.returncode == 0 and "scene build" in third.stdout
    assert "scene build" not in make().stdout


@pytest.mark.skipif(shutil.which("ninja") is None, reason="ninja not installed (Debian ninja-build)")
def test_ninja_rebuilds_when_a_header_changes_and_not_otherwise(tmp_path):
    scene(tmp_path)
    (tmp_path / "build.ninja").write_text(NINJA.format(fxtool=_tool(tmp_path)))

    def ninja():
        return subprocess.run(["ninja"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    first = ninja()
    assert first.returncode == 0 and "scene" in first.stdout, first.stdout + first.stderr
    assert "no work to do" in ninja().stdout
    _touch_later(tmp_path / "inc" / "lib.fxh")
    third = ninja()
    assert third.returncode == 0 and "no work to do" not in third.stdout
    assert "no work to do" in ninja().stdout


def test_dry_run_says_what_it_would_build_and_writes_nothing(tmp_path, capsys):
    scene(tmp_path)
    assert main(["scene", "build", str(tmp_path / "scene.toml"), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert out.count("[would build]") == 2 and not (tmp_path / "out dir").exists()
    assert not (tmp_path / ".fxtool-cache").exists()
    run(tmp_path)
    capsys.readouterr()
    assert main(["scene", "build", str(tmp_path / "scene.toml"), "--dry-run", "-v"]) == 0
    out = capsys.readouterr().out
    assert "[would build]" not in out and out.count("[cached]") == 2


def test_no_progress_bar_when_piped(tmp_path):
    scene(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    r = subprocess.run([sys.executable, "-m", "fxtool", "scene", "build", str(tmp_path / "scene.toml"), "-j", "2"],
                       env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "\r" not in r.stderr + r.stdout and "[built]" in r.stdout


def test_progress_bar_on_a_terminal(tmp_path):
    import pty
    scene(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(SRC))
    master, slave = pty.openpty()
    p = subprocess.Popen([sys.executable, "-m", "fxtool", "scene", "build", str(tmp_path / "scene.toml"), "-j", "1"],
                         env=env, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    seen = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # the terminal closed with the process
            break
        if not chunk:
            break
        seen += chunk
    os.close(master)
    assert p.wait(timeout=120) == 0
    assert b"\r[" in seen and b"1/1 fx/e.fx" in seen


def test_crlf_and_bom_sources_are_cache_hits_on_a_no_change_rebuild(tmp_path):
    scene(tmp_path)
    for f in (tmp_path / "fx" / "e.fx", tmp_path / "inc" / "lib.fxh"):
        f.write_bytes(b"\xef\xbb\xbf" + f.read_bytes().replace(b"\n", b"\r\n"))
    status, first = run(tmp_path)
    assert status == 0 and first["cache"]["jobs_run"] == 1
    status, again = run(tmp_path)
    assert again["cache"]["jobs_run"] == 0 and again["counts"]["cache_hits"] == 2


def test_a_failure_from_a_missing_include_is_not_replayed_once_the_file_exists(tmp_path):
    scene(tmp_path)
    e = tmp_path / "fx" / "e.fx"
    e.write_text('#include "late.fxh"\n' + e.read_text())
    status, rep = run(tmp_path)
    assert status == 2 and {d["code"] for d in rep["diagnostics"]} == {"E0102"}
    (tmp_path / "inc" / "late.fxh").write_text("// now here\n")
    status, rep = run(tmp_path)
    assert status == 0 and rep["counts"]["emitted"] == 2


def test_includes_resolved_from_the_root_effects_folder_are_tracked(tmp_path):
    # NVIDIA's layout: fx/e.fx includes fx/include/a.fxh, which includes <include\\b.fxh>, meant from fx/ (the root
    # effect's folder), and b.fxh is Windows-1252: the scan packs it, the cache keys and the depfile name it
    (tmp_path / "fx" / "include").mkdir(parents=True)
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc" / "lib.fxh").write_text(HEADER)
    (tmp_path / "fx" / "e.fx").write_text('#include "include\\\\a.fxh"\n' + EFFECT)
    (tmp_path / "fx" / "include" / "a.fxh").write_text("#include <include\\\\b.fxh>\n")
    b = tmp_path / "fx" / "include" / "b.fxh"
    b.write_bytes(b"// \xd7 Windows-1252\nfloat3 shade_c(float3 c) { return c * 0.5; }\n")
    (tmp_path / "scene.toml").write_text(MANIFEST.format(defines="{}", uniforms="{ g_Steps = 1 }"))
    dep = tmp_path / "scene.d"
    status, rep = run(tmp_path, "--depfile", str(dep))
    assert status == 0 and rep["counts"]["emitted"] == 2, rep["diagnostics"]
    assert str(b) in dep.read_text() and str(tmp_path / "fx" / "include" / "a.fxh") in dep.read_text()
    status, again = run(tmp_path)
    assert again["cache"]["jobs_run"] == 0
    b.write_bytes(b"// \xd7 Windows-1252\n#define tint tint_b\n")  # an edit that reaches the passes: rebuilt
    status, edited = run(tmp_path)
    assert status == 0 and edited["cache"]["jobs_run"] == 1 and edited["counts"]["emitted"] == 2
