"""The fxtool pytest plugin, run on test projects by pytester (issue 26 item 2): the fixtures, the marker's
defines and include folders, parametrisation over entries and passes, assert_close's failure message,
fx_image_regression's store / compare / regenerate cycle, fx_gpu_agree, hypothesis strategies, `-p no:fxtool`."""
import shutil

import numpy as np
import pytest

pytest_plugins = ["pytester"]

EFFECT = """
#include "lib.fxh"
float gain = 2.0;
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
float4 ps_main(float3 value : TEXCOORD0) : COLOR { return float4(scaled(value) * gain, 1); }
float4 ps_flat() : COLOR { return float4(FLAT, 0, 0, 1); }
technique t
{
    pass lit { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); }
    pass flat { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_flat(); }
}
"""
LIB = "float3 scaled(float3 v) { return v * SCALE; }\n"

TESTS = '''
import numpy as np
import pytest
from fxtool.testing import assert_close

pytestmark = pytest.mark.fxtool("effect.fx", defines={"SCALE": "0.5", "FLAT": "0.25"}, include=["inc"])

def test_entry_matches(fx_entry):
    x = np.linspace(-1, 1, 12).reshape(4, 3)
    assert_close(fx_entry("ps_main")({"value": x}), {"COLOR0": np.c_[x, np.ones(4)]})

@pytest.mark.fxtool(defines={"SCALE": "0.75"})
def test_the_closer_marker_overrides_a_define(fx_entry):
    x = np.ones((2, 3))
    assert_close(fx_entry("ps_main")({"TEXCOORD0": x})["COLOR0"][:, 0], 1.5)

def test_entry_is_off(fx_entry):
    x = np.linspace(-1, 1, 12).reshape(4, 3)
    inputs = {"value": x}
    assert_close(fx_entry("ps_main")(inputs), {"COLOR0": np.c_[x * 1.001, np.ones(4)]}, inputs=inputs)

def test_every_entry(fx_entry_name, fx_entry):
    assert fx_entry().entry == fx_entry_name

def test_every_pass(fx_pass_name, fx_pass):
    images = fx_pass()("quad", size=(4, 4))
    assert images["COLOR0"].shape == (4, 4, 4)

def test_effect_by_argument(fx_effect):
    assert [f.name for f in fx_effect("effect.fx", defines={"SCALE": "1"}).functions][:1] == ["scaled"]
'''


@pytest.fixture
def project(pytester):
    pytester.makefile(".fx", effect=EFFECT)
    (pytester.path / "inc").mkdir()
    (pytester.path / "inc" / "lib.fxh").write_text(LIB)
    pytester.makepyfile(test_project=TESTS)
    return pytester


def test_the_fixtures_pass_and_fail_as_they_should(project):
    result = project.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(passed=8, failed=1)  # 3 entries and 2 passes parametrised
    out = result.stdout.str()
    # assert_close names the output, how many lanes differ, the worst lanes and their inputs
    assert "COLOR0: 4 of 4 lanes differ (atol=1e-06 + rtol=1e-05*|expected|)" in out
    assert "max |actual - expected| = 0.000999" in out
    assert "lane 0: actual [-1." in out and "expected [-1.001," in out and "value = [-1." in out


def test_parametrisation_names_every_entry_and_pass(project):
    result = project.runpytest("-p", "no:cacheprovider", "-v", "-k", "every")
    result.stdout.fnmatch_lines(["*test_every_entry?vs_main? PASSED*", "*test_every_entry?ps_main? PASSED*",
                                 "*test_every_entry?ps_flat? PASSED*", "*test_every_pass?t/lit? PASSED*",
                                 "*test_every_pass?t/flat? PASSED*"])
    result.assert_outcomes(passed=5)


def test_no_fxtool_turns_the_plugin_off(project):
    result = project.runpytest("-p", "no:cacheprovider", "-p", "no:fxtool", "-k", "entry_matches")
    result.stdout.fnmatch_lines(["*fixture 'fx_entry' not found*"])
    assert result.ret != 0


def test_a_parametrised_test_without_the_effect_is_a_usage_error(pytester):
    pytester.makepyfile("def test_x(fx_entry_name):\n    pass\n")
    result = pytester.runpytest("-p", "no:cacheprovider")
    assert "needs @pytest.mark.fxtool(path) naming the effect" in result.stderr.str() + result.stdout.str()
    assert result.ret != 0


IMAGES = '''
import numpy as np
import pytest

@pytest.mark.fxtool("effect.fx", defines={"SCALE": "1", "FLAT": "LEVEL"}, include=["inc"])
def test_flat_pass(fx_pass, fx_image_regression):
    fx_image_regression(fx_pass("t", "flat")("quad", size=(8, 8))["COLOR0"])
'''


