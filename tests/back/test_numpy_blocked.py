"""Blocked execution equals one block: every pass entry of every sample, run in blocks of 64 lanes and as one
block of all lanes, plain and checked (quads for pixel shaders), gives bit-identical outputs, NaN positions,
`discarded` and `nan_line` included."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.numpy import compile_entry
from fxtool.diagnostics import FxError
from fxtool.run.batch import pass_entries, random_batch

from helpers import REPO, all_samples

LANES = 260  # 4 blocks of 64 and a partial one of 4: a multiple of 4 for quads
SMALL = 64


def _poison(inputs):
    """Zero and huge lanes, so that normalize(0), overflow and NaN reach the outputs of some entries."""
    out = {}
    for k, v in inputs.items():
        a = np.array(v, copy=True)
        if a.dtype.kind == "f":
            a[[3, 70, 131]] = 0
            a[[64, 200]] = 3e38
        out[k] = a
    return out


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    return bool(np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"))


@pytest.mark.parametrize("path", all_samples(), ids=[p.relative_to(REPO).as_posix() for p in all_samples()])
def test_blocks_of_64_equal_one_block(path):
    effect = fxtool.load(str(path))
    compared = 0
    for binding, stage in pass_entries(effect):
        fn = binding.function
        batch = random_batch(effect, fn, stage, LANES, binding)
        inputs = _poison(batch.inputs)
        for nan_checks in (False, True):
            try:
                shader = compile_entry(effect, fn, stage=stage, binding=binding, nan_checks=nan_checks)
            except FxError:
                break  # not supported by the NumPy backend (a documented diagnostic)
            quads = nan_checks and stage == "pixel"
            run = dict(uniforms=batch.uniforms, textures=batch.textures, n=LANES, quads=quads)
            try:
                whole = shader(inputs, block=LANES, **run)
            except FxError:
                continue  # e.g. a loop over the iteration limit: blocked runs are checked by other tests
            blocked = shader(inputs, block=SMALL, **run)
            assert blocked.keys() == whole.keys(), fn.name
            for k in whole:
                assert _same(blocked[k], whole[k]), f"{fn.name} ({stage}, nan_checks={nan_checks}): {k} differs"
            compared += 1
    if not compared:
        pytest.skip("no entry compiles to NumPy")


def test_blocks_keep_quads_whole_and_round_to_4():
    """ddx/ddy inside 2x2 quads with blocks of 6 (rounded to 4) lanes equal one call; the count rounds down."""
    src = ("float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return float4(ddx(uv * uv), ddy(uv.x * uv.y), 1); }\n"
           "technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }\n")
    ps = compile_entry(fxtool.loads(src, filename="quads.fx"), "ps_main")
    uv = np.random.default_rng(1).random((40, 2)).astype(np.float32)
    whole = ps({"TEXCOORD0": uv}, quads=True, block=40)["COLOR0"]
    assert np.abs(whole[:, :3]).max() > 0  # the derivatives are not trivially zero
    assert np.array_equal(ps({"TEXCOORD0": uv}, quads=True, block=6)["COLOR0"], whole)
    q = uv.reshape(10, 4, 2)
    assert np.allclose(whole[1::4, 0], q[:, 1, 0] ** 2 - q[:, 0, 0] ** 2)  # ddx from the quad's top row


@pytest.mark.parametrize("path", all_samples(), ids=[p.relative_to(REPO).as_posix() for p in all_samples()])
def test_batches_as_small_as_a_vector_equal_the_same_lanes_of_a_large_one(path):
    """Inside a block a float3 is (3, lanes) and a uniform float3 (3, 1): a value that lost its lane axis would
    still broadcast when the batch has 1, 3 or 4 lanes, silently mixing components and lanes. Those batches
    give exactly the first lanes of a 260-lane batch."""
    effect = fxtool.load(str(path))
    compared = 0
    for binding, stage in pass_entries(effect):
        fn = binding.function
        batch = random_batch(effect, fn, stage, LANES, binding)
        try:
            shader = compile_entry(effect, fn, stage=stage, binding=binding)
            whole = shader(batch.inputs, batch.uniforms, batch.textures, n=LANES)
        except FxError:
            continue
        for n in (1, 3, 4):
            part = shader({k: np.asarray(v)[:n] for k, v in batch.inputs.items()}, batch.uniforms,
                          batch.textures, n=n)
            assert part.keys() == whole.keys(), fn.name
            for k in whole:
                assert _same(part[k], whole[k][:n]), f"{fn.name} ({stage}), {n} lanes: {k} differs"
        compared += 1
    if not compared:
        pytest.skip("no entry compiles to NumPy")


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.int32])
def test_select_picks_the_same_bits_as_where(dtype):
    """arith.select blends bits for many lanes; it must return exactly np.where's values and dtype, NaN payloads,
    signed zeros and infinities included, for every broadcast the generated code makes."""
    from fxtool.back.numpy import arith as rt
    rng = np.random.default_rng(7)
    n = 3 * rt._MANY
    special = np.array([np.nan, -0.0, 0.0, np.inf, -np.inf, 1e-45, -1.5], np.float64)
    def values(shape):
        if np.dtype(dtype).kind == "i":
            return rng.integers(-2**31, 2**31 - 1, size=shape, dtype=np.int64).astype(dtype)
        v = rng.normal(size=shape).astype(dtype)
        flat = v.reshape(-1)
        k = min(len(special), (flat.size + 4) // 5)
        flat[:k * 5:5] = special[:k].astype(dtype)
        return v
    lane_mask = rng.random(n) < 0.5
    cases = [
        (lane_mask, values(n), values(n)),                   # scalar per lane
        (lane_mask, values((3, n)), values((3, n))),         # vector under a per-lane mask
        (rng.random((3, n)) < 0.5, values((3, n)), values((3, n))),  # component-wise ?:
        (lane_mask, values((3, n)), values((3, 1))),         # against a uniform
        (lane_mask, values(n), dtype(2)),                    # against a constant
        (lane_mask, 0.0 if np.dtype(dtype).kind == "f" else 0, values(n)),  # a Python literal
        (lane_mask, values((1,)), values((3, n))),
    ]
    for mask, a, b in cases:
        want = np.where(mask, a, b)
        got = rt.select(mask, a, b)
        assert got.dtype == want.dtype and got.shape == want.shape
        assert got.tobytes() == want.tobytes()
