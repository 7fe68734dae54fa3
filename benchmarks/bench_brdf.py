"""Runs `fxtool bench` on samples/brdf/ (20 000 samples by default, `--full` for the spec's 1 000 000) and prints
each variant's speed as a ratio to the reference formulation timed in the same run, per backend."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--full", action="store_true", help="the spec's full sample count")
    p.add_argument("--backend", default="numpy", choices=("numpy", "gl", "all"))
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "bench.json")
        cmd = [sys.executable, "-m", "fxtool", "bench", os.path.join(ROOT, "samples", "brdf", "bench.toml"),
               "--backend", a.backend, "--report", out] + ([] if a.full else ["--samples", "20000"])
        env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
        rc = subprocess.call(cmd, env=env, stdout=subprocess.DEVNULL)
        if rc:
            return rc
        res = json.load(open(out))
    print(f"{res['samples']} samples, median of {res['runs']} runs; speed = reference time / variant time")
    for r in res["results"]:
        print(f"  {r['backend']:6} {r['entry']:15} {r['speed_vs_reference']:.2f}x  "
              f"max abs {r['errors']['max_abs']:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
