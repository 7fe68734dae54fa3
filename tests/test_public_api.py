"""The public Python API, called as the README's "From Python" block calls it.

fxtool.load / fxtool.loads, the effect's compile_numpy (numbers checked against an independent Oren-Nayar
reference) and compile_pass, fxtool.back.glsl.emit_pass and fxtool.FxError's diagnostics; and the path that
hands users a copy of an effect (--set's specialization).
"""
import shutil
import subprocess

import numpy as np
import pytest

import fxtool
from brdf_reference import qualitative_on
from fxtool.back.glsl import emit_pass
from fxtool.diagnostics import Span
from fxtool.effect import Effect as UserEffect
from fxtool.ir import nodes as N
from fxtool.proc.select import set_values

from helpers import SAMPLES

ORENNAYAR = SAMPLES / "oren_nayar.fx"
ALBEDO = 0.8  # the sample's albedo default (light_color defaults to white)
GLSLANG = shutil.which("glslangValidator")


def directions(count=64, seed=20):
    """(n_world, l_world, v_world): normals and light/view vectors in their upper hemisphere, away from grazing
    angles (where float32 and the float64 reference part), unnormalised (the shader normalises)."""
    rng = np.random.default_rng(seed)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    out = [n]
    for scale in (3.0, 0.5):
        d = rng.normal(size=(count, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        d = np.where(((d * n).sum(1) < 0)[:, None], -d, d)
        out.append(d * scale)
    keep = ((out[1] * n).sum(1) > 0.1) & ((out[2] * n).sum(1) > 0.1)
    return tuple(a[keep] for a in out)


def expected_color(n_world, l_world, v_world, roughness):
    diffuse = qualitative_on(n_world, l_world, v_world, roughness)
    return np.concatenate([np.repeat(ALBEDO * diffuse[:, None], 3, 1), np.ones((len(diffuse), 1))], 1)


def shade(ps, roughness):
    n_world, l_world, v_world = directions()
    out = ps({"TEXCOORD0": n_world, "TEXCOORD1": l_world, "TEXCOORD2": v_world}, {"roughness": roughness})
    return out["COLOR0"], expected_color(n_world, l_world, v_world, roughness)


@pytest.mark.parametrize("roughness", [0.5, 0.0, 1.0])
def test_load_then_compile_numpy_shades_as_the_reference(roughness):
    effect = fxtool.load(str(ORENNAYAR))
    ps = effect.compile_numpy("ps_main")
    got, want = shade(ps, roughness)
    assert got.dtype == np.float32 and got.shape == (len(want), 4) and len(want) > 20
    np.testing.assert_allclose(got, want, rtol=1e-4, atol=1e-5)


def test_loads_and_float64_give_the_same_shader():
    text = ORENNAYAR.read_text()
    from_text = fxtool.loads(text, filename="x.fx")
    got32, want = shade(from_text.compile_numpy("ps_main"), 0.5)
    got64, _ = shade(from_text.compile_numpy("ps_main", dtype="float64"), 0.5)
    assert got64.dtype == np.float64
    np.testing.assert_allclose(got64, want, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(got32, shade(fxtool.load(str(ORENNAYAR)).compile_numpy("ps_main"), 0.5)[0])


def test_the_loaded_effect_is_the_model_with_the_backend_entry_points():
    effect = fxtool.load(str(ORENNAYAR))
    assert isinstance(effect, N.Effect) and isinstance(effect, UserEffect)
    assert [f.name for f in effect.functions] == ["vs_main", "ps_main"]
    assert isinstance(fxtool.loads(ORENNAYAR.read_text(), "x.fx", recover=True), UserEffect)


def test_compile_pass_gives_both_stages_of_the_pass():
    effect = fxtool.load(str(ORENNAYAR))
    vs, ps = effect.compile_pass("oren_nayar_rewrite", "p0")
    assert (vs.entry, vs.stage, ps.entry, ps.stage) == ("vs_main", "vertex", "ps_main", "pixel")
    got, want = shade(ps, 0.5)
    np.testing.assert_allclose(got, want, rtol=1e-4, atol=1e-5)
    pos_object = np.array([[1.0, 2.0, 3.0, 1.0], [-1.0, 0.5, 0.0, 1.0]])
    world = np.diag([2.0, 2.0, 2.0, 1.0])
    out = vs({"POSITION0": pos_object, "NORMAL0": np.tile([0.0, 0.0, 1.0], (2, 1))},
             {"object_to_world": world, "object_to_clip": np.eye(4), "eye_pos_world": [0.0, 0.0, -5.0]})
    np.testing.assert_allclose(out["POSITION0"], pos_object)
    # light_world = light_pos_world (its default, 0 10 10) - pos_world
    np.testing.assert_allclose(out["TEXCOORD1"], [0.0, 10.0, 10.0] - (pos_object @ world)[:, :3], rtol=1e-6)


def test_an_effect_specialized_by_set_keeps_compile_numpy():
    effect = fxtool.load(str(ORENNAYAR))
    rough = set_values(effect, {"roughness": 1.0}, Span("<test>", 1, 1))
    assert rough is not effect and isinstance(rough, UserEffect)
    n_world, l_world, v_world = directions()
    # roughness is a constant now: what the caller passes for it is not read
    out = rough.compile_numpy("ps_main")({"TEXCOORD0": n_world, "TEXCOORD1": l_world, "TEXCOORD2": v_world},
                                         {"roughness": 0.0})["COLOR0"]
    np.testing.assert_allclose(out, expected_color(n_world, l_world, v_world, 1.0), rtol=1e-4, atol=1e-5)


def test_emit_pass_gives_a_glsl_program_and_its_reflection(tmp_path):
    effect = fxtool.load(str(ORENNAYAR))
    program = emit_pass(effect, "oren_nayar_rewrite", "p0", target="330")
    assert program.vertex.startswith("#version 330\n") and program.fragment.startswith("#version 330\n")
    assert "void main()" in program.vertex and "void main()" in program.fragment
    reflection = program.reflection
    assert (reflection["technique"], reflection["pass"]) == ("oren_nayar_rewrite", "p0")
    assert [a["semantic"] for a in reflection["attributes"]] == ["POSITION0", "NORMAL0"]
    roughness = next(u for u in reflection["uniforms"] if u["name"] == "roughness")
    assert roughness["type"] == "float" and roughness["annotations"]["UIName"] == "Roughness"
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian glslang-tools): the program text is not validated")
    for stage, text in (("vert", program.vertex), ("frag", program.fragment)):
        path = tmp_path / f"shader.{stage}"
        path.write_text(text)
        r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr


def test_fx_error_carries_located_diagnostics():
    text = "float4 ps() : COLOR\n{\n    return undefined_name;\n}\n"
    with pytest.raises(fxtool.FxError) as caught:
        fxtool.loads(text, filename="bad.fx")
    (d,) = caught.value.diagnostics
    line = text.count("\n", 0, text.index("undefined_name")) + 1
    column = text.index("undefined_name") - text.rindex("\n", 0, text.index("undefined_name"))
    assert (d.code, d.severity, d.file, d.line, d.column) == ("E0200", "error", "bad.fx", line, column)
    assert "undefined_name" in d.message


def test_compile_pass_is_callable_and_draws_as_render_does():
    from fxtool.run.render import render
    effect = fxtool.load(str(ORENNAYAR))
    images = effect.compile_pass("oren_nayar_rewrite", "p0")("sphere", {"roughness": 1.0}, size=(32, 32))
    assert set(images) == {"COLOR0"} and images["COLOR0"].dtype == np.float32
    want = render(effect, "oren_nayar_rewrite", "p0", size=(32, 32), sets={"roughness": 1.0})
    np.testing.assert_array_equal(images["COLOR0"], want)
    assert (images["COLOR0"][..., 3] > 0).sum() > 200


def test_compile_numpy_takes_inputs_by_name_with_the_same_numbers():
    ps = fxtool.load(str(ORENNAYAR)).compile_numpy("ps_main")
    n_world, l_world, v_world = directions()
    by_name = ps({"input.normal_world": n_world, "light_world": l_world, "view_world": v_world}, {"roughness": 0.5})
    np.testing.assert_allclose(by_name["COLOR0"], expected_color(n_world, l_world, v_world, 0.5), rtol=1e-4,
                               atol=1e-5)


def test_the_testing_helpers_are_public():
    from fxtool.testing import assert_close, entry_names, pass_names
    effect = fxtool.load(str(ORENNAYAR))
    assert entry_names(effect) == ["vs_main", "ps_main"] and pass_names(effect) == ["oren_nayar_rewrite/p0"]
    assert_close({"COLOR0": np.float32([[1.0, np.nan]])}, {"COLOR0": [[1.0 + 1e-7, np.nan]]})
    with pytest.raises(AssertionError, match="COLOR0: 1 of 1 lanes differ"):
        assert_close({"COLOR0": np.float32([[1.0, np.inf]])}, {"COLOR0": [[1.0, -np.inf]]})
