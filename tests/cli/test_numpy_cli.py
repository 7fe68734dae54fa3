"""`fxtool numpy` and `fxtool render`: printed modules run on their own; rendered pixels match hand-derived values."""
import os
import subprocess
import sys

import numpy as np

from helpers import REPO

ENV = dict(os.environ, PYTHONPATH=str(REPO / "src"))


def fxtool(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "fxtool", *args], capture_output=True, text=True, env=ENV,
                          cwd=cwd or REPO, timeout=300)


def test_numpy_command_prints_a_self_contained_module(tmp_path):
    r = fxtool("numpy", "samples/seed/part3_diffuse.fx", "--entry", "ps_main")
    assert r.returncode == 0, r.stderr
    src = r.stdout
    imports = [ln for ln in src.splitlines() if ln.startswith(("import ", "from "))]
    assert imports == ["import numpy as np", "from fxtool.back.numpy import runtime as _rt"]
    ns = {}
    exec(compile(src, "printed.py", "exec"), ns)  # the printed text, as a user would save and import it
    n = np.array([[0.0, 0.0, 2.0], [0.0, 1.0, 0.0]])
    light = np.array([[0.0, 0.6, 0.8], [0.0, -1.0, 0.0]])
    out = ns["shader"]({"TEXCOORD0": n, "TEXCOORD1": light}, {"light_color": [1.0, 0.5, 0.25]})
    # result = light_color * saturate(dot(normalize(n), normalize(l))), alpha 1
    np.testing.assert_allclose(out["COLOR0"], [[0.8, 0.4, 0.2, 1.0], [0.0, 0.0, 0.0, 1.0]], rtol=1e-6)


def test_numpy_command_args_dtype_and_nan_checks():
    r = fxtool("numpy", "samples/point_lights.fx", "--entry", "vs_main", "--args", "2", "true", "--dtype", "float64",
               "--nan-checks")
    assert r.returncode == 0, r.stderr
    assert "_dt = np.float64" in r.stdout and "NAN_CHECKS = True" in r.stdout
    assert "light_count = _rt.convert_uniform(2," in r.stdout


def test_numpy_command_errors_are_diagnostics():
    r = fxtool("numpy", "samples/oren_nayar.fx", "--entry", "missing")
    assert r.returncode == 2 and "error[E0502]" in r.stderr and "Traceback" not in r.stderr
    r = fxtool("numpy", "samples/oren_nayar.fx", "--entry", "vs_main", "--args", "__import__('os')")
    assert r.returncode == 2 and "invalid --args value" in r.stderr and "Traceback" not in r.stderr


QUAD_FX = r"""
struct v2p { float4 pos : POSITION; float2 uv : TEXCOORD0; };
v2p vs_main(float4 pos : POSITION, float2 uv : TEXCOORD0) { v2p o; o.pos = pos; o.uv = uv; return o; }
float4 ps_uv(float2 uv : TEXCOORD0, float2 pixel : VPOS) : COLOR { return float4(uv, pixel.x / 100, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_uv(); } }
"""


def test_render_quad_interpolates_uv_and_vpos(tmp_path):
    fx = tmp_path / "quad.fx"
    fx.write_text(QUAD_FX)
    out = tmp_path / "q.npy"
    r = fxtool("render", str(fx), "--mesh", "quad", "--size", "8x4", "-o", str(out))
    assert r.returncode == 0, r.stderr
    img = np.load(out)
    assert img.shape == (4, 8, 4)
    # pixel (row j, column i) samples the centre ((i + 0.5) / 8, (j + 0.5) / 4); VPOS is the integer position
    i, j = np.meshgrid(np.arange(8), np.arange(4))
    np.testing.assert_allclose(img[..., 0], (i + 0.5) / 8, atol=1e-6)
    np.testing.assert_allclose(img[..., 1], (j + 0.5) / 4, atol=1e-6)
    np.testing.assert_allclose(img[..., 2], i / 100, atol=1e-6)


