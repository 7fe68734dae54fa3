"""Both backends against the model's tables: every intrinsic is handled by both, every runtime helper named exists."""
import re
import shutil
import subprocess

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.back.glsl import intrinsics as glsl_intrinsics
from fxtool.back.glsl.program import GlslStageWriter
from fxtool.back.numpy import compile_entry, runtime
from fxtool.back.numpy import intrinsics as numpy_intrinsics
from fxtool.back.numpy.program import NumpyFunctionWriter
from fxtool.diagnostics import FxError
from fxtool.ir import intrinsics as model
from fxtool.ir.types import FLOAT, FLOAT3, FLOAT4, matrix

from helpers import SRC

GLSLANG = shutil.which("glslangValidator")
# Intrinsics with no defined result that both backends reject with a diagnostic (they never emit code for them).
REJECTED = {"noise"}


def glsl_handles(name):
    return (name in glsl_intrinsics.RENAMED or name in glsl_intrinsics.DERIVATIVES
            or name in glsl_intrinsics.INT_CAPABLE or name in model.TEXTURE_FUNCS
            or hasattr(GlslStageWriter, "intrinsic_" + name))


def numpy_handles(name):
    return (name in numpy_intrinsics.RENAMED or name in numpy_intrinsics.DERIVATIVES
            or name in model.TEXTURE_FUNCS or hasattr(NumpyFunctionWriter, "intrinsic_" + name))


@pytest.mark.parametrize("handles", [glsl_handles, numpy_handles], ids=["glsl", "numpy"])
def test_every_intrinsic_of_the_model_has_a_spelling_or_a_method(handles):
    assert sorted(n for n in model.NAMES if not handles(n)) == []


def test_backend_tables_name_only_intrinsics_of_the_model():
    for table in (glsl_intrinsics.RENAMED, glsl_intrinsics.DERIVATIVES, glsl_intrinsics.INT_CAPABLE,
                  numpy_intrinsics.RENAMED, numpy_intrinsics.DERIVATIVES):
        assert set(table) <= model.NAMES
    for cls in (GlslStageWriter, NumpyFunctionWriter):
        methods = {m[len("intrinsic_"):] for m in dir(cls) if m.startswith("intrinsic_")}
        assert methods <= model.NAMES, cls


def test_every_runtime_helper_the_numpy_generator_names_exists():
    texts = [f.read_text() for f in (SRC / "fxtool/back/numpy").glob("*.py") if f.name != "runtime.py"]
    named = {m for t in texts for m in re.findall(r"_rt\.(\w+)", t)}
    assert len(named) > 50  # the scan sees the generator's spellings
    assert sorted(n for n in named if not callable(getattr(runtime, n, None)) and n != "MAX_LOOP_ITERATIONS") == []
    assert isinstance(runtime.MAX_LOOP_ITERATIONS, int)


# --------------------------------------------------------------------------- every intrinsic, generated and run
_SAMPLER = {"1D": "s1", "2D": "s2", "3D": "s3", "CUBE": "sc"}
_CANDIDATES = [[FLOAT4], [FLOAT4] * 2, [FLOAT4] * 3, [FLOAT3] * 2, [FLOAT3] * 3, [FLOAT] * 3,
               [matrix("float", 4, 4)], [FLOAT4, matrix("float", 4, 4)]]


def _call(name, k):
    """HLSL statements calling intrinsic `name` once, writing into `acc` (a float4)."""
    if name in model.TEXTURE_FUNCS:
        dim, n, grads = model.TEXTURE_FUNCS[name]
        args = [_SAMPLER[dim], f"uv4.{'xyzw'[:n]}" if n > 1 else "uv4.x"]
        args += [f"uv4.{'xyzw'[:g]}" if g > 1 else "uv4.x" for g in grads]
        return [f"acc += {name}({', '.join(args)});"]
    for types in _CANDIDATES:
        try:
            _, result, outs = model.resolve(name, list(types))
        except LookupError:
            continue
        args, lines = [], []
        for i, t in enumerate(types):
            if i in outs:
                lines.append(f"{t} o{k}_{i};")
                args.append(f"o{k}_{i}")
            else:
                args.append({"float4": "x", "float3": "x.xyz", "float": "x.w"}.get(str(t), "m"))
        call = f"{name}({', '.join(args)})"
        if str(result) == "void":
            return lines + [f"{call};"]
        return lines + [f"{result} r{k} = {call};", f"acc += (float4)(float)r{k}[0]{'[0]' if result.is_matrix else ''};"
                        if not result.is_scalar else f"acc += (float)r{k};"]
    raise AssertionError(f"no argument list found for {name}")


@pytest.fixture(scope="module")
def every_intrinsic():
    names = sorted(model.NAMES - REJECTED)
    body = [line for k, n in enumerate(names) for line in _call(n, k)]
    text = ("sampler1D s1; sampler2D s2; sampler3D s3; samplerCUBE sc; float4x4 m;\n"
            "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
            "float4 ps_main(float4 x : TEXCOORD0, float4 uv4 : TEXCOORD1) : COLOR {\n   float4 acc = 0;\n   "
            + "\n   ".join(body) + "\n   return acc;\n}\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            "PixelShader = compile ps_3_0 ps_main(); } }\n")
    return names, fxtool.loads(text, filename="intrinsics.fx")


def test_every_intrinsic_is_exercised(every_intrinsic):
    names, effect = every_intrinsic
    called = {n.name for f in effect.functions if f.body for n in fxtool.ir.nodes.walk(f.body)
              if isinstance(n, fxtool.ir.nodes.IntrinsicCall)}
    assert called == set(names)


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator not installed (Debian glslang-tools)")
def test_every_intrinsic_becomes_valid_glsl(every_intrinsic, tmp_path):
    _, effect = every_intrinsic
    program = emit_pass(effect, "t", "p", target="330")
    path = tmp_path / "shader.frag"
    path.write_text(program.fragment)
    r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_every_intrinsic_runs_in_numpy(every_intrinsic):
    _, effect = every_intrinsic
    ps = compile_entry(effect, "ps_main")
    rng = np.random.default_rng(1)
    n = 8
    tex = {k: np.full((4, 4, 4), 0.25, np.float32) for k in ("s1", "s2")}
    tex["s1"] = np.full((1, 4, 4), 0.25, np.float32)
    tex["s3"] = np.full((2, 4, 4, 4), 0.25, np.float32)
    tex["sc"] = np.full((6, 4, 4, 4), 0.25, np.float32)
    out = ps({"TEXCOORD0": rng.uniform(0.1, 0.9, (n, 4)), "TEXCOORD1": rng.uniform(0.1, 0.9, (n, 4))},
             {"m": np.eye(4)}, tex, quads=True)
    assert out["COLOR0"].shape == (n, 4)


@pytest.mark.parametrize("target", ["glsl", "numpy"])
def test_noise_is_rejected_with_a_diagnostic(target):
    effect = fxtool.loads("float4 vs_main(float4 p : POSITION) : POSITION { return noise(p.xyz); }\n"
                          "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); } }")
    with pytest.raises(FxError) as err:
        emit_pass(effect, "t", "p") if target == "glsl" else compile_entry(effect, "vs_main")
    assert "noise" in err.value.diagnostics[0].message
