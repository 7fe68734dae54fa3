"""No-op scene builds answered from file metadata (scene.uptodate): the same report, output and exit status as a
full no-change rebuild, and every change that must send a build to the full path does: an edited include
outside the effect's folder, an edit that keeps size and mtime, a new file a glob matches, a new include that
shadows one, a removed output, another fxtool; git's racy rule for a file changed in the build's tick."""
import json
import os
import shutil
import time

import pytest
from helpers import CORPUS

from fxtool.cli import main
from fxtool.scene import uptodate

HEADER = "float3 shade(float3 c) { return c * 0.5; }\n"
EFFECT = """\
#include "lib.fxh"
float4 tint;
float4 ps_main() : COLOR { return float4(shade(tint.rgb), 1); }
technique lit { pass p0 { PixelShader = compile ps_2_0 ps_main(); } }
"""


def scene(d):
    """fx/*.fx including lib.fxh from ../headers (outside the manifest's and the effects' folders)."""
    (d / "proj" / "fx").mkdir(parents=True)
    (d / "headers").mkdir()
    (d / "headers" / "lib.fxh").write_text(HEADER)
    (d / "proj" / "fx" / "a.fx").write_text(EFFECT)
    (d / "proj" / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "out"\ninclude_dirs = ["../headers"]\n'
                                           '[[effect]]\npath = "fx/*.fx"\n')
    settle_folders(d)
    return d / "proj" / "scene.toml"


def build(m, capsys=None, *extra):
    status = main(["scene", "build", str(m), "-j", "1", *extra])
    rep = json.loads((m.parent / "out" / "scene-report.json").read_text())
    return status, rep, capsys.readouterr() if capsys else None


def settle(*paths):
    """Age files past the racy window, as time passing between builds would."""
    for p in paths:
        st = os.stat(p)
        os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns - 10_000_000_000))


def all_files(d):
    return [p for p in d.rglob("*") if p.is_file() and ".fxtool-cache" not in p.parts]


def settle_folders(d):
    """Folders just made are racy for a build that starts now (they have no content to hash again): age them."""
    settle(d, *(p for p in d.rglob("*") if p.is_dir()))


def test_a_no_op_is_answered_without_planning_and_says_what_a_full_no_op_says(tmp_path, monkeypatch, capsys):
    shutil.copytree(CORPUS, tmp_path / "Direct3D")
    m = tmp_path / "scene.toml"
    m.write_text('[scene]\ntargets = ["330"]\nout = "out"\n[[effect]]\npath = "Direct3D/**/*.fx"\n')
    settle_folders(tmp_path)
    status, first, _ = build(m, capsys)
    assert status == 1 and first["up_to_date"]["from_metadata"] is False
    settle(*all_files(tmp_path))
    state = [p for p in (tmp_path / ".fxtool-cache" / "state").iterdir()]
    assert len(state) == 1
    import fxtool.scene

    def no_plan(*a, **k):
        raise AssertionError("a no-op must not plan")
    monkeypatch.setattr(fxtool.scene, "plan", no_plan)
    status, fast, fast_out = build(m, capsys, "-v")
    assert status == 1 and fast["up_to_date"]["from_metadata"] is True
    assert fast["up_to_date"]["files_checked"] > 600  # the corpus, its outputs, the manifest and the report
    text = (tmp_path / "out" / "scene-report.json").read_text()
    assert text == json.dumps(json.loads(text), indent=2) + "\n"  # as write_report writes a report
    monkeypatch.undo()
    state[0].unlink()  # the same no-op through the full path
    status, full, full_out = build(m, capsys, "-v")
    assert status == 1 and full["up_to_date"]["from_metadata"] is False and full["cache"]["jobs_run"] == 0

    def same(r):
        return {k: v for k, v in r.items() if k not in ("seconds", "up_to_date")}
    assert same(fast) == same(full)
    assert fast_out.err == full_out.err and "error[E0212]" in fast_out.err  # the diagnostics, again

    def lines(out):
        return [ln.split(" (")[0] if ln.startswith("scene:") else ln for ln in out.splitlines()]
    assert lines(fast_out.out) == lines(full_out.out) and "[cached]" in fast_out.out and "[failed]" in fast_out.out


def test_touched_files_are_hashed_again_and_still_up_to_date(tmp_path, capsys):
    m = scene(tmp_path)
    build(m)
    settle(*all_files(tmp_path))
    build(m)  # answered by hashing every file again (settle changed their ctimes); recorded again
    os.utime(tmp_path / "headers" / "lib.fxh")
    status, rep, out = build(m, capsys, "--executor", "dask://127.0.0.1:9")  # nothing to send: no scheduler needed
    assert rep["jobs"] == {"executor": "dask://127.0.0.1:9", "slots": 0, "sent": 0, "retried": 0, "failed": 0}
    # hashed again: the touched header, and the report the last build wrote (after its start: racy by the rule)
    assert status == 0 and rep["up_to_date"]["from_metadata"] and rep["up_to_date"]["rehashed"] == 2
    assert "(up to date)" in out.out


@pytest.mark.parametrize("change", ["include outside", "same size and mtime", "new file", "shadowing include",
                                    "removed output", "edited output", "manifest", "fxtool version"])
