"""Pictures of stress and render results: where in the input domain bad values occur (stress --plot), and NumPy
against GL with their per-pixel difference (render --compare)."""
from __future__ import annotations

KINDS = ("nan", "inf", "negative", "hidden")
KIND_TITLES = {"nan": "NaN output", "inf": "Inf output", "negative": "negative output",
               "hidden": "NaN/Inf hidden in the output"}


def stress_lanes(f32, probe, domains: dict, sizes: dict, ucases: list, lanes: int, rng) -> dict:
    """Lanes spread over the domain and the bad values each gives: `features` (name -> float64 per lane: each
    input component, each swept scalar uniform), `kinds` (kind -> bool per lane), `births` (per lane the
    "line: op" a NaN/Inf was first born at, or None)."""
    import numpy as np

    from .adversarial import adversarial_inputs, random_inputs
    adv, _ = adversarial_inputs(domains, sizes, rng)
    if adv and len(next(iter(adv.values()))) > lanes:  # a sample of the special cases, as many as random lanes
        keep = rng.choice(len(next(iter(adv.values()))), lanes, replace=False)
        adv = {s: a[keep] for s, a in adv.items()}
    features: dict = {}
    kinds = {k: [] for k in KINDS}
    births: list = []
    per_case = max(1, lanes // max(1, len(ucases)))
    for _, u in ucases:
        rand = random_inputs(domains, sizes, per_case, rng)
        inputs = {s: np.concatenate([adv[s], rand[s]]) for s in rand} if adv else rand
        n = len(next(iter(inputs.values()))) if inputs else 1
        out = np.asarray(f32.evaluate(inputs, u), np.float64).reshape(n, -1)
        for sem, a in inputs.items():
            for c in range(a.shape[1]):
                name = sem if a.shape[1] == 1 else f"{sem}.{'xyzw'[c]}"
                features.setdefault(name, []).append(np.asarray(a[:, c], np.float64))
        for name, v in u.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                features.setdefault(name, []).append(np.full(n, float(v)))
        born = probe(inputs, u) if probe is not None else None
        born = list(born) if born is not None else [None] * n
        finite = np.isfinite(out).all(axis=1)
        kinds["nan"].append(np.isnan(out).any(axis=1))
        kinds["inf"].append(np.isinf(out).any(axis=1))
        kinds["negative"].append(finite & (np.nan_to_num(out) < 0).any(axis=1))
        kinds["hidden"].append(finite & np.array([b is not None for b in born], bool))
        births.extend(f"line {b['line']}: {b.get('op') or b.get('source', '').strip()}" if b else None
                      for b in born)
    total = sum(len(k) for k in kinds["nan"])
    feats = {k: np.concatenate(v) for k, v in features.items() if sum(len(x) for x in v) == total}
    return {"features": feats, "kinds": {k: np.concatenate(v) for k, v in kinds.items()}, "births": births}


def important_features(features: dict, bad, count: int = 2) -> list:
    """The `count` features that tell bad lanes from good ones best: the information one gains about
    bad/good from knowing in which of 16 quantile bins a lane's value falls (features constant over the lanes
    tell nothing)."""
    import numpy as np
    bad = np.asarray(bad, bool)

    def entropy(p):
        p = np.clip(p, 1e-12, 1 - 1e-12)
        return -(p * np.log2(p) + (1 - p) * np.log2(1 - p))
    base = entropy(bad.mean()) if len(bad) else 0.0
    scores = []
    for name, v in features.items():
        if np.ptp(v) == 0 or not bad.any() or bad.all():
            scores.append((0.0 if np.ptp(v) else -1.0, name))
            continue
        edges = np.unique(np.quantile(v, np.linspace(0, 1, 17)[1:-1]))
        bins = np.searchsorted(edges, v, side="right")
        gain = base
        for b in np.unique(bins):
            sel = bins == b
            gain -= sel.mean() * entropy(bad[sel].mean())
        scores.append((gain, name))
    scores.sort(key=lambda s: (-s[0], list(features).index(s[1])))
    return [name for _, name in scores[:count]]


def stress_plot(data: dict, path: str, title: str) -> dict:
    """One panel per kind of bad value that occurred (one saying there were none otherwise): every lane grey,
    the bad ones coloured by the line their NaN/Inf was born at (legend), on the two features that matter
    most. Returns the axes chosen and each panel's pixel box and data limits (`panels`), for the tests."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    kinds = data["kinds"]
    bad = np.zeros(len(data["births"]), bool)
    for k in KINDS:
        bad |= kinds[k]
    axes_names = important_features(data["features"], bad)
    if len(axes_names) < 2:
        axes_names = (axes_names + ["(no second input)"])[:2]
    present = [k for k in KINDS if kinds[k].any()] or [None]
    fig, axs = plt.subplots(1, len(present), figsize=(5.2 * len(present) + 1, 5), dpi=100, squeeze=False)
    n = len(bad)
    x = data["features"].get(axes_names[0], np.zeros(n))
    y = data["features"].get(axes_names[1], np.zeros(n))
    births = np.array([b or "" for b in data["births"]], object)
    palette = plt.get_cmap("tab10").colors
    lines = sorted({b for b in births[bad] if b}, key=lambda b: int(b.split()[1].rstrip(":")))
    color_of = {b: palette[i % len(palette)] for i, b in enumerate(lines)}
    panels = {}
    for ax, kind in zip(axs[0], present):
        ax.scatter(x, y, s=4, color="0.85", label="lanes without it", rasterized=True)
        if kind is None:
            ax.set_title("no NaN, Inf or negative output")
        else:
            sel = kinds[kind]
            groups = sorted({b for b in births[sel]}, key=lambda b: (b == "", b))
            for b in groups:
                pick = sel & (births == b)
                ax.scatter(x[pick], y[pick], s=10, color=color_of.get(b, "k"),
                           label=f"{b} ({pick.sum()} lanes)" if b else f"no birth line ({pick.sum()} lanes)")
            ax.set_title(f"{KIND_TITLES[kind]}: {sel.sum()}/{n} lanes", fontsize=10)
        ax.set_xlabel(axes_names[0])
        ax.set_ylabel(axes_names[1])
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=1, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.canvas.draw()
    width, height = fig.canvas.get_width_height()
    for ax, kind in zip(axs[0], present):
        box = ax.get_window_extent()
        panels[kind or "none"] = {"box": (box.x0, height - box.y1, box.x1, height - box.y0),
                                  "xlim": ax.get_xlim(), "ylim": ax.get_ylim()}
    from ..outfile import atomic_path
    try:
        with atomic_path(path, keep_mode=False) as tmp:
            fig.savefig(tmp)
    finally:
        plt.close(fig)
    return {"axes": axes_names, "panels": panels, "size": (width, height),
            "colors": {b: tuple(int(round(c * 255)) for c in rgb) for b, rgb in color_of.items()}}


def compare_image(numpy_image, gl_image, path: str) -> dict:
    """A PNG of NumPy's image, GL's, and their per-pixel difference (largest over RGBA, a heat scale from black
    through red to yellow and white) with its scale bar and the largest difference written under it. The
    images are copied pixel for pixel (no resampling), so the tests compare them exactly. Returns the panels'
    left columns, the scale's largest value and the image size."""
    import numpy as np
    from PIL import Image, ImageDraw
    a = np.clip(np.nan_to_num(np.asarray(numpy_image, np.float64)), 0, 1)
    b = np.clip(np.nan_to_num(np.asarray(gl_image, np.float64)), 0, 1)
    h, w = a.shape[:2]
    diff = np.abs(a - b).max(axis=2)
    top = float(diff.max())
    scale = top if top > 0 else 1.0
    gap, bar, head, foot = 8, 16, 14, 28
    width = 3 * w + 4 * gap + bar + 60
    height = head + h + foot
    canvas = np.full((height, width, 3), 255, np.uint8)

    def to8(img):
        rgb = img[..., :3] * img[..., 3:4] + (1 - img[..., 3:4]) * 0.5  # alpha over mid grey
        return (rgb * 255 + 0.5).astype(np.uint8)
    lefts = [gap, 2 * gap + w, 3 * gap + 2 * w]
    canvas[head:head + h, lefts[0]:lefts[0] + w] = to8(a)
    canvas[head:head + h, lefts[1]:lefts[1] + w] = to8(b)
    canvas[head:head + h, lefts[2]:lefts[2] + w] = heat(diff / scale)
    bar_left = 4 * gap + 3 * w
    ramp = np.linspace(1, 0, h)[:, None].repeat(bar, 1)
    canvas[head:head + h, bar_left:bar_left + bar] = heat(ramp)
    img = Image.fromarray(canvas, "RGB")
    draw = ImageDraw.Draw(img)
    for left, text in zip(lefts, ("NumPy", "GL (Mesa)", "|NumPy - GL|")):
        draw.text((left, 1), text, fill=(0, 0, 0))
    draw.text((bar_left + bar + 3, head - 2), f"{top:.3g}", fill=(0, 0, 0))
    draw.text((bar_left + bar + 3, head + h - 10), "0", fill=(0, 0, 0))
    draw.text((gap, head + h + 4), f"largest difference {top:.3g} (of 1.0); {int((diff > 0).sum())} of {h * w} "
                                   "pixels differ", fill=(0, 0, 0))
    from ..outfile import atomic_path
    with atomic_path(path, keep_mode=False) as tmp:
        img.save(tmp, format="PNG")
    return {"lefts": lefts, "top": head, "largest": top, "size": (width, height)}


def heat(t):
    """A black-red-yellow-white scale of t in [0, 1] as uint8 RGB."""
    import numpy as np
    t = np.clip(np.asarray(t, np.float64), 0, 1)
    r = np.clip(3 * t, 0, 1)
    g = np.clip(3 * t - 1, 0, 1)
    b = np.clip(3 * t - 2, 0, 1)
    return (np.stack([r, g, b], -1) * 255 + 0.5).astype(np.uint8)
