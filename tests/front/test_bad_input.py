"""Bad input: every failure is a located diagnostic with exit code 2 — never a traceback, never a hang — and
cost grows linearly with input size. Includes a mutation fuzz test over the samples."""
import os
import subprocess
import sys

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fxtool
from helpers import REPO, all_samples
from synth import generated_effect as _generated_effect


def run_cli(*args, input_bytes=None, cwd=None, timeout=120):
    """The CLI in a subprocess; `timeout` only turns a hang into a failure (no test asserts a duration)."""
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    return subprocess.run([sys.executable, "-m", "fxtool", *args], capture_output=True, timeout=timeout, env=env,
                          cwd=cwd)


def expect_clean_failure(path, code, line=None, col=None):
    r = run_cli("reflect", str(path))
    err = r.stderr.decode("utf-8", "replace")
    assert r.returncode == 2, err
    assert "Traceback" not in err
    head = err.splitlines()[0]
    assert f"error[{code}]" in head, err
    if line is not None:
        assert head.startswith(f"{path}:{line}:{col}:"), head
    assert err.count("\n") >= 3 or line is None, err  # the source line and a caret follow
    return err


def test_invalid_utf8(tmp_path):
    p = tmp_path / "bad.fx"
    p.write_bytes(b"float a;\nfloat b\xff\xfe = 1;\n")
    r = run_cli("reflect", "--encoding", "utf-8", str(p))
    err = r.stderr.decode("utf-8")
    assert r.returncode == 2 and err.startswith(f"{p}:2:8: error[E0004]: invalid UTF-8 (byte 0xff)"), err
    # by default the file is Windows-1252 (W0006), and the lexer meets the character it decodes to
    err = expect_clean_failure(p, "E0002", 2, 8)
    assert "unexpected character '\u00ff'" in err and "float b\u00ff\u00fe = 1;" in err


def test_nul_byte(tmp_path):
    p = tmp_path / "nul.fx"
    p.write_bytes(b"float a;\nfl\x00oat b;\n")
    err = expect_clean_failure(p, "E0005", 2, 3)
    assert "\x00" not in err and "fl\\x00oat b;" in err  # the source line, the NUL escaped
    p.write_bytes(b"float a\xff;\nfl\x00oat b;\n")  # NUL wins over bytes that are not UTF-8, in every encoding
    for encoding in ("auto", "utf-8", "cp1252"):
        r = run_cli("reflect", "--encoding", encoding, str(p))
        assert r.returncode == 2 and r.stderr.startswith(f"{p}:2:3: error[E0005]".encode()), r.stderr


def test_binary_garbage(tmp_path):
    p = tmp_path / "garbage.fx"
    p.write_bytes(bytes(range(1, 256)) * 20)
    r = run_cli("reflect", str(p))
    assert r.returncode == 2 and b"Traceback" not in r.stderr and b"error[E" in r.stderr
    # no raw control character reaches the terminal (new lines and tabs apart)
    assert not any(c < 0x20 and c not in (0x09, 0x0A) for c in r.stderr), r.stderr


def test_unterminated_comment_and_string(tmp_path):
    p = tmp_path / "c.fx"
    p.write_text("float a;\n/* no end\nfloat b;\n")
    expect_clean_failure(p, "E0104", 2, 1)
    p.write_text('float a;\nstring s = "no end;\n')
    err = expect_clean_failure(p, "E0002", 2, 12)
    assert "unterminated string" in err


def test_deep_nesting_is_rejected_quickly(tmp_path):
    p = tmp_path / "deep.fx"
    p.write_text("float f() { return " + "(" * 10000 + "1" + ")" * 10000 + "; }\n")
    err = expect_clean_failure(p, "E0003", 1, 219)
    assert "nesting deeper than 200" in err
    p.write_text("void f() " + "{" * 10000 + "}" * 10000 + "\n")
    expect_clean_failure(p, "E0003")


def test_moderate_nesting_works():
    e = fxtool.loads("float f() { return " + "(" * 150 + "1" + ")" * 150 + "; }")
    assert e.function("f") is not None


