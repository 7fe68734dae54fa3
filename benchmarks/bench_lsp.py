"""Language-server latency and memory: `fxtool lsp` driven over stdio on a generated 2,000-line effect.

Measured: time from a `didChange` to the `publishDiagnostics` of that version (p50/p95), and the server's CPU time
per edit (user + system, from /proc: what load from other processes does not inflate), for the server as shipped
(its incremental parser, front/incremental.py) and, in the same run and taken in turn, for the baseline: the same
server with `incremental: false` (a whole parse each run, what it did before); medians over `--rounds` server runs
of each. Also the in-process lint of the same text (engine.lint_text), between the server runs; hover and completion
p95; the shipped server's resident memory after 100 and after 1,100 edits (edits sent `--burst` at a time, each
burst linted once). Targets (issue 24): p95 didChange -> diagnostics < 300 ms, hover and completion p95
< 50 ms, memory after 1,100 edits <= 1.1 x after 100.

    python benchmarks/bench_lsp.py              # 3 x 2 server runs, 20 edits timed in each, 200 hovers and completions
    python benchmarks/bench_lsp.py --edit insert --rounds 5
    python benchmarks/bench_lsp.py --edit newline --skip-memory
"""
from __future__ import annotations

import argparse
import json
import os
import queue
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "benchmarks"))

from synth import effect_of_lines  # noqa: E402


