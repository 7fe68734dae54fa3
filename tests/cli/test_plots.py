"""The three pictures, opened and read back: stress --plot (where in the domain NaNs occur), bench --plot (the
spread over runs, labels inside the figure) and render --compare (NumPy, GL and their difference)."""
from __future__ import annotations

import io
import json
from contextlib import redirect_stderr, redirect_stdout

import numpy as np
import pytest

from helpers import SAMPLES

from fxtool.cli import main

PIL = pytest.importorskip("PIL.Image")
pytest.importorskip("matplotlib")

NAN_LEFT = """float gain = 1.0;
float4 ps_main(float2 uv : TEXCOORD0) : COLOR
{
    float s = sqrt(uv.x - 0.5);
    return float4(s * gain, uv.y, 0, 1);
}
technique t { pass p { PixelShader = compile ps_3_0 ps_main(); } }
"""


def run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main([str(a) for a in argv])
        except SystemExit as e:
            rc = e.code
    return rc, out.getvalue(), err.getvalue()


def rgb(path):
    return np.asarray(PIL.open(path).convert("RGB")).astype(int)


def near(img, color, tol=6):
    return (np.abs(img - np.array(color)) <= tol).all(axis=2)


def keep_what_it_draws(monkeypatch, module, name) -> dict:
    """A dict that fills with what `module.name` (a plot function) returns about what it drew, when the command
    calls it: the positions the tests check the PNG's pixels at."""
    shown = {}
    real = getattr(module, name)

    def keep(*a, **k):
        shown.update(real(*a, **k))
        return shown
    monkeypatch.setattr(module, name, keep)
    return shown


def test_stress_plot_maps_the_nans_to_where_the_input_is_below_the_root(tmp_path, monkeypatch):
    """sqrt(uv.x - 0.5): NaN exactly where uv.x < 0.5. The NaN panel's lanes of the `line 4: sqrt` colour lie
    left of x = 0.5 and the axes are uv.x and uv.y (gain, swept to its extremes, does not decide it)."""
    from fxtool.bench import plots
    shown = keep_what_it_draws(monkeypatch, plots, "stress_plot")
    fx, png = tmp_path / "nan.fx", tmp_path / "nan.png"
    fx.write_text(NAN_LEFT)
    rc, out, err = run("stress", fx, "--entry", "ps_main", "--budget", "300", "--plot", png)
    assert rc == 0 and png.is_file(), err
    img = rgb(png)
    assert img.shape[1::-1] == shown["size"]
    assert shown["axes"][0] == "TEXCOORD0.x" and set(shown["axes"]) == {"TEXCOORD0.x", "TEXCOORD0.y"}
    assert set(shown["panels"]) == {"nan"}  # no Inf, negative or hidden value occurs
    (birth, color), = shown["colors"].items()
    assert birth == "line 4: sqrt"
    p = shown["panels"]["nan"]
    x0, top, x1, bottom = (int(round(v)) for v in p["box"])
    lo, hi = p["xlim"]
    half = x0 + (0.5 - lo) / (hi - lo) * (x1 - x0)
    panel = near(img[top:bottom, x0:x1], color)
    cols = np.nonzero(panel)[1] + x0
    assert len(cols) > 500  # many NaN lanes drawn
    assert (cols > half + 6).sum() == 0  # none right of x = 0.5 (6 px: a marker's radius)
    assert (cols < half - 6).sum() > 0.9 * len(cols)
    grey = near(img[top:bottom, x0:x1], (217, 217, 217), 4)  # the other lanes, right of it
    assert (np.nonzero(grey)[1] + x0 > half).mean() > 0.9


def test_important_features_finds_the_deciding_input():
    from fxtool.bench.plots import important_features
    rng = np.random.default_rng(0)
    a, b, c = rng.uniform(size=(3, 4000))
    bad = (b > 0.7) & (c < 0.5)
    assert important_features({"a": a, "b": b, "c": c, "k": np.ones(4000)}, bad) == ["b", "c"]


