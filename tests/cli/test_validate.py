"""`glsl --validate` and `scene build --validate`: the real glslangValidator on what was written; a rejection is
E0999 at the GLSL file and line (exit 2), the validator missing from PATH is E0013 before anything is written.

A rejection is made by breaking the GLSL the backend returns (one statement appended to `main`'s body of the
fragment stage, at a line the test knows), so what is checked is the validator's real verdict and its mapping back
to the file written."""
import dataclasses
import re
import shutil
import textwrap

import pytest
from helpers import SAMPLES

import fxtool.back.glsl as glsl_backend
from fxtool.back.glsl.targets import TARGET_NAMES
from fxtool.cli import main

GLSLANG = shutil.which("glslangValidator")
needs_validator = pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (glslang-tools)")
SAMPLE = SAMPLES / "oren_nayar.fx"
BROKEN = "    undeclared_by_fxtool = 1.0;"


def _break(program):
    """The program with BROKEN as the last statement of the fragment stage's main (its line: the returned int)."""
    lines = program.fragment.splitlines()
    close = max(i for i, line in enumerate(lines) if line.startswith("}"))
    lines.insert(close, BROKEN)
    return dataclasses.replace(program, fragment="\n".join(lines) + "\n"), close + 1


@pytest.fixture
def broken_glsl(monkeypatch):
    """Every pass the GLSL backend emits gets BROKEN; {pass name: its 1-based line in the .frag}."""
    lines = {}
    emit_pass, emit_effect = glsl_backend.emit_pass, glsl_backend.emit_effect

    def broken_pass(*a, **kw):
        p, lines[a[2]] = _break(emit_pass(*a, **kw))
        return p

    def broken_effect(*a, **kw):
        out = []
        for p in emit_effect(*a, **kw):
            p, lines[p.pass_name] = _break(p)
            out.append(p)
        return out
    monkeypatch.setattr(glsl_backend, "emit_pass", broken_pass)
    monkeypatch.setattr(glsl_backend, "emit_effect", broken_effect)
    return lines


@needs_validator
@pytest.mark.parametrize("target", TARGET_NAMES)
def test_what_fxtool_writes_validates_on_every_target(tmp_path, capsys, target):
    assert main(["glsl", str(SAMPLE), "--target", target, "--validate", "-o", str(tmp_path)]) == 0
    assert "error" not in capsys.readouterr().err
    assert sorted(tmp_path.glob("*.frag")) and sorted(tmp_path.glob("*.vert"))


@needs_validator
def test_a_rejection_is_e0999_at_the_glsl_file_and_line_and_exits_2(tmp_path, capsys, broken_glsl):
    assert main(["glsl", str(SAMPLE), "--validate", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    frags = sorted(tmp_path.glob("*.frag"))
    assert frags and len(broken_glsl) == len(frags)
    for frag in frags:  # still written: the message points into it
        line = broken_glsl[frag.stem.split(".", 1)[1]]
        assert frag.read_text().splitlines()[line - 1] == BROKEN
        col = BROKEN.index("undeclared") + 1
        assert f"{frag}:{line}:{col}: error[E0999]: glslangValidator rejects GLSL that fxtool wrote" in err
        assert "'undeclared_by_fxtool' : undeclared identifier" in err
    assert BROKEN.strip() in err and "^" in err  # the line and a caret
    assert ".vert:" not in err  # the vertex stages are fine
    assert "Traceback" not in err


@needs_validator
def test_printed_programs_are_validated_too(capsys, broken_glsl):
    assert main(["glsl", str(SAMPLE), "--validate", "--target", "300es"]) == 2
    out, err = capsys.readouterr()
    assert "// ===== " in out and BROKEN in out
    found = re.findall(r"^<stdout>/(\S+\.frag):(\d+):\d+: error\[E0999\]", err, re.M)
    assert found and all(int(line) == broken_glsl[name.split(".")[1]] for name, line in found)


def test_no_validator_on_path_is_e0013_before_anything_is_written(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    out = tmp_path / "out"
    assert main(["glsl", str(SAMPLE), "--validate", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "error[E0013]: --validate needs glslangValidator on PATH" in err and "glslang-tools" in err
    assert not out.exists()
    (tmp_path / "scene.toml").write_text('[scene]\ntargets = ["330"]\nout = "build"\n[[effect]]\npath = "x.fx"\n')
    assert main(["scene", "build", str(tmp_path / "scene.toml"), "--validate"]) == 2
    assert "error[E0013]" in capsys.readouterr().err and not (tmp_path / "build").exists()


def _scene(tmp_path):
    shutil.copy(SAMPLE, tmp_path / "oren_nayar.fx")
    (tmp_path / "scene.toml").write_text(textwrap.dedent("""\
        [scene]
        targets = ["330", "100es"]
        out = "build"
        [[effect]]
        path = "oren_nayar.fx"
    """))
    return ["scene", "build", str(tmp_path / "scene.toml"), "-j", "1", "--validate"]


@needs_validator
def test_scene_build_validates_what_it_wrote(tmp_path, capsys):
    assert main(_scene(tmp_path)) == 0
    assert "E0999" not in capsys.readouterr().err
    assert len(list((tmp_path / "build").rglob("*.frag"))) >= 2


@needs_validator
def test_scene_build_reports_a_rejection_as_e0999_and_exits_2(tmp_path, capsys, broken_glsl):
    assert main(_scene(tmp_path)) == 2
    err = capsys.readouterr().err
    frags = sorted((tmp_path / "build").rglob("*.frag"))
    assert len(frags) >= 2
    for frag in frags:
        line = frag.read_text().splitlines().index(BROKEN) + 1
        assert f"{frag.relative_to(tmp_path)}:{line}:" in err or f"{frag}:{line}:" in err
    assert err.count("error[E0999]") == len(frags)
