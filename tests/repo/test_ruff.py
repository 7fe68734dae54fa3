"""The project's own Python is ruff-clean under the [tool.ruff] settings in pyproject.toml (`ruff check .`)."""
import os
import shutil
import subprocess
import sys

import pytest

from helpers import REPO


def _ruff() -> list:
    """The command that runs ruff: this interpreter's ruff package, else a `ruff` on PATH. Skips when there is
    none, except in CI (CI=true, as tools/test.sh checks for glslangValidator), where ruff comes with `.[test]`."""
    try:
        import ruff  # noqa: F401
        return [sys.executable, "-m", "ruff"]
    except ImportError:
        pass
    exe = shutil.which("ruff")
    if exe:
        return [exe]
    if os.environ.get("CI") == "true":
        pytest.fail("ruff is not installed in CI (it is in the `test` extras: pip install -e '.[test]')")
    pytest.skip("ruff not installed (pip install -e '.[test]')")


def _check(*args) -> subprocess.CompletedProcess:
    return subprocess.run([*_ruff(), "check", "--no-cache", "--output-format", "concise", *args], cwd=REPO,
                          capture_output=True, text=True, timeout=120)


def test_repository_is_ruff_clean():
    r = _check(".")
    version = subprocess.run([*_ruff(), "--version"], capture_output=True, text=True).stdout.strip()
    assert r.returncode == 0, f"`ruff check .` ({version}) reports findings:\n{r.stdout}{r.stderr}"


def test_the_settings_flag_what_they_should(tmp_path):
    # the same settings on a file outside the repository: the selected rules fire, at 120 columns
    bad = tmp_path / "bad.py"
    bad.write_text("import os\nl = 1; x = 2\n" + f"y = '{'a' * 114}'\n" + f"z = '{'b' * 115}'\n")
    r = _check("--config", str(REPO / "pyproject.toml"), str(bad))
    assert r.returncode == 1, r.stdout + r.stderr
    found = sorted(line.split(": ", 1)[1].split()[0] for line in r.stdout.splitlines() if line.startswith(str(bad)))
    assert found == ["E501", "E702", "E741", "F401"], r.stdout  # E501 on z's 121 columns only, not y's 120
