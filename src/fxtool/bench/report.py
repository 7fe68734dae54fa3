"""Terminal rendering for bench/stress: the results table, a stderr progress bar, and the time-vs-error plot."""
from __future__ import annotations

import sys


def fmt(x, spec=".2e") -> str:
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    return format(x, spec)


def bench_table(result: dict) -> str:
    head = ("backend", "entry", "reference", "ns/sample", "speed", "max abs", "max rel", "p99.9 abs",
            "ulp med", "ulp max", "NaN", "Inf")
    rows = [head]
    for r in result["results"]:
        e = r["errors"]
        rows.append((r["backend"], r["entry"], r["reference"], f"{r['time_per_sample_s'] * 1e9:.2f}",
                     fmt(r["speed_vs_reference"], ".2f") + ("x" if r["speed_vs_reference"] else ""),
                     fmt(e["max_abs"]), fmt(e["max_rel"]), fmt(e["p999_abs"]), fmt(e["ulp_median"], ".3g"),
                     fmt(e["ulp_max"], ".3g"), str(e["nan"]), str(e["inf"])))
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) if i < 3 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths)))
             for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    out = "\n".join(lines)
    worst = [f"  worst {r['backend']}/{r['entry']}: {_short(r['worst']['inputs'])} {_short(r['worst']['uniforms'])}"
             f" -> {_short(r['worst']['output'])} (float64 {_short(r['worst']['reference'])})"
             for r in result["results"] if r["worst"]]
    for s in result.get("skipped", []):
        worst.append(f"  skipped {s['backend']}/{s['entry']}: {s['reason']}")
    return out + ("\n" + "\n".join(worst) if worst else "")


def _short(v):
    """Compact text of a JSON value: floats with 9 significant digits."""
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_short(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        if len(v) > 1 and all(x == v[0] for x in v):
            return f"[{_short(v[0])} x{len(v)}]"
        return "[" + ", ".join(_short(x) for x in v) + "]"
    if isinstance(v, float):
        return format(v, ".9g")
    return str(v)


def markdown_table(result: dict) -> str:
    """The same table as GitHub markdown (for docs/bench.md and the README)."""
    lines = ["| backend | entry | ns/sample | speed vs reference | max abs | max rel | p99.9 abs "
             "| ULP median | ULP max | NaN | Inf |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in result["results"]:
        e = r["errors"]
        ref = "" if r["reference"] == result["reference"] else f" (vs {r['reference']})"
        lines.append(f"| {r['backend']} | `{r['entry']}`{ref} | {r['time_per_sample_s'] * 1e9:.2f} | "
                     f"{fmt(r['speed_vs_reference'], '.2f')} | {fmt(e['max_abs'])} | {fmt(e['max_rel'])} | "
                     f"{fmt(e['p999_abs'])} | {fmt(e['ulp_median'], '.3g')} | {fmt(e['ulp_max'], '.3g')} | "
                     f"{e['nan']} | {e['inf']} |")
    return "\n".join(lines)


class Progress:
    """A one-line progress bar on stderr, drawn only when stderr is a terminal (or forced): count, rate and time
    left. `progress(None, None, None)` clears the line; `watch(label)` shows a long single step's phases."""

    def __init__(self, enabled=None, stream=None, unit: str = "steps"):
        import time
        self.stream = stream or sys.stderr
        self.enabled = _isatty(self.stream) if enabled is None else bool(enabled)
        self.unit = unit
        self._clock = time.monotonic
        self._start = None
        self._shown = False

    def __call__(self, done, total, what):
        if not self.enabled:
            return
        if done is None:  # clear the line (an interrupted run, or one that prints after it)
            if self._shown:
                self.stream.write("\r\x1b[K")
                self.stream.flush()
                self._shown = False
            return
        now = self._clock()
        if self._start is None:
            self._start = now
        elapsed = now - self._start
        width = 30
        filled = int(width * done / max(total, 1))
        rate = eta = ""
        if done and elapsed > 0:
            per_second = done / elapsed
            rate = f" {per_second:.1f} {self.unit}/s" if per_second >= 1 else f" {elapsed / done:.1f} s each"
            if done < total:
                eta = f", {_duration((total - done) / per_second)} left"
        end = "\n" if done >= total else ""
        self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total}{rate}{eta} "
                          f"{str(what)[:40]}\x1b[K{end}")
        self.stream.flush()
        self._shown = not end

    def phase(self, text: str) -> None:
        """One line of what a long step is doing now (PhaseWatch)."""
        if self.enabled:
            self.stream.write(f"\r{text}\x1b[K")
            self.stream.flush()
            self._shown = True

    def watch(self, label: str, delay: float = 1.0):
        """A context manager: while its block runs longer than `delay` seconds, the line names its phase."""
        return PhaseWatch(self, label, delay)