def test_a_change_sends_the_build_to_the_full_path(tmp_path, monkeypatch, change):
    m = scene(tmp_path)
    _, first, _ = build(m)
    settle(*all_files(tmp_path))
    assert build(m)[1]["up_to_date"]["from_metadata"]
    header = tmp_path / "headers" / "lib.fxh"
    out_file = m.parent / first["outputs"][0]["files"][0]
    if change == "include outside":
        header.write_text(HEADER.replace("0.5", "0.25"))
    elif change == "same size and mtime":
        st = os.stat(header)
        header.write_text(HEADER.replace("0.5", "0.7"))
        os.utime(header, ns=(st.st_atime_ns, st.st_mtime_ns))
    elif change == "new file":
        (m.parent / "fx" / "b.fx").write_text(EFFECT.replace("0.5", "0.9"))
    elif change == "shadowing include":  # the effect's own folder is searched before include_dirs
        (m.parent / "fx" / "lib.fxh").write_text(HEADER.replace("0.5", "0.125"))
    elif change == "removed output":
        out_file.unlink()
    elif change == "edited output":
        out_file.write_text(out_file.read_text() + "// edited\n")
    elif change == "manifest":
        m.write_text(m.read_text().replace('"330"', '"330", "120"'))
    elif change == "fxtool version":
        import fxtool
        monkeypatch.setattr(fxtool, "__version__", "99.0.0")
    # a folder changed in the tick of a build's start cannot be trusted by the build after it: let the tick pass
    time.sleep(3 * (uptodate.COARSE_NS if os.stat(m.parent / "fx").st_mtime_ns % 10**9 == 0
                    else uptodate.FINE_NS) / 1e9)
    status, rep, _ = build(m)
    assert status == 0 and rep["up_to_date"]["from_metadata"] is False
    if change in ("include outside", "same size and mtime", "shadowing include"):
        assert rep["counts"]["emitted"] == 1 and rep["cache"]["jobs_run"] == 1
    if change == "new file":
        assert {o["effect"] for o in rep["outputs"]} == {"fx/a.fx", "fx/b.fx"}
    if change in ("removed output", "edited output"):
        assert out_file.read_bytes() == (m.parent / first["outputs"][0]["files"][0]).read_bytes()
        assert "// edited" not in out_file.read_text() and rep["files_written"] == 1
    again = build(m)[1]
    assert again["up_to_date"]["from_metadata"]  # and the next one is a no-op again


def test_the_racy_rule_hashes_a_file_changed_in_the_build_s_tick(tmp_path):
    f = tmp_path / "x.fxh"
    f.write_text("float a;\n")
    meta = uptodate._meta(str(f))
    from fxtool.scene.cache import text_hash
    recorded = text_hash("float b;\n")  # what the build read: the file changed after, in the same tick
    mtime = meta[1]
    tick = uptodate.COARSE_NS if mtime % 10**9 == 0 else uptodate.FINE_NS
    # the metadata is the same; a build that started in that tick (or before the change) must not trust it
    assert uptodate._unchanged(str(f), meta, recorded, since=mtime) is None
    assert uptodate._unchanged(str(f), meta, recorded, since=mtime + tick // 2) is None
    # a build that started later than a tick after the file's mtime trusts the metadata (the content is not read)
    assert uptodate._unchanged(str(f), meta, recorded, since=mtime + tick + 1) == 0
    assert uptodate._unchanged(str(f), meta, text_hash("float a;\n"), since=mtime) == 1
    # a file system with whole-second times: the window is two seconds
    assert uptodate.racy(5 * 10**9, 6 * 10**9 + 10**9 // 2) and not uptodate.racy(5 * 10**9, 8 * 10**9)
    assert not uptodate.racy(5 * 10**9 + 1, 5 * 10**9 + uptodate.FINE_NS + 2)


def test_dry_runs_and_incomplete_builds_record_no_state(tmp_path):
    m = scene(tmp_path)
    main(["scene", "build", str(m), "--dry-run"])
    assert not (m.parent / ".fxtool-cache" / "state").exists()
    (m.parent / "fx" / "a.fx").write_text('#include "later.fxh"\n' + EFFECT)  # an include that is not there yet
    status, rep, _ = build(m)
    assert status == 2 and not list((m.parent / ".fxtool-cache" / "state").glob("*"))
    (tmp_path / "headers" / "later.fxh").write_text("// here now\n")
    status, rep, _ = build(m)
    assert status == 0 and rep["up_to_date"]["from_metadata"] is False


def test_an_output_changed_before_the_state_is_recorded_is_not_taken_for_the_build_s(tmp_path, monkeypatch):
    m = scene(tmp_path)
    real = uptodate.record

    def record(path, start, manifest, hashes, written, report_path, report, *rest):
        out = os.path.join(manifest.root, report["outputs"][0]["files"][0])
        with open(out, "a") as f:
            f.write("// someone else's\n")
        return real(path, start, manifest, hashes, written, report_path, report, *rest)
    monkeypatch.setattr(uptodate, "record", record)
    build(m)
    assert not list((m.parent / ".fxtool-cache" / "state").glob("*"))
    monkeypatch.undo()
    status, rep, _ = build(m)  # the full path again: the output is made whole
    assert rep["up_to_date"]["from_metadata"] is False and rep["files_written"] == 1
