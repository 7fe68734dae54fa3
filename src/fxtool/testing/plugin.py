"""The fxtool pytest plugin: effect, entry and pass fixtures, image regression, GPU agreement, parametrisation.

Registered as the pytest11 entry point `fxtool` (`-p no:fxtool` turns it off); docs/testing.md.

Importing it loads nothing but pytest: fxtool's front end, numpy, Pillow and moderngl load in the fixtures that
use them, so a suite that never asks for a fixture pays nothing for the plugin at start-up.
"""
from __future__ import annotations

import pytest

MARKER = ("fxtool(path=None, *, defines=None, include=None, dtype='float32'): the effect file (relative to the "
          "test file) that fx_effect, fx_entry and fx_pass load, its defines and include folders; "
          "fx_entry_name / fx_pass_name arguments parametrise the test over its entries / passes")
# (path, defines, include) -> Effect, per session (on the config: a module-level cache would outlive the fxtool
# modules of an in-process pytester run)
_EFFECTS = pytest.StashKey[dict]()


def pytest_addoption(parser):
    group = parser.getgroup("fxtool", "fxtool shader tests")
    group.addoption("--fxtool-regen", action="store_true", default=False,
                    help="rewrite the stored images of fx_image_regression instead of comparing with them")


def pytest_configure(config):
    config.addinivalue_line("markers", MARKER)
    config.stash[_EFFECTS] = {}


def _options(node, where):
    """(path, defines, include, dtype) from the fxtool markers of a test, the closest marker winning."""
    path, defines, include, dtype = None, {}, [], "float32"
    for m in reversed(list(node.iter_markers("fxtool"))):  # farthest first: the closer ones override
        if len(m.args) > 1:
            raise pytest.UsageError(f"{node.nodeid}: fxtool marker takes one path, not {m.args!r}")
        path = m.args[0] if m.args else m.kwargs.get("path", path)
        defines.update(m.kwargs.get("defines") or {})
        include += [str(i) for i in (m.kwargs.get("include") or ())]
        dtype = m.kwargs.get("dtype", dtype)
    return path, defines, include, dtype


def load_effect(config, path, defines=None, include=None, base=None):
    """The effect at `path` (relative to `base`), loaded once a session for the same defines and includes."""
    from pathlib import Path

    import fxtool
    p = Path(path)
    if base is not None and not p.is_absolute():
        p = Path(base) / p
    incl = tuple(str(Path(base) / i) if base is not None and not Path(i).is_absolute() else str(i)
                 for i in include or ())
    key = (str(p.resolve()), tuple(sorted((defines or {}).items())), incl)
    cache = config.stash[_EFFECTS]
    if key not in cache:
        cache[key] = fxtool.load(str(p), defines=dict(defines or {}), include_dirs=list(incl) or None)
    return cache[key]


def pytest_generate_tests(metafunc):
    """fx_entry_name / fx_pass_name: one test per entry / pass of the marker's effect."""
    wanted = [n for n in ("fx_entry_name", "fx_pass_name") if n in metafunc.fixturenames]
    if not wanted:
        return
    from . import entry_names, pass_names
    path, defines, include, _ = _options(metafunc.definition, metafunc.definition.nodeid)
    if path is None:
        raise pytest.UsageError(f"{metafunc.definition.nodeid}: {', '.join(wanted)} needs "
                                "@pytest.mark.fxtool(path) naming the effect")
    effect = load_effect(metafunc.config, path, defines, include, metafunc.definition.path.parent)
    for name in wanted:
        values = entry_names(effect) if name == "fx_entry_name" else pass_names(effect)
        metafunc.parametrize(name, values, ids=values)


class _Request:
    """What the fixtures share: the test's marker options and where its files are."""

    def __init__(self, request):
        self.request = request
        self.path, self.defines, self.include, self.dtype = _options(request.node, request.node.nodeid)
        self.base = request.path.parent

    def effect(self, path=None, defines=None, include=None):
        path = path if path is not None else self.path
        if path is None:
            pytest.fail("no effect: give a path, or mark the test @pytest.mark.fxtool('effect.fx')",
                        pytrace=False)
        return load_effect(self.request.config, path, {**self.defines, **(defines or {})},
                           [*self.include, *(include or ())], self.base)

    def param(self, name):
        return self.request.getfixturevalue(name) if name in self.request.fixturenames else None


@pytest.fixture
def fx_effect(request):
    """`fx_effect(path=None, *, defines=None, include=None)`: the loaded effect (`fxtool.load`), by default the
    marker's; defines and include folders add to the marker's; paths are relative to the test file."""
    return _Request(request).effect


@pytest.fixture
def fx_entry(request):
    """`fx_entry(name=None, *, effect=None, dtype=None, **options)`: an entry compiled to NumPy
    (`effect.compile_numpy`); `name` defaults to the test's fx_entry_name parameter."""
    r = _Request(request)

    def compile_entry(name=None, *, effect=None, dtype=None, **options):
        name = name if name is not None else r.param("fx_entry_name")
        if name is None:
            pytest.fail("fx_entry needs an entry name (or a fx_entry_name parameter)", pytrace=False)
        return (effect or r.effect()).compile_numpy(name, dtype=dtype or r.dtype, **options)
    return compile_entry


@pytest.fixture
def fx_pass(request):
    """`fx_pass(technique=None, pass_=None, *, effect=None, dtype=None)`: a pass compiled to NumPy
    (`effect.compile_pass`, callable: it draws the pass); defaults to the test's fx_pass_name parameter
    ("technique/pass"), else the first pass."""
    r = _Request(request)

    def compile_pass(technique=None, pass_=None, *, effect=None, dtype=None):
        if technique is None and r.param("fx_pass_name") is not None:
            technique, pass_ = r.param("fx_pass_name").split("/", 1)
        return (effect or r.effect()).compile_pass(technique, pass_, dtype=dtype or r.dtype)
    return compile_pass


@pytest.fixture
def fx_image_regression(request, tmp_path):
    """`fx_image_regression(image, name=None, threshold=2/255)`: compare an (H, W, 4) image in [0, 1] with the
    PNG stored next to the test (fx_images/<module>-<test>[-<name>].png): it passes when no channel of any
    pixel differs by more than `threshold`. A missing PNG is written and the test fails (review it, rerun);
    --fxtool-regen rewrites it. On a mismatch the image and the difference are written to the test's tmp_path."""
    from .images import ImageRegression
    return ImageRegression(request, tmp_path)


@pytest.fixture
def fx_gpu_agree(request):
    """`fx_gpu_agree(technique=None, pass_=None, *, effect=None, mesh="sphere", size=(64, 64), uniforms=None,
    textures=None, rtol=1e-4, atol=1e-4, max_mismatch=0.02)`: draw a pass by the NumPy backend and by Mesa
    (GLSL, EGL), assert they agree and return (numpy image, gl image). Skipped with the reason where the `gl`
    extra or EGL is missing."""
    r = _Request(request)

    def agree(technique=None, pass_=None, *, effect=None, **kw):
        from .images import gpu_agree
        __tracebackhide__ = True
        if technique is None and r.param("fx_pass_name") is not None:
            technique, pass_ = r.param("fx_pass_name").split("/", 1)
        return gpu_agree(effect or r.effect(), technique, pass_, **kw)
    return agree
