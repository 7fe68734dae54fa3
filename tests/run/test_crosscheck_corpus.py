"""Cross-check on the DX9 SDK corpus: each pass the test can draw, drawn by the NumPy backend (float32) and by its
GLSL 330 in Mesa from the same inputs, gives the same pixels (gl_util.assert_same_pixels, one tolerance for all).

Inputs: fxtool.run.render's sphere mesh and camera at 32 x 32; matrices as render gives them (transforms by
semantic or convention name, identity otherwise); every float scalar or vector uniform (or array of them) without
an initializer a deterministic random value in [0, 1) (seeded by the file name); ints and bools keep their
defaults; every sampler a smooth texture (gl_util.smooth_textures) of the dimension the GLSL reflection gives it
(a generic `sampler` takes its lookups'). A pass is left out only for a reason computed in `outcome`: one of its
stages is fixed function, its pixel shader reads POSITION (test_crosscheck.py says why), its vertex shader reads
an input the sphere mesh does not have, some of its triangles reach behind the eye (the NumPy rasterizer does
not clip), or the NumPy side diagnoses what it cannot run (an FxError: the message is the reason). Any other
failure fails the test;
test_corpus_coverage prints the table of reasons.
"""
import zlib
from collections import Counter

import numpy as np
import pytest

import fxtool
from fxtool.diagnostics import FxError
from gl_util import SAMPLER_DIMS, assert_same_pixels, smooth_textures
from helpers import CORPUS, corpus_defines, corpus_effects

SIZE = (32, 32)
RTOL, ATOL = 1e-4, 1e-5  # float32 on both sides; Mesa's transcendentals are not correctly rounded
EFFECTS = [p.relative_to(CORPUS).as_posix() for p, _ in corpus_effects()]
COMPARED_AT_LEAST = 95  # measured: 98 of the 202 passes, 6 more draw (almost) nothing on both sides
# Passes whose inputs amplify float32 rounding; bound: absolute, about three times what was measured
LOOSER = {
    # the relief ray march compares sampled heights with the ray step by step: a last-bit difference moves
    # the hit to the next step on a few pixels (measured 6.8e-5)
    ("ParallaxOcclusionMapping/ParallaxOcclusionMapping.fx", "RenderSceneWithPOM"): 2e-4,
    # the texture coordinate is divided by 1 - z, z near 1 with the random LightShaftZ (measured 6.2e-4)
    ("Tutorials/PIXGameDebugging/PIXGameDebugging.fx", "LightShaft"): 2e-3,
    # the parallax offset is divided by the tangent-space view z, near 0 at the silhouette: there the lookup
    # moves by whole texture periods on a few pixels (measured 0.068 on 11 of 748 pixels)
    ("ParallaxOcclusionMapping/ParallaxOcclusionMapping.fx", "RenderSceneWithPM"): 0.2,
}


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
    behind = behind_the_eye(effect, technique.name, p.name, sets, textures)
    if behind:
        return ("skipped", "triangles reach behind the eye (clip w <= 0): the NumPy rasterizer drops them "
                "(it does not clip), GL clips them")
    b = render(effect, technique.name, p.name, size=SIZE, sets=sets, textures=textures, backend="gl")
    return ("compared", a, b, refl)


def behind_the_eye(effect, technique: str, pass_name: str, sets: dict, textures: dict) -> int:
    """Triangles of the sphere mesh with a vertex at clip w <= 0, from the NumPy vertex shader's positions."""
    from fxtool.back.numpy import compile_pass
    from fxtool.run.render import default_uniforms, sphere_mesh
    uniforms = {**default_uniforms(effect, "sphere", *SIZE), **sets}
    attrs, tris = sphere_mesh()
    vs, _ = compile_pass(effect, technique, pass_name)
    w = np.asarray(vs(attrs, uniforms, textures)["POSITION0"])[:, 3]
    return int((w[np.asarray(tris)].min(1) <= 1e-9).sum())


@pytest.fixture(scope="module")
def outcomes():
    from gl_util import egl_context
    egl_context()
    out = {}
    for rel in EFFECTS:
        effect = fxtool.load(CORPUS / rel, defines=corpus_defines(rel))
        for t in effect.techniques:
            for p in t.passes:
                out[(rel, t.name, p.name)] = outcome(effect, rel, t, p)
    return out


@pytest.mark.parametrize("rel", EFFECTS)
def test_numpy_and_mesa_draw_the_same_corpus_pixels(outcomes, rel):
    for (file, tech, pass_name), o in outcomes.items():
        if file != rel or o[0] != "compared":
            continue
        _, a, b, refl = o
        if almost_empty(a) and almost_empty(b):
            continue  # both draw (almost) nothing with these inputs: test_corpus_coverage lists it
        try:
            assert_same_pixels(a, b, refl, LOOSER.get((rel, tech)), rtol=RTOL, atol=ATOL)
        except AssertionError as e:
            raise AssertionError(f"{tech}.{pass_name}: {e}") from None


def almost_empty(image) -> bool:
    return int((np.abs(image).sum(-1) > 0).sum()) <= 100


def test_corpus_coverage(outcomes, capsys):
    compared = [k for k, o in outcomes.items()
                if o[0] == "compared" and not (almost_empty(o[1]) and almost_empty(o[2]))]
    empty = [k for k, o in outcomes.items() if o[0] == "compared" and k not in compared]
    reasons = Counter(o[1] for o in outcomes.values() if o[0] == "skipped")
    with capsys.disabled():
        print(f"\nNumPy vs Mesa on the SDK corpus: {len(compared)} of {len(outcomes)} passes compared, "
              f"{len(empty)} draw at most 100 pixels on both sides with the test's inputs:")
        for k in empty:
            print(f"    {k[0]} {k[1]}.{k[2]}")
        for reason, n in reasons.most_common():
            print(f"  {n:3d} skipped: {reason}")
    assert len(compared) >= COMPARED_AT_LEAST