def test_render_sphere_centre_pixel_is_the_oren_nayar_value(tmp_path):
    out = tmp_path / "on.npy"
    r = fxtool("render", "samples/oren_nayar.fx", "--size", "65x65", "--set", "roughness=0.5", "-o", str(out))
    assert r.returncode == 0, r.stderr
    img = np.load(out)
    assert img[0, 0].tolist() == [0, 0, 0, 0]  # background
    # the centre pixel sees the sphere point (0, 0, 1): normal (0, 0, 1), eye at the default (0, 0, 3),
    # light at the sample's default (0, 10, 10): hand-evaluated rewrite formula
    n = np.array([0.0, 0.0, 1.0])
    p = np.array([0.0, 0.0, 1.0])
    light = np.array([0.0, 10.0, 10.0]) - p
    light /= np.linalg.norm(light)
    view = np.array([0.0, 0.0, 3.0]) - p
    view /= np.linalg.norm(view)
    ci, cr = n @ light, n @ view
    a, b = 1 - 0.125 / 0.58, 0.1125 / 0.34
    lp = light - ci * n
    lp /= np.linalg.norm(lp)
    vp = view - cr * n
    assert np.allclose(vp, 0)  # head-on view: normalize(0) gives NaN, saturate(NaN) = 0
    cos_phi = 0.0
    diffuse = ci * (a + b * cos_phi * np.sqrt((1 - ci ** 2) * (1 - cr ** 2)) / max(ci, cr))
    np.testing.assert_allclose(img[32, 32, :3], 0.8 * diffuse, rtol=1e-4)
    assert img[32, 32, 3] == 1


def test_render_png_and_bad_arguments(tmp_path):
    from PIL import Image
    out = tmp_path / "w.png"
    r = fxtool("render", "samples/seed/part2_white.fx", "--size", "32x32", "-o", str(out))
    assert r.returncode == 0, r.stderr
    px = np.asarray(Image.open(out))
    assert px.shape == (32, 32, 4) and px[16, 16].tolist() == [255, 255, 255, 255] and px[0, 0, 3] == 0
    for args in (["--size", "axb"], ["--set", "nosuch=1"], ["--technique", "nope"]):
        r = fxtool("render", "samples/seed/part2_white.fx", *args, "-o", str(out))
        assert r.returncode == 2 and "error[" in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)
    r = fxtool("render", "samples/seed/part2_white.fx", "-o", str(tmp_path / "x.txt"))
    assert r.returncode == 2


def test_render_every_sample_pass_without_traceback(tmp_path):
    import fxtool as fx
    from fxtool.run.render import render
    from helpers import all_samples
    drawn = 0
    for path in all_samples():
        e = fx.load(path)
        for t in e.techniques:
            for p in t.passes:
                img = render(e, t.name, p.name, size=(24, 24))
                assert img.shape == (24, 24, 4)
                drawn += int((np.abs(img).sum(-1) > 0).any())
    assert drawn >= 40


def test_float64_mode_agrees_with_float32_on_every_sample_pass():
    import fxtool as fx
    from fxtool.run.render import render
    from fxtool.proc.reach import reach
    from helpers import all_samples
    for path in all_samples():
        e = fx.load(path)
        for t in e.techniques:
            for p in t.passes:
                a = render(e, t.name, p.name, size=(32, 32))
                b = render(e, t.name, p.name, size=(32, 32), dtype="float64")
                cov = (np.abs(a).sum(-1) > 0) & (np.abs(b).sum(-1) > 0)
                x, y = a[cov], b[cov]
                # sqrt(b * b - c) cancels at the impostors' silhouettes (about a thousandfold amplification)
                atol = 1e-3 if path.name == "sphere_impostor.fx" else 1e-4
                ok = np.isclose(x, y, rtol=1e-4, atol=atol, equal_nan=True).all(-1)
                fns = [s.function for s in (p.vertex_shader, p.pixel_shader) if s is not None]
                where = f"{path.name}:{t.name}:{p.name}"
                if reach(e, fns).samplers:
                    # a texel or cube-face boundary may flip on a last-bit difference of the coordinate (on
                    # the sphere's screen diagonals env_map reflects to |x| = |y| exactly: a cube-face tie)
                    assert ok.mean() >= 0.98, where
                else:
                    assert ok.all(), where
