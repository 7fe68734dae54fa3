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
    """A one-line progress bar on stderr, drawn only when stderr is a terminal (or forced)."""

    def __init__(self, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled

    def __call__(self, done: int, total: int, what: str):
        if not self.enabled:
            return
        width = 30
        filled = int(width * done / max(total, 1))
        end = "\n" if done >= total else ""
        self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {what[:50]:<50}{end}")
        self.stream.flush()


def plot(result: dict, path: str) -> None:
    """PNG of time per sample against max abs error (log-log) per backend. The Pareto front is taken over the
    variants measured against the spec's reference (one model, different formulations): front points are ringed
    and joined. Variants of other models (own references) are drawn hollow and stay out of the front."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .core import pareto
    fig, ax = plt.subplots(figsize=(11, 6), dpi=110)
    markers = {"numpy": "o", "gl": "s"}
    colors = {"numpy": "tab:blue", "gl": "tab:orange"}
    for backend in result["backends"]:
        rows = [r for r in result["results"] if r["backend"] == backend and r["errors"]["max_abs"]]
        if not rows:
            continue
        c, m = colors.get(backend, "tab:green"), markers.get(backend, "^")
        same = [r for r in rows if r["reference"] == result["reference"]]
        other = [r for r in rows if r["reference"] != result["reference"]]
        pts = [(r["time_per_sample_s"] * 1e9, r["errors"]["max_abs"]) for r in same]
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker=m, s=45, color=c,
                   label=f"{backend}: vs {result['reference']} (float64)")
        if other:
            ax.scatter([r["time_per_sample_s"] * 1e9 for r in other], [r["errors"]["max_abs"] for r in other],
                       marker=m, s=45, facecolors="none", edgecolors=c,
                       label=f"{backend}: other models, vs own exact form")
        for r in rows:
            ref = "" if r["reference"] == result["reference"] else f" (vs {r['reference']})"
            ax.annotate(f"{r['entry']}{ref}", (r["time_per_sample_s"] * 1e9, r["errors"]["max_abs"]),
                        textcoords="offset points", xytext=(6, 3), fontsize=7, color=c)
        front = sorted((pts[i] for i in pareto(pts)), key=lambda p: p[0])
        ax.scatter([p[0] for p in front], [p[1] for p in front], s=220, facecolors="none", edgecolors="k",
                   linewidths=1.2, label=f"{backend}: Pareto front" if backend == result["backends"][0] else None)
        if len(front) > 1:
            ax.plot([p[0] for p in front], [p[1] for p in front], "--", color=c, linewidth=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per sample (ns, median of runs)")
    ax.set_ylabel("max absolute error against the float64 reference")
    ax.set_title(f"{result['samples']} samples, median of {result['runs']} runs; ringed: Pareto front")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside: it hid points
    fig.tight_layout()
    from ..outfile import atomic_path
    try:
        with atomic_path(path, keep_mode=False) as tmp:  # never half a PNG
            fig.savefig(tmp)
    finally:
        plt.close(fig)