def test_image_regression_stores_compares_and_regenerates(project):
    project.makepyfile(test_images=IMAGES.replace("LEVEL", "0.25"))
    golden = project.path / "fx_images" / "test_images-test_flat_pass.png"
    first = project.runpytest("-p", "no:cacheprovider", "test_images.py")
    first.assert_outcomes(failed=1)
    first.stdout.fnmatch_lines(["*no stored image: wrote*test_images-test_flat_pass.png*"])
    assert golden.is_file()
    project.runpytest("-p", "no:cacheprovider", "test_images.py").assert_outcomes(passed=1)
    project.makepyfile(test_images=IMAGES.replace("LEVEL", "0.75"))  # the pass now draws another colour
    changed = project.runpytest("-p", "no:cacheprovider", "test_images.py", f"--basetemp={project.path / 'tmp'}")
    changed.assert_outcomes(failed=1)
    changed.stdout.fnmatch_lines(["*image differs from*64 of 64 pixels by more than 0.007843*"])
    assert list((project.path / "tmp").rglob("*.diff.png")) and list((project.path / "tmp").rglob("*.actual.png"))
    project.runpytest("-p", "no:cacheprovider", "test_images.py", "--fxtool-regen").assert_outcomes(passed=1)
    project.runpytest("-p", "no:cacheprovider", "test_images.py").assert_outcomes(passed=1)
    from PIL import Image
    assert np.asarray(Image.open(golden))[0, 0].tolist() == [191, 0, 0, 255]  # 0.75 in 8 bits


GPU = '''
import pytest

@pytest.mark.fxtool("effect.fx", defines={"SCALE": "1", "FLAT": "0.5"}, include=["inc"])
def test_agree(fx_gpu_agree):
    cpu, gpu = fx_gpu_agree("t", "flat", mesh="quad", size=(16, 16))
    assert cpu.shape == gpu.shape == (16, 16, 4)
'''


def test_gpu_agree_passes_where_mesa_draws_the_same_or_skips_with_the_reason(project):
    project.makepyfile(test_gpu=GPU)
    result = project.runpytest("-p", "no:cacheprovider", "-rs", "test_gpu.py")
    try:
        from fxtool.run import mesa
        mesa.context()
    except Exception:  # noqa: BLE001 - no moderngl or no EGL: the fixture must say so
        result.assert_outcomes(skipped=1)
        result.stdout.fnmatch_lines(["*fx_gpu_agree needs*"])
        return
    result.assert_outcomes(passed=1)


PROPERTY = '''
from pathlib import Path
import numpy as np
from hypothesis import Phase, given, settings
import fxtool
from fxtool.testing import strategies

PS = fxtool.loads("""
float k < float UIMin = 0.5; float UIMax = 2; > = 1;
float4 ps(float3 normal_world : TEXCOORD0, float3 x : TEXCOORD1) : COLOR
{ return float4(normal_world / k, sqrt(x.x)); }
""", "prop.fx").compile_numpy("ps")

@settings(max_examples=20, deadline=None)
@given(strategies.arguments(PS))
def test_unit_normals_stay_unit(args):
    inputs, uniforms = args
    assert 0.5 <= uniforms["k"] <= 2
    assert np.allclose(np.linalg.norm(inputs["TEXCOORD0"], axis=1), 1, atol=1e-5)
    out = PS(*args)["COLOR0"]
    assert (np.linalg.norm(out[:, :3], axis=1) <= 2.0001).all()

@settings(max_examples=20, deadline=None, phases=[Phase.generate])  # the failure found, not shrunk
@given(strategies.arguments(PS))
def test_never_nan(args):
    assert np.isfinite(PS(*args)["COLOR0"]).all()

@settings(max_examples=20, deadline=None)
@given(strategies.arguments(PS, domains={"x": [0, 10]}))
def test_never_nan_in_a_narrower_domain(args):
    assert np.isfinite(PS(*args)["COLOR0"]).all()
'''


def test_strategies_draw_inside_the_domains_and_find_what_leaves_them(pytester):
    pytester.makepyfile(test_property=PROPERTY)
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(passed=2, failed=1)
    result.stdout.fnmatch_lines(["*FAILED*test_never_nan -*"])  # sqrt of a negative x: hypothesis finds one


def test_the_example_project_passes(tmp_path):
    """examples/shader-tests, copied and run as its users run it (its golden image included)."""
    import subprocess
    import sys

    from helpers import REPO
    copy = tmp_path / "shader-tests"
    shutil.copytree(REPO / "examples" / "shader-tests", copy, ignore=shutil.ignore_patterns("__pycache__"))
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider"], cwd=copy,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
    assert " passed" in r.stdout and "failed" not in r.stdout
    assert not list((copy / "fx_images").glob("*.diff.png"))