def test_bench_plot_shows_the_spread_and_keeps_labels_inside(tmp_path, monkeypatch):
    from fxtool.bench import report
    shown = keep_what_it_draws(monkeypatch, report, "plot")
    png, rep = tmp_path / "b.png", tmp_path / "b.json"
    rc, out, err = run("bench", SAMPLES / "brdf" / "bench.toml", "--samples", "500", "--runs", "5",
                       "--plot", png, "--report", rep)
    assert rc == 0, err
    img = rgb(png)
    assert img.shape[1::-1] == shown["size"]
    # nothing touches the border: no label or legend is clipped by the figure
    border = np.concatenate([img[:3].reshape(-1, 3), img[-3:].reshape(-1, 3), img[:, :3].reshape(-1, 3),
                             img[:, -3:].reshape(-1, 3)])
    assert (border >= 250).all()
    result = json.loads(rep.read_text())
    for r in result["results"]:
        pts = shown["points"][f"{r['entry']}/numpy"]
        (cx, cy), (fx, _), (sx, _) = pts["center"], pts["fastest"], pts["slowest"]
        per = sorted(t / r["lanes_timed"] for t in r["times_s"])
        # the bar spans the fastest to the slowest run (the axis scale decides how many pixels a ratio takes, so
        # only the order is asserted: a spread, however small, is a bar of some length)
        assert fx <= cx <= sx and (sx > fx) == (per[-1] > per[0])
        # the bar is drawn: the backend's blue (tab:blue, thin, or lighter where the middle half is thick)
        # along the row from fastest to slowest
        band = img[int(round(cy)) - 1:int(round(cy)) + 2, int(fx) + 1:int(sx)]
        row = (band[..., 2] - band[..., 0] > 50).any(axis=0)
        assert row.mean() > 0.9, r["entry"]


def test_compare_image_content_exactly():
    from fxtool.bench.plots import compare_image, heat
    a = np.zeros((40, 50, 4), np.float32)
    a[..., 3] = 1
    a[5:15, 10:30, :3] = 0.25
    b = a.copy()
    b[20:30, 5:15, 0] = 0.75  # differs by 0.75 there, and only there
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        path = d + "/c.png"
        shown = compare_image(a, b, path)
        img = rgb(path)
    top, (l0, l1, l2) = shown["top"], shown["lefts"]
    assert img.shape[1::-1] == shown["size"] and shown["largest"] == pytest.approx(0.75)
    np.testing.assert_array_equal(img[top:top + 40, l0:l0 + 50], (a[..., :3] * 255 + 0.5).astype(int))
    np.testing.assert_array_equal(img[top:top + 40, l1:l1 + 50], (b[..., :3] * 255 + 0.5).astype(int))
    diff = img[top:top + 40, l2:l2 + 50]
    assert (diff[20:30, 5:15] == 255).all()  # the largest difference: the top of the scale, white
    mask = np.ones((40, 50), bool)
    mask[20:30, 5:15] = False
    assert (diff[mask] == 0).all()  # equal pixels: black
    assert tuple(heat(1.0)) == (255, 255, 255) and tuple(heat(0.0)) == (0, 0, 0)


def test_render_compare_draws_numpy_against_gl(tmp_path, gl_ctx):
    fx = SAMPLES / "blinn_phong.fx"
    a, b, png = tmp_path / "a.npy", tmp_path / "b.npy", tmp_path / "c.png"
    assert run("render", fx, "--size", "64x48", "-o", a)[0] == 0
    assert run("render", fx, "--size", "64x48", "--backend", "gl", "-o", b)[0] == 0
    rc, out, err = run("render", fx, "--size", "64x48", "--compare", png)
    assert rc == 0 and "largest difference NumPy - GL" in out, err
    img = rgb(png)
    na, gl = np.load(a), np.load(b)
    from fxtool.bench.plots import compare_image
    expected = tmp_path / "expected.png"
    shown = compare_image(na, gl, str(expected))
    np.testing.assert_array_equal(img, rgb(expected))  # what the CLI wrote is the two renders and their difference
    top, (l0, l1, _) = shown["top"], shown["lefts"]
    lit = na[..., 3] > 0
    assert lit.mean() > 0.2  # the sphere covers the middle
    # NumPy and GL agree to a few levels of 255 where the sphere is, and the background is the same grey
    assert np.abs(img[top:top + 48, l0:l0 + 64] - img[top:top + 48, l1:l1 + 64]).max() <= 3
    assert float(out.split("GL: ")[1].split()[0]) == pytest.approx(shown["largest"], rel=1e-2)