class Client:
    """A minimal JSON-RPC client over the server's pipes (a reader thread queues what it sends)."""

    def __init__(self, cmd):
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.messages: queue.Queue = queue.Queue()
        self.next_id = 0
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        out = self.proc.stdout
        while True:
            length = None
            while True:
                line = out.readline()
                if not line:
                    return
                if line.lower().startswith(b"content-length:"):
                    length = int(line.split(b":")[1])
                elif line in (b"\r\n", b"\n"):
                    break
            self.messages.put(json.loads(out.read(length)))

    def send(self, method, params, request=True):
        msg = {"jsonrpc": "2.0", "method": method, "params": params}
        if request:
            self.next_id += 1
            msg["id"] = self.next_id
        body = json.dumps(msg).encode()
        self.proc.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.proc.stdin.flush()
        return msg.get("id")

    def wait(self, pred, timeout=120.0):
        end = time.monotonic() + timeout
        while True:
            m = self.messages.get(timeout=max(0.0, end - time.monotonic()))
            if pred(m):
                return m

    def request(self, method, params):
        i = self.send(method, params)
        return self.wait(lambda m: m.get("id") == i)

    def cpu_s(self) -> float:
        """The server's CPU time so far (user + system), which load from other processes does not inflate."""
        with open(f"/proc/{self.proc.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def rss_kib(self) -> int:
        with open(f"/proc/{self.proc.pid}/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def session(text: str, path: str, tmp: str, incremental: bool, args) -> dict:
    """One server run: `args.edits` edits timed one at a time, the hovers and completions, and (unless skipped)
    resident memory after 100 and 1,100 edits."""
    uri = Path(path).as_uri()
    lines = text.split("\n")
    # the edited place: the `16.0` of the first shade function's pow
    edit_line = next(i for i, s in enumerate(lines) if "16.0" in s)
    edit_col = lines[edit_line].index("16.0") + 1  # the `6`
    c = Client([sys.executable, "-m", "fxtool", "lsp"])
    c.request("initialize", {"processId": os.getpid(), "rootUri": Path(tmp).as_uri(), "capabilities": {},
                             "initializationOptions": {"fxtool": {"incremental": incremental}}})
    c.send("initialized", {}, request=False)
    c.send("textDocument/didOpen", {"textDocument": {"uri": uri, "languageId": "hlsl", "version": 1,
                                                     "text": text}}, request=False)
    c.wait(lambda m: m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == uri)
    version = 1
    typed = [0]  # --edit insert: characters typed after the `6` so far (each edit types one, or takes all back)

    def change(digit: int):
        nonlocal version
        version += 1
        if args.edit == "insert":  # typing: one more character each time, the line grows (every later offset moves)
            at, end, new = edit_col + 1 + typed[0], edit_col + 1 + typed[0], str(digit)
            typed[0] += 1
            if typed[0] > 8:
                at, new, typed[0] = edit_col + 1, "", 0
        elif args.edit == "newline":  # a line broken after the `6`, then joined again: every later line moves
            if typed[0]:
                c.send("textDocument/didChange", {
                    "textDocument": {"uri": uri, "version": version},
                    "contentChanges": [{"range": {"start": {"line": edit_line, "character": edit_col + 1},
                                                  "end": {"line": edit_line + 1, "character": 0}}, "text": ""}]},
                       request=False)
            else:
                c.send("textDocument/didChange", {
                    "textDocument": {"uri": uri, "version": version},
                    "contentChanges": [{"range": {"start": {"line": edit_line, "character": edit_col + 1},
                                                  "end": {"line": edit_line, "character": edit_col + 1}},
                                        "text": "\n"}]}, request=False)
            typed[0] ^= 1
            return version
        else:
            at, end, new = edit_col, edit_col + 1, str(digit)
        c.send("textDocument/didChange", {
            "textDocument": {"uri": uri, "version": version},
            "contentChanges": [{"range": {"start": {"line": edit_line, "character": at},
                                          "end": {"line": edit_line, "character": end}},
                                "text": new}]}, request=False)
        return version

    def published(v):
        return lambda m: (m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] == uri
                          and m["params"].get("version") == v)

    latencies = []
    cpu = c.cpu_s()
    for k in range(args.edits):
        a = time.perf_counter()
        v = change(k % 10)
        c.wait(published(v))
        latencies.append(time.perf_counter() - a)
    cpu = (c.cpu_s() - cpu) / args.edits

    hover_t, complete_t = [], []
    body_lines = [i for i, s in enumerate(lines) if "normalize(" in s]
    for k in range(args.requests):
        ln = body_lines[k % len(body_lines)]
        col = lines[ln].index("normalize(") + 2
        a = time.perf_counter()
        c.request("textDocument/hover", {"textDocument": {"uri": uri}, "position": {"line": ln, "character": col}})
        hover_t.append(time.perf_counter() - a)
        a = time.perf_counter()
        c.request("textDocument/completion", {"textDocument": {"uri": uri},
                                              "position": {"line": ln, "character": col}})
        complete_t.append(time.perf_counter() - a)

    rss = {}
    if not args.skip_memory:
        done = args.edits
        for target in (100, 1100):
            while done < target:
                for _ in range(args.burst):
                    v = change(done % 10)
                    done += 1
                c.wait(published(v))
            rss[target] = c.rss_kib()
    c.request("shutdown", None)
    c.send("exit", None, request=False)
    c.proc.wait(30)
    return {"p50": statistics.median(latencies), "p95": pct(latencies, 0.95), "cpu": cpu,
            "hover": pct(hover_t, 0.95), "completion": pct(complete_t, 0.95), "rss": rss}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--lines", type=int, default=2000)
    ap.add_argument("--edits", type=int, default=20, help="edits timed one at a time, per server run")
    ap.add_argument("--rounds", type=int, default=3, help="server runs of each kind, taken in turn")
    ap.add_argument("--requests", type=int, default=200, help="hovers and completions each")
    ap.add_argument("--burst", type=int, default=10, help="memory phase: edits sent together, then one run waited for")
    ap.add_argument("--edit", choices=("replace", "insert", "newline"), default="replace",
                    help="replace: a digit replaced by a digit; insert: digits typed one after another (the line "
                         "grows, every later position moves), taken back after eight; newline: a line broken in "
                         "a function body and joined again (every later line moves)")
    ap.add_argument("--skip-memory", action="store_true")
    args = ap.parse_args()

    text = effect_of_lines(args.lines)
    tmp = tempfile.mkdtemp()
    path = os.path.join(os.path.realpath(tmp), "big.fx")
    Path(path).write_text(text)

    from fxtool.lint import engine
    from fxtool.lint.config import Config
    baseline = []

    def lint_in_process(k: int) -> None:
        """The in-process lint of the same text (what a run without the incremental parser does), between the
        server runs (so that it does not share the CPU with them)."""
        t = text.replace("16.0", f"1{k % 10}.0", 1)
        a = time.perf_counter()
        engine.lint_text(t, path, Config(), engine.Options())
        baseline.append(time.perf_counter() - a)

    # the baseline server (a whole parse each run, `incremental: false`) and the shipped one, in turn
    runs: dict = {False: [], True: []}
    for r in range(args.rounds):
        for incremental in (False, True):
            last = r == args.rounds - 1 and incremental
            runs[incremental].append(session(text, path, tmp, incremental, argparse.Namespace(
                **{**vars(args), "skip_memory": args.skip_memory or not last})))
        for k in range(3):
            lint_in_process(k)

    def med(incremental, key):
        return statistics.median(x[key] for x in runs[incremental])

    base = statistics.median(baseline)
    print(f"effect: {args.lines} lines, edit: {args.edit}; load average {os.getloadavg()[0]:.2f}; medians over "
          f"{args.rounds} server runs of each kind, {args.edits} edits each")
    print(f"in-process lint of the text (median of {len(baseline)}, between the server runs): {base * 1e3:.0f} ms")
    for incremental, name in ((False, "whole parse (incremental: false)"), (True, "incremental (shipped)")):
        print(f"{name}: didChange -> publishDiagnostics p50 {med(incremental, 'p50') * 1e3:.0f} ms, "
              f"p95 {med(incremental, 'p95') * 1e3:.0f} ms (target < 300 ms), server CPU per edit "
              f"{med(incremental, 'cpu') * 1e3:.0f} ms; hover p95 "
              f"{med(incremental, 'hover') * 1e3:.1f} ms, completion p95 {med(incremental, 'completion') * 1e3:.1f} ms "
              f"(target < 50 ms)")
    print(f"incremental / whole parse: p50 {med(True, 'p50') / med(False, 'p50'):.2f}, "
          f"p95 {med(True, 'p95') / med(False, 'p95'):.2f}, CPU per edit {med(True, 'cpu') / med(False, 'cpu'):.2f}; "
          f"incremental p50 / in-process lint "
          f"{med(True, 'p50') / base:.2f}", flush=True)
    rss = runs[True][-1]["rss"]
    if rss:
        print(f"resident memory (incremental) after 100 edits {rss[100] / 1024:.1f} MiB, after 1,100 "
              f"{rss[1100] / 1024:.1f} MiB: ratio {rss[1100] / rss[100]:.3f} (target <= 1.1)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