def _isatty(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):
        return False


def _duration(seconds: float) -> str:
    seconds = int(seconds + 0.5)
    return f"{seconds // 60}m{seconds % 60:02d}s" if seconds >= 60 else f"{seconds}s"


# The phase a running step is in, named by the innermost fxtool module on the main thread's stack (matched by
# name prefix, most specific first): no hook in the front end, whose work is one call.
PHASES = (("fxtool.lint.rules.", "rule {rule}"), ("fxtool.proc.ranges", "range analysis"),
          ("fxtool.proc.spaces", "space inference"), ("fxtool.front.lower", "lowering and type checking"),
          ("fxtool.front.lalr", "parsing"), ("fxtool.front.parser", "parsing"),
          ("fxtool.front.pcpp_preprocessor", "preprocessing"), ("fxtool.front.preprocess", "preprocessing"),
          ("pcpp", "preprocessing"), ("fxtool.source", "reading"), ("fxtool.textcodec", "reading"),
          ("fxtool.lint.engine", "linting"), ("fxtool.outfile", "writing"))


def phase_of(frame) -> str | None:
    """The phase of the innermost frame (walking outwards) whose module PHASES names."""
    while frame is not None:
        module = frame.f_globals.get("__name__", "")
        for prefix, text in PHASES:
            if module.startswith(prefix):
                return text.format(rule=module.rsplit(".", 1)[-1].split("_", 1)[0].upper())
        frame = frame.f_back
    return None


class PhaseWatch:
    """A thread that, once a step has run `delay` seconds, redraws `label: phase (N s)` twice a second from the
    stack of the thread that entered it."""

    def __init__(self, progress: Progress, label: str, delay: float = 1.0):
        self.progress, self.label, self.delay = progress, label, delay

    def __enter__(self):
        import threading
        import time
        self._done = threading.Event()
        self._ident = threading.get_ident()
        self._start = time.monotonic()
        self.shown = []  # the phases drawn, in order (the tests read them)
        if self.progress.enabled:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def _run(self):
        import time
        if self._done.wait(self.delay):
            return
        while not self._done.is_set():
            frame = sys._current_frames().get(self._ident)
            phase = phase_of(frame) or "working"
            if not self.shown or self.shown[-1] != phase:
                self.shown.append(phase)
            self.progress.phase(f"{self.label}: {phase} ({time.monotonic() - self._start:.0f} s)")
            self._done.wait(0.5)

    def __exit__(self, *exc):
        self._done.set()
        if self.progress.enabled:
            self._thread.join()
            if self.shown:
                self.progress(None, None, None)
        return False


