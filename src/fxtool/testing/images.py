"""Image checks of the pytest plugin: renders against stored PNGs, and NumPy renders against Mesa's."""
from __future__ import annotations

import re

import pytest

DEFAULT_THRESHOLD = 2 / 255  # a channel may differ by two 8-bit steps (rounding of the stored PNG, and one more)


def _to_u8(image):
    import numpy as np
    a = np.asarray(image, np.float64)
    if a.ndim != 3 or a.shape[2] != 4:
        raise ValueError(f"an image is an (H, W, 4) array, not shape {a.shape}")
    return (np.clip(np.nan_to_num(a, nan=0.0), 0.0, 1.0) * 255 + 0.5).astype(np.uint8)


def _save_png(u8, path):
    from PIL import Image
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    Image.fromarray(u8, "RGBA").save(tmp, format="PNG")
    tmp.replace(path)  # never a half-written golden image


def _load_png(path):
    import numpy as np
    from PIL import Image
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"), np.uint8)


class ImageRegression:
    """The fx_image_regression fixture's callable."""

    def __init__(self, request, tmp_path):
        self.request = request
        self.tmp_path = tmp_path
        self.regen = request.config.getoption("--fxtool-regen")
        self.folder = request.path.parent / "fx_images"
        self.stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{request.path.stem}-{request.node.name}").strip("_")

    def path(self, name=None):
        return self.folder / (self.stem + (f"-{name}" if name else "") + ".png")

    def __call__(self, image, name=None, threshold=DEFAULT_THRESHOLD):
        __tracebackhide__ = True
        import numpy as np
        got = _to_u8(image)
        golden = self.path(name)
        if self.regen:
            _save_png(got, golden)
            return
        if not golden.is_file():
            _save_png(got, golden)
            pytest.fail(f"no stored image: wrote {golden}; review it and run again (--fxtool-regen rewrites it)",
                        pytrace=False)
        want = _load_png(golden)
        if want.shape != got.shape:
            pytest.fail(f"image is {got.shape[1]}x{got.shape[0]}, the stored {golden.name} is "
                        f"{want.shape[1]}x{want.shape[0]}", pytrace=False)
        diff = np.abs(got.astype(np.int16) - want.astype(np.int16))
        limit = int(np.floor(threshold * 255 + 1e-9))
        over = diff.max(-1) > limit
        if not over.any():
            return
        base = self.tmp_path / golden.stem
        _save_png(got, base.with_name(golden.stem + ".actual.png"))
        scale = 255 // max(int(diff.max()), 1)
        vis = np.clip(diff * scale, 0, 255).astype(np.uint8)
        vis[..., 3] = 255
        _save_png(vis, base.with_name(golden.stem + ".diff.png"))
        y, x = np.unravel_index(int(np.argmax(diff.max(-1))), over.shape)
        pytest.fail(f"image differs from {golden}: {int(over.sum())} of {over.size} pixels by more than "
                    f"{threshold:.4g}, at most {diff.max() / 255:.4g} (pixel x={x}, y={y}: {got[y, x].tolist()} vs "
                    f"{want[y, x].tolist()}); wrote {base.with_name(golden.stem + '.actual.png')} and "
                    f"{base.with_name(golden.stem + '.diff.png')}", pytrace=False)


def interior(mask):
    """The covered pixels whose four neighbours are covered too (at edges two rasterizers may break ties apart)."""
    m = mask.copy()
    m[1:, :] &= mask[:-1, :]
    m[:-1, :] &= mask[1:, :]
    m[:, 1:] &= mask[:, :-1]
    m[:, :-1] &= mask[:, 1:]
    return m


def gpu_agree(effect, technique=None, pass_=None, mesh="sphere", size=(64, 64), uniforms=None, textures=None,
              rtol=1e-4, atol=1e-4, max_mismatch=0.02):
    """(numpy image, gl image) of a pass, asserted to agree: coverage apart from edges (rasterizers break ties
    apart), NaN where the other has NaN, and at most `max_mismatch` of the pixels both cover inside (point
    lookups may land on the neighbouring texel) off by more than atol + rtol * |gl|."""
    __tracebackhide__ = True
    try:
        import moderngl  # noqa: F401
    except ImportError:
        pytest.skip("fx_gpu_agree needs moderngl: install fxtool[gl]")
    import numpy as np

    from ..diagnostics import FxError
    from ..run import mesa
    from ..run.render import default_textures, default_uniforms, render_gl
    try:
        mesa.context()
    except FxError as e:
        pytest.skip(f"fx_gpu_agree needs an EGL context: {e.diagnostics[0].message}")
    compiled = effect.compile_pass(technique, pass_)
    cpu = compiled(mesh, uniforms, textures, size)["COLOR0"]
    width, height = size
    full_uniforms = {**default_uniforms(effect, mesh, width, height), **(uniforms or {})}
    full_textures = {**default_textures(effect), **(textures or {})}
    gpu = render_gl(effect, compiled.technique, compiled.pass_name, mesh, size, full_uniforms, full_textures)
    cov_cpu, cov_gpu = np.abs(cpu).sum(-1) > 0, np.abs(gpu).sum(-1) > 0
    edge = int((cov_cpu != cov_gpu).sum())
    if edge > 0.05 * max(int(cov_cpu.sum()), 1) + 2:
        pytest.fail(f"{compiled!r}: coverage differs in {edge} pixels (NumPy covers {int(cov_cpu.sum())}, Mesa "
                    f"{int(cov_gpu.sum())})", pytrace=False)
    both = interior(cov_cpu) & interior(cov_gpu)
    x, y = cpu[both].astype(np.float64), gpu[both].astype(np.float64)
    nan_apart = np.isnan(x) != np.isnan(y)
    with np.errstate(invalid="ignore"):
        off = (np.abs(x - y) > atol + rtol * np.abs(y)) & ~(np.isnan(x) & np.isnan(y)) | nan_apart
    lanes = off.any(-1)
    if lanes.size and lanes.mean() > max_mismatch:
        i = int(np.argmax(np.where(lanes, np.nan_to_num(np.abs(x - y), nan=np.inf).max(-1), -1)))
        ys, xs = np.nonzero(both)
        pytest.fail(f"{compiled!r}: NumPy and Mesa differ in {int(lanes.sum())} of {lanes.size} interior pixels "
                    f"(atol={atol}, rtol={rtol}); worst at x={xs[i]}, y={ys[i]}: NumPy {x[i].tolist()}, Mesa "
                    f"{y[i].tolist()}", pytrace=False)
    return cpu, gpu
