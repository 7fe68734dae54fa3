"""Cross-check on the three corpora (the DX9 SDK's, NVIDIA's shader library, MonoGame's effects): each pass the
test can draw, drawn by the NumPy backend (float32) and by its GLSL 330 in Mesa from the same inputs, gives the same
pixels (gl_util.assert_same_pixels, one tolerance for all).

Inputs: fxtool.run.render's sphere mesh and camera at 32 x 32; matrices as render gives them (transforms by
semantic or convention name, identity otherwise); every float scalar or vector uniform (or array of them) without
an initializer a deterministic random value in [0, 1) (seeded by the file's path below its corpus); ints and bools
keep their defaults; every sampler a smooth texture (gl_util.smooth_textures) of the dimension the GLSL reflection
gives it (a generic `sampler` takes its lookups'). The NumPy rasterizer takes fine derivatives (each row and column
of a 2x2 quad its own ddx/ddy), as Mesa's llvmpipe does: D3D9 leaves coarse or fine to the hardware. A pass is left
out only for a reason computed in `outcome`: one of its stages is fixed function, its pixel shader reads POSITION
(test_crosscheck.py says why), its vertex shader reads an input the sphere mesh does not have, or the NumPy side
diagnoses what it cannot run (an FxError: the message is the reason); or for the reason DIFFERENT names, pass by
pass. Triangles that reach behind the eye (shadow volumes extruded to infinity) are drawn by both: the NumPy
rasterizer draws the part in front, as GL's clipping does. Any other failure fails
the test; test_corpus_coverage prints the table of reasons.

Neither side models what a pass's states ask of the output merger (blending, stencil, alpha test, colour write
masks): both draw the pixel shader's colour with the depth test D3D9 defaults to (LessEqual), blending and stencil
off, so a pass is compared on what its shaders compute.
"""
import zlib
from collections import Counter

import numpy as np
import pytest

import fxtool
from fxtool.diagnostics import FxError
from gl_util import SAMPLER_DIMS, assert_same_pixels, smooth_textures
from helpers import CORPUS_ROOTS, all_corpus_effects, corpus_label, corpus_path

SIZE = (32, 32)
RTOL, ATOL = 1e-4, 1e-5  # float32 on both sides; Mesa's transcendentals are not correctly rounded
EFFECTS = [corpus_label(p) for p, _ in all_corpus_effects()]
# measured: 452 of the 591 passes of the three corpora's effects, 10 more draw (almost) nothing on both sides,
# 1 is DIFFERENT; 132 s of CPU time (one process), so about 2.2 minutes on an idle machine: nothing is sampled
COMPARED_AT_LEAST = 450
# Passes whose inputs amplify float32 rounding; bound: absolute, about three times what was measured
LOOSER = {
    # the relief ray march compares sampled heights with the ray step by step: a last-bit difference moves
    # the hit to the next step on a few pixels (measured 6.8e-5)
    ("dxsdk9/ParallaxOcclusionMapping/ParallaxOcclusionMapping.fx", "RenderSceneWithPOM"): 2e-4,
    # the texture coordinate is divided by 1 - z, z near 1 with the random LightShaftZ (measured 6.2e-4)
    ("dxsdk9/Tutorials/PIXGameDebugging/PIXGameDebugging.fx", "LightShaft"): 2e-3,
    # the parallax offset is divided by the tangent-space view z, near 0 at the silhouette: there the lookup
    # moves by whole texture periods on a few pixels (measured 0.068 on 11 of 748 pixels)
    ("dxsdk9/ParallaxOcclusionMapping/ParallaxOcclusionMapping.fx", "RenderSceneWithPM"): 0.2,
}
# Passes both sides draw that are not compared, and why (each still drawn by both: test_different_passes_draw)
DIFFERENT = {
    # the vertex shader lays the sphere's front and back halves on one plane (z = 0 in object space): each
    # pixel is covered by two triangles at the same depth, and which one the depth test keeps is decided by the
    # last bit of each side's depth, so a pixel shows one half's texture coordinate on one side, the other's on
    # the other (measured: 144 of 440 values, up to 2e-3)
    ("nvidia/ribbonDistort.fx", "Main", "p0"): "z-fighting: two coplanar triangles cover each pixel",
}

# Output-merger states a pass can turn on that neither side draws with (test_corpus_coverage names each pass)
UNMODELLED = {"alphablendenable": "blending", "separatealphablendenable": "blending", "stencilenable": "stencil",
              "twosidedstencilmode": "stencil", "alphatestenable": "alpha test"}


def unmodelled_states(p) -> list:
    """What of the pass's output-merger states the comparison leaves out: UNMODELLED turned on, a colour write
    mask other than all four channels."""
    found = {UNMODELLED[s.key] for s in p.states if s.key in UNMODELLED and s.value is True}
    found |= {"colour write mask" for s in p.states if s.key.startswith("colorwriteenable") and s.value != 15}
    return sorted(found)