def plot(result: dict, path: str) -> dict:
    """PNG of time per sample against max abs error (log-log) per backend, each point with its spread over the
    timed runs (a bar from the fastest to the slowest run, thick over the middle half). The Pareto front is
    taken over the variants measured against the spec's reference (one model, different formulations): front
    points are ringed and joined. Variants of other models (own references) are drawn hollow and stay out of
    the front. The axes grow until every label fits inside them. Returns where each point was drawn
    (`points`: entry/backend -> {"center", "fastest", "slowest"} in image pixels, row 0 at the top) and the
    image `size`, for the tests."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .core import pareto
    fig, ax = plt.subplots(figsize=(11, 6), dpi=110)
    markers = {"numpy": "o", "gl": "s"}
    colors = {"numpy": "tab:blue", "gl": "tab:orange"}
    labels, drawn = [], {}
    for backend in result["backends"]:
        rows = [r for r in result["results"] if r["backend"] == backend and r["errors"]["max_abs"]]
        if not rows:
            continue
        c, m = colors.get(backend, "tab:green"), markers.get(backend, "^")
        for r in rows:
            lo, q1, q3, hi = _spread_ns(r)
            y = r["errors"]["max_abs"]
            ax.plot([lo, hi], [y, y], "-", color=c, linewidth=1, alpha=0.8)
            ax.plot([q1, q3], [y, y], "-", color=c, linewidth=4, alpha=0.45, solid_capstyle="butt")
            drawn[f"{r['entry']}/{backend}"] = (r["time_per_sample_s"] * 1e9, y, lo, hi)
        same = [r for r in rows if r["reference"] == result["reference"]]
        other = [r for r in rows if r["reference"] != result["reference"]]
        pts = [(r["time_per_sample_s"] * 1e9, r["errors"]["max_abs"]) for r in same]
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=m, s=45, color=c, zorder=3,
                   label=f"{backend}: vs {result['reference']} (float64)")
        if other:
            ax.scatter([r["time_per_sample_s"] * 1e9 for r in other], [r["errors"]["max_abs"] for r in other],
                       marker=m, s=45, facecolors="none", edgecolors=c, zorder=3,
                       label=f"{backend}: other models, vs own exact form")
        for r in rows:
            ref = "" if r["reference"] == result["reference"] else f" (vs {r['reference']})"
            labels.append(ax.annotate(f"{r['entry']}{ref}", (r["time_per_sample_s"] * 1e9, r["errors"]["max_abs"]),
                                      textcoords="offset points", xytext=(6, 3), fontsize=7, color=c))
        front = sorted((pts[i] for i in pareto(pts)), key=lambda p: p[0])
        ax.scatter([p[0] for p in front], [p[1] for p in front], s=220, facecolors="none", edgecolors="k",
                   linewidths=1.2, label=f"{backend}: Pareto front" if backend == result["backends"][0] else None)
        if len(front) > 1:
            ax.plot([p[0] for p in front], [p[1] for p in front], "--", color=c, linewidth=1)
    ax.plot([], [], "-", color="gray", linewidth=1, label="spread over runs: fastest to slowest")
    ax.plot([], [], "-", color="gray", linewidth=4, alpha=0.45, label="middle half of the runs")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per sample (ns, median of runs)")
    ax.set_ylabel("max absolute error against the float64 reference")
    ax.set_title(f"{result['samples']} samples, median of {result['runs']} runs; ringed: Pareto front")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: it hid points
    fig.tight_layout()
    _fit_labels(fig, ax, labels)
    from ..outfile import atomic_path
    try:
        width, height = fig.canvas.get_width_height()

        def pixel(x, y):
            px, py = ax.transData.transform((x, y))
            return float(px), float(height - py)
        points = {k: {"center": pixel(x, y), "fastest": pixel(lo, y), "slowest": pixel(hi, y)}
                  for k, (x, y, lo, hi) in drawn.items()}
        with atomic_path(path, keep_mode=False) as tmp:  # never half a PNG
            fig.savefig(tmp)
    finally:
        plt.close(fig)
    return {"size": (width, height), "points": points}


def _spread_ns(row: dict) -> tuple:
    """(fastest, first quartile, third quartile, slowest) time per sample of a result row's runs, in ns."""
    import statistics
    per = sorted(t / max(row.get("lanes_timed") or 1, 1) * 1e9 for t in row.get("times_s") or [])
    if not per:
        t = row["time_per_sample_s"] * 1e9
        return t, t, t, t
    if len(per) < 4:
        return per[0], per[0], per[-1], per[-1]
    q = statistics.quantiles(per, n=4)
    return per[0], q[0], q[2], per[-1]


def _fit_labels(fig, ax, labels, rounds: int = 6) -> None:
    """Move labels that overlap an earlier one up a line, then widen the (log) axes until every point label lies
    inside them: labels clipped by the axes or the figure, or written over each other, were the old plot's."""
    import math
    fig.canvas.draw()
    placed = []
    for t in sorted(labels, key=lambda t: t.xy[::-1]):
        for step in range(8):
            box = t.get_window_extent()
            if not any(box.overlaps(p) for p in placed):
                break
            t.xyann = (6, 3 + 9 * (step + 1))
        placed.append(t.get_window_extent())
    for _ in range(rounds):
        fig.canvas.draw()
        box = ax.get_window_extent()
        over_x = max([t.get_window_extent().x1 - box.x1 for t in labels] + [0.0])
        over_y = max([t.get_window_extent().y1 - box.y1 for t in labels] + [0.0])
        if over_x <= 0 and over_y <= 0:
            return
        for over, get, set_, size in ((over_x, ax.get_xlim, ax.set_xlim, box.width),
                                      (over_y, ax.get_ylim, ax.set_ylim, box.height)):
            if over > 0:
                lo, hi = get()
                decades = math.log10(hi / lo)
                set_(lo, hi * 10 ** (decades * (over + 4) / size))
