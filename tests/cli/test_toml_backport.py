"""On Python 3.10 the TOML readers (lint configuration, bench specs, scene manifests) use tomli: checked here by
hiding tomllib and providing a tomli that counts its calls."""
import subprocess
import sys

from helpers import REPO

CHILD = r"""
import sys, types
try:
    import tomllib as real
except ModuleNotFoundError:  # Python 3.10: the backport is the real one
    import tomli as real
callers = set()
tomli = types.ModuleType("tomli")
tomli.TOMLDecodeError = real.TOMLDecodeError
def loads(text, real_loads=real.loads):
    callers.add(sys._getframe(1).f_globals["__name__"])
    return real_loads(text)
tomli.loads = loads
sys.modules["tomli"] = tomli
sys.modules["tomllib"] = None  # `import tomllib` now fails, as on Python 3.10
import pathlib, tempfile
d = pathlib.Path(tempfile.mkdtemp())
(d / "fxtool.toml").write_text('[lint]\nselect = ["N"]\n')
(d / "a.fx").write_text("float4 ps_main() : COLOR { return 1; }\n")
from fxtool.lint.config import ConfigCache
ConfigCache(None).for_file(str(d / "a.fx"))
(d / "bench.toml").write_text("not toml =\n")
from fxtool.bench.spec import load_spec
from fxtool.diagnostics import FxError
try:
    load_spec(str(d / "bench.toml"))
except FxError as e:
    assert e.diagnostics[0].code == "E0800", e
from fxtool.scene.manifest import parse
try:
    parse('[scene]\nname = "x"\n', str(d / "scene.toml"))
except FxError:
    pass
print(" ".join(sorted(callers)))
"""


def test_the_toml_readers_fall_back_to_tomli():
    r = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                       env={"PYTHONPATH": str(REPO / "src")})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["fxtool.bench.spec", "fxtool.lint.config", "fxtool.scene.manifest"], r.stdout