def test_missing_include_and_cycle(tmp_path):
    (tmp_path / "a.fxh").write_text('#include "b.fxh"\n')
    (tmp_path / "b.fxh").write_text('#include "a.fxh"\n')
    p = tmp_path / "main.fx"
    p.write_text('float x;\n#include "a.fxh"\n')
    expect_clean_failure(p, "E0103")
    p.write_text('float x;\n#include "nope.fxh"\n')
    err = expect_clean_failure(p, "E0102")
    assert err.startswith(f"{p}:2:") and "nope.fxh" in err


def test_include_from_the_parent_folder(tmp_path):
    (tmp_path / "common.fxh").write_text("float common;\n")
    d = tmp_path / "proj"
    d.mkdir()
    p = d / "main.fx"
    p.write_text('#include "../common.fxh"\n')
    r = run_cli("reflect", str(p))
    assert r.returncode == 0 and b"common" in r.stdout, r.stderr


def test_missing_file_and_directory(tmp_path):
    r = run_cli("reflect", str(tmp_path / "none.fx"))
    assert r.returncode == 2 and b"error[E0006]" in r.stderr and b"Traceback" not in r.stderr
    r = run_cli("reflect", str(tmp_path))
    assert r.returncode == 2 and b"error[E0006]" in r.stderr


def test_usage_error_exit_2():
    r = run_cli("reflect")
    assert r.returncode == 2 and b"Traceback" not in r.stderr
    r = run_cli("no-such-command")
    assert r.returncode == 2


def test_memory_grows_linearly():
    """Peak memory of loading per source line stays flat from 1 800 to 14 400 lines (tracemalloc)."""
    import tracemalloc
    fxtool.loads(_generated_effect(5))

    def per_line(n):
        src = _generated_effect(n)
        tracemalloc.start()
        try:
            effect = fxtool.loads(src)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert len(effect.functions) == n
        return peak / src.count("\n")

    small, large = per_line(180), per_line(1440)
    assert large < small * 1.5, (small, large)


def test_five_megabyte_file(tmp_path):
    src = _generated_effect(30000)
    src = src[: 5 * 1024 * 1024]
    src = src[: src.rfind("\n}\n") + 3]
    p = tmp_path / "big.fx"
    p.write_text(src)
    assert p.stat().st_size > 4.5 * 1024 * 1024
    r = run_cli("reflect", "--output-format", "json", str(p), timeout=900)  # seconds alone; minutes on a loaded machine
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.count(b'"signature"') > 12000


SAMPLE_TEXTS = [p.read_text() for p in all_samples()]
MUTATION_BYTES = list("{}()[];,.=<>+-*/#\"'\\\n \t0x_") + ["/*", "*/", "//", "#include \"x\"", "#if", "#endif",
                                                        "struct", "technique", "pass", "\x00", "\udcff"]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_fuzz_mutated_samples_never_crash(data):
    """Random edits of real samples either load or raise FxError with located diagnostics — nothing else."""
    src = data.draw(st.sampled_from(SAMPLE_TEXTS))
    for _ in range(data.draw(st.integers(1, 4))):
        pos = data.draw(st.integers(0, len(src)))
        op = data.draw(st.sampled_from(["insert", "delete", "duplicate"]))
        if op == "insert":
            src = src[:pos] + data.draw(st.sampled_from(MUTATION_BYTES)) + src[pos:]
        elif op == "delete":
            src = src[:pos] + src[pos + data.draw(st.integers(1, 40)):]
        else:
            src = src[:pos] + src[pos:pos + 200] + src[pos:]
    src = src.encode("utf-8", "surrogateescape").decode("utf-8", "replace")
    try:
        fxtool.loads(src, "fuzz.fx")
    except fxtool.FxError as e:
        assert e.diagnostics
        for d in e.diagnostics:
            assert d.code and d.message and d.line >= 1 and d.column >= 1


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=400))
def test_fuzz_random_bytes_through_decoder(blob):
    from fxtool.source import decode_source
    try:
        fxtool.loads(decode_source(blob, "blob.fx"), "blob.fx")
    except fxtool.FxError as e:
        assert all(d.line >= 1 and d.column >= 1 for d in e.diagnostics)
