"""What the fxtool pytest plugin adds to pytest's start-up (issue 26: at most 20 ms).

    python benchmarks/bench_pytest_plugin.py [--python .venv/bin/python] [--runs 15]

Two measures, each the median of `--runs` fresh processes (compiled modules cached, a warm-up run first):
1. `python -X importtime -c "import pytest; import fxtool.testing.plugin"`: the cumulative import time of the
   modules the plugin's import brings in once pytest is loaded (the top-level fxtool rows of importtime: the
   fxtool package, fxtool.testing and the plugin, with everything they import that pytest had not) -- the
   number the budget is about;
2. `python -m pytest --collect-only -q` in an empty folder with the plugin and with `-p no:fxtool`, interleaved
   (so a change of the machine's load reaches both), as the difference and ratio of wall and of CPU time (user +
   system of the child, which a shared machine disturbs less): what a user sees, noisier.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BUDGET_MS = 20.0
IMPORT = "import pytest; import fxtool.testing.plugin"


def plugin_import_us(python: str, env: dict) -> float:
    """Microseconds the plugin's import adds after pytest's: the cumulative times of top-level fxtool rows."""
    err = subprocess.run([python, "-X", "importtime", "-c", IMPORT], env=env, capture_output=True, text=True,
                         check=True).stderr
    total = 0
    for line in err.splitlines():
        if line.startswith("import time:") and "self [us]" not in line:
            _self, cumulative, name = line[len("import time:"):].split("|")
            if name.startswith(" fxtool") and not name.startswith("  "):  # depth 0: imported by the -c line
                total += int(cumulative)
    return float(total)


def collect_seconds(python: str, folder: Path, env: dict, plugin: bool) -> tuple:
    """(wall s, CPU s of the child: user + system, from os.wait4) of one `pytest --collect-only`."""
    cmd = [python, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider"] + ([] if plugin else
                                                                                        ["-p", "no:fxtool"])
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=folder, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, _, usage = os.wait4(proc.pid, 0)
    proc.returncode = 0  # reaped by wait4
    return time.perf_counter() - t0, usage.ru_utime + usage.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--python", default=str(REPO / ".venv" / "bin" / "python"))
    ap.add_argument("--runs", type=int, default=15)
    args = ap.parse_args()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONDONTWRITEBYTECODE", "PYTHONPATH")}
    print(f"load average at start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    plugin_import_us(args.python, env)  # warm-up: compiled modules
    imports = [plugin_import_us(args.python, env) for _ in range(args.runs)]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        collect_seconds(args.python, folder, env, True)
        with_plugin, without = [], []
        for _ in range(args.runs):
            with_plugin.append(collect_seconds(args.python, folder, env, True))
            without.append(collect_seconds(args.python, folder, env, False))
    ms = statistics.median(imports) / 1e3
    print(f"plugin import after pytest's (-X importtime, median of {args.runs}): {ms:.2f} ms "
          f"(min {min(imports) / 1e3:.2f}, max {max(imports) / 1e3:.2f}); budget {BUDGET_MS:.0f} ms: "
          f"{'within' if ms <= BUDGET_MS else 'over'}")
    for i, what in ((0, "wall"), (1, "CPU")):
        w = statistics.median(t[i] for t in with_plugin)
        wo = statistics.median(t[i] for t in without)
        print(f"pytest --collect-only of an empty folder, {what} medians of {args.runs} interleaved runs: with the "
              f"plugin {w * 1e3:.1f} ms, -p no:fxtool {wo * 1e3:.1f} ms: difference {(w - wo) * 1e3:+.1f} ms, "
              f"ratio {w / wo:.3f}")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