def random_uniforms(effect, rel: str) -> dict:
    """[0, 1) for every float scalar/vector uniform (or array of them) without an initializer."""
    from fxtool.ir.types import ArrayType, NumericType
    rng = np.random.default_rng(zlib.crc32(rel.encode()))
    out = {}
    for g in effect.uniforms:
        n = g.type.size if isinstance(g.type, ArrayType) else None
        base = g.type.elem if n else g.type
        if g.init is None and isinstance(base, NumericType) and base.is_float and not base.is_matrix:
            out[g.name] = rng.uniform(0, 1, ((n,) if n else ()) + ((base.cols,) if base.cols else ()))
    return out


def outcome(effect, rel: str, technique, p) -> tuple:
    """("compared", numpy image, mesa image, reflection) or ("skipped", reason)."""
    from fxtool.back.glsl import emit_pass
    from fxtool.run.render import render
    if p.vertex_shader is None or p.pixel_shader is None:
        return ("skipped", "a fixed-function stage (no vertex or no pixel shader): nothing for NumPy to run")
    if any(prm.semantic is not None and prm.semantic.name == "POSITION" for prm in p.pixel_shader.function.params):
        return ("skipped", "the pixel shader reads POSITION (gl_FragCoord on GL, the pixel centre in NumPy)")
    refl = emit_pass(effect, technique.name, p.name, "330").reflection  # every such pass links (test_corpus)
    dims = {s["name"]: SAMPLER_DIMS[s["type"]] for s in refl["samplers"]}
    textures = smooth_textures(effect, dims)
    sets = random_uniforms(effect, rel)
    try:
        a = render(effect, technique.name, p.name, size=SIZE, sets=sets, textures=textures,
                   vpos_origin="lower-left", derivatives="fine")
    except FxError as e:
        d = e.diagnostics[0]
        return ("skipped", f"NumPy: {d.code} {d.message}")
    except ValueError as e:  # the renderer's mesh lacks a vertex input (fxtool render makes it E0511)
        if not str(e).startswith("missing shader input"):
            raise
        return ("skipped", f"the vertex shader reads {str(e).split()[3]}, which render's sphere mesh does not have")
    b = render(effect, technique.name, p.name, size=SIZE, sets=sets, textures=textures, backend="gl")
    return ("compared", a, b, refl, unmodelled_states(p))


@pytest.fixture(scope="module")
def outcomes():
    from gl_util import egl_context
    from helpers import corpus_defines
    egl_context()
    out = {}
    for label in EFFECTS:
        path = corpus_path(label)
        effect = fxtool.load(path, defines=corpus_defines(path))
        below = path.relative_to(CORPUS_ROOTS[label.split("/", 1)[0]]).as_posix()  # the random values' seed
        for t in effect.techniques:
            for p in t.passes:
                out[(label, t.name, p.name)] = outcome(effect, below, t, p)
    return out


@pytest.mark.parametrize("rel", EFFECTS)
def test_numpy_and_mesa_draw_the_same_corpus_pixels(outcomes, rel):
    for (file, tech, pass_name), o in outcomes.items():
        if file != rel or o[0] != "compared":
            continue
        _, a, b, refl, _ = o
        if almost_empty(a) and almost_empty(b) or (file, tech, pass_name) in DIFFERENT:
            continue  # both draw (almost) nothing with these inputs, or DIFFERENT says why not: test_corpus_coverage
        try:
            assert_same_pixels(a, b, refl, LOOSER.get((rel, tech)), rtol=RTOL, atol=ATOL)
        except AssertionError as e:
            raise AssertionError(f"{tech}.{pass_name}: {e}") from None


def almost_empty(image) -> bool:
    return int((np.abs(image).sum(-1) > 0).sum()) <= 100


def test_different_passes_draw(outcomes):
    """Each pass DIFFERENT names exists, both sides draw it, and it still differs (else it belongs compared)."""
    for (file, tech, pass_name), why in DIFFERENT.items():
        o = outcomes[(file, tech, pass_name)]
        assert o[0] == "compared" and not almost_empty(o[1]) and not almost_empty(o[2]), (file, tech, pass_name)
        with pytest.raises(AssertionError):
            assert_same_pixels(o[1], o[2], o[3], rtol=RTOL, atol=ATOL)


def test_corpus_coverage(outcomes, capsys):
    drawn = [k for k, o in outcomes.items()
             if o[0] == "compared" and not (almost_empty(o[1]) and almost_empty(o[2]))]
    compared = [k for k in drawn if k not in DIFFERENT]
    empty = [k for k, o in outcomes.items() if o[0] == "compared" and k not in drawn]
    reasons = Counter(o[1] for o in outcomes.values() if o[0] == "skipped")
    with capsys.disabled():
        print(f"\nNumPy vs Mesa on the three corpora: {len(compared)} of {len(outcomes)} passes compared, "
              f"{len(empty)} draw at most 100 pixels on both sides with the test's inputs:")
        for k in empty:
            print(f"    {k[0]} {k[1]}.{k[2]}")
        for k in DIFFERENT:
            print(f"    {k[0]} {k[1]}.{k[2]} not compared: {DIFFERENT[k]}")
        print("  compared on what their shaders compute, without these output-merger states (neither side draws "
              "with them):")
        for k in compared:
            if outcomes[k][4]:
                print(f"    {k[0]} {k[1]}.{k[2]}: {', '.join(outcomes[k][4])}")
        for reason, n in reasons.most_common():
            print(f"  {n:3d} skipped: {reason}")
    assert len(compared) >= COMPARED_AT_LEAST
