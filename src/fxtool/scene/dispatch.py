"""Where scene jobs run: in this process, a local process pool, a Dask cluster, or any concurrent.futures.Executor.

A job goes out as bytes (a pickled Job) with the client's fxtool fingerprint (scene.cache.tool_fingerprint, a
hash of fxtool's sources, not its version string) and comes back as bytes (pickled JobResults), so a worker needs
only fxtool installed; a worker whose fxtool differs refuses the job and the build stops (ExecutorError). A job
that raises, whose worker is lost or that runs past the timeout is sent once more, elsewhere where the executor
can say where, then reported failed (E0999 when it raised, else E0911) while the rest of the build goes on. No
more jobs are out than the executor has slots, so a job's time is counted from about when it can start.
"""
from __future__ import annotations

import concurrent.futures as cf
import os
import pickle
import signal
import sys
import threading
import time
from collections import deque

REFUSED = "refused"
GRACE = 5.0  # a local worker stops its own job at the timeout; the client gives up on it this much later
CONNECT_TIMEOUT = 20.0  # seconds to reach a Dask scheduler and find a worker


class ExecutorError(Exception):
    """The executor cannot be used: no scheduler, no workers, or a worker that runs another fxtool (exit 2)."""


class JobTimeout(BaseException):
    """Raised inside a job that runs past its time (not an Exception: safe_run and the job's own handlers must not
    catch it)."""


def _where() -> str:
    """This worker's name: its Dask address, or its process id."""
    if "distributed" in sys.modules:  # only a Dask worker has it loaded
        try:
            return sys.modules["distributed"].get_worker().address
        except (AttributeError, ValueError):
            pass
    return f"process {os.getpid()}"


def _arm(seconds: float):
    """Stop the job with JobTimeout after `seconds` where signals allow it (a process's main thread): the SIGALRM
    handler it replaces, or None."""
    if not seconds or not hasattr(signal, "setitimer") or not _main_thread():
        return None

    def expire(signum, frame):
        raise JobTimeout()
    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    return previous or signal.SIG_DFL


def _disarm(previous) -> None:
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, previous)


def worker_fingerprint() -> str:
    from .cache import tool_fingerprint
    return tool_fingerprint()


def run_packed(blob: bytes, fingerprint: str, timeout: float = 0.0) -> bytes:
    """The worker's side: (kind, worker, payload) pickled; kind "ok" (payload: the JobResults), "raised",
    "timeout" (payload: what happened) or REFUSED (payload: the worker's fingerprint)."""
    mine = worker_fingerprint()
    if mine != fingerprint:
        return pickle.dumps((REFUSED, _where(), mine))
    from .jobs import run_job
    job = pickle.loads(blob)
    try:
        armed = _arm(timeout)
        try:
            results = run_job(job)
        finally:
            if armed is not None:
                _disarm(armed)
    except JobTimeout:
        return pickle.dumps(("timeout", _where(), f"ran past the job timeout ({timeout:g} s)"))
    except (Exception, RecursionError) as e:  # sent again elsewhere, then reported
        return pickle.dumps(("raised", _where(), f"raised {type(e).__name__}: {e}"))
    return pickle.dumps(("ok", _where(), results))


class Inline:
    """Jobs run one after another in this process (-j 1, or a single job)."""
    name = "local"
    grace = 0.0

    def slots(self) -> int:
        return 1

    def submit(self, blob, fingerprint, timeout, avoid):
        f = cf.Future()
        f.set_result(run_packed(blob, fingerprint, timeout))
        return f

    def close(self, abort: bool) -> None:
        pass


def _quiet_worker():
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the client handles Ctrl-C and stops the pool


def preload():
    """Import what every job uses and build the parser, once, in the client (forked workers inherit them)."""
    from ..back import glsl  # noqa: F401
    from ..front import lower, pcpp_preprocessor, pipeline  # noqa: F401
    from ..front.parser import get_parser
    from ..proc import reach, specialize  # noqa: F401
    get_parser()


class Pool:
    """A local process pool. A lost worker breaks a ProcessPoolExecutor (every job out with it fails and is sent
    again): the next submission makes a new pool."""
    name = "local"
    grace = GRACE

    def __init__(self, n: int):
        self.n, self.ex, self.stuck = n, None, False
        import multiprocessing
        self.ctx = multiprocessing.get_context()
        if self.ctx.get_start_method() == "fork":
            preload()  # forked workers inherit the loaded front end and backends instead of each loading them

    def slots(self) -> int:
        return self.n

    def _new(self):
        # Workers ignore Ctrl-C from birth (the terminal signals the whole group): the client stops the pool.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if _main_thread() else None
        try:
            self.ex = cf.ProcessPoolExecutor(self.n, mp_context=self.ctx, initializer=_quiet_worker)
        finally:
            if previous is not None:
                signal.signal(signal.SIGINT, previous)

    def submit(self, blob, fingerprint, timeout, avoid):
        from concurrent.futures.process import BrokenProcessPool
        if self.ex is None:
            self._new()
        try:
            return self.ex.submit(run_packed, blob, fingerprint, timeout)
        except BrokenProcessPool:
            self._stop(self.ex, True)
            self._new()
            return self.ex.submit(run_packed, blob, fingerprint, timeout)

    def abandon(self, future) -> None:
        self.stuck = True  # a worker that did not stop at its timeout: terminated at the end

    def _stop(self, ex, abort: bool) -> None:
        procs = dict(getattr(ex, "_processes", None) or {})  # to stop a worker stuck in a job
        ex.shutdown(wait=not abort, cancel_futures=True)
        if abort:
            for p in procs.values():
                if p.is_alive():
                    p.terminate()
                    p.join(5)

    def close(self, abort: bool) -> None:
        if self.ex is not None:
            self._stop(self.ex, abort or self.stuck)


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


class Given:
    """A concurrent.futures.Executor from the caller (the Python API): used, never shut down."""
    grace = 0.0

    def __init__(self, ex, jobs: int):
        self.ex, self.name = ex, type(ex).__name__
        self.n = getattr(ex, "_max_workers", None) or jobs or os.cpu_count() or 1

    def slots(self) -> int:
        return self.n

    def submit(self, blob, fingerprint, timeout, avoid):
        return self.ex.submit(run_packed, blob, fingerprint, timeout)

    def close(self, abort: bool) -> None:
        pass


class Dask:
    """A running Dask `distributed` scheduler (`dask://HOST:PORT`). The cache stays here: only misses go out."""
    grace = 0.0

    def __init__(self, url: str):
        import distributed
        connect_timeout = CONNECT_TIMEOUT
        self.name = url
        address = "tcp://" + url.split("://", 1)[1]
        try:
            self.client = distributed.Client(address, timeout=connect_timeout, set_as_default=False)
        except (OSError, TimeoutError) as e:
            raise ExecutorError(f"cannot reach the Dask scheduler at {address}: {e}") from None
        try:
            self.client.wait_for_workers(1, timeout=connect_timeout)
            theirs = self.client.run(worker_fingerprint)
        except (OSError, TimeoutError) as e:
            self.client.close()
            raise ExecutorError(f"the Dask scheduler at {address} has no worker that answers: {e}") from None
        except Exception as e:  # a worker that cannot even import fxtool
            self.client.close()
            raise ExecutorError(f"a worker of {address} cannot run fxtool: {type(e).__name__}: {e}") from None
        mine = worker_fingerprint()
        for worker, fp in sorted(theirs.items()):
            if fp != mine:
                self.client.close()
                raise ExecutorError(refusal(worker, fp, mine))
        self.ex = self.client.get_executor(pure=False)
        self._slots, self._when, self.lost = 0, 0.0, 0

    def slots(self) -> int:
        if time.monotonic() - self._when > 1.0:
            self._slots, self._when = sum(self.client.nthreads().values()), time.monotonic()
        return max(1, self._slots - self.lost)

    def submit(self, blob, fingerprint, timeout, avoid):
        kw = {}
        if avoid:
            others = [w for w in self.client.nthreads() if w not in avoid]
            if others:  # a loose restriction: elsewhere when it can, anywhere when those go
                kw = {"workers": others, "allow_other_workers": True}
        return self.ex.submit(run_packed, blob, fingerprint, timeout, **kw)

    def abandon(self, future) -> None:
        self.lost += 1  # Dask cannot stop a running task: its thread stays busy until the job returns

    def close(self, abort: bool) -> None:
        self.client.close()


def refusal(worker: str, theirs: str, mine: str) -> str:
    return (f"worker {worker} runs another fxtool (sources {theirs}) than this client ({mine}): install the same "
            "fxtool on every worker")


def backend(executor, n_local: int, pieces: int):
    """The backend for Options.executor: "local", "dask://HOST:PORT" or a concurrent.futures.Executor."""
    if isinstance(executor, cf.Executor):
        return Given(executor, n_local)
    if isinstance(executor, str) and executor.startswith("dask://"):
        return Dask(executor)
    if n_local <= 1 or pieces <= 1:
        return Inline()
    return Pool(min(n_local, pieces))


def _outcome(f):
    """(kind, worker, payload) of a finished future; an exception there is a lost worker or a broken pool."""
    try:
        return pickle.loads(f.result())
    except cf.CancelledError:
        return "lost", None, "was cancelled"
    except Exception as e:
        last = getattr(e, "last_worker", None)  # distributed's KilledWorker
        where = getattr(last, "address", None) or (str(last) if last is not None else None)
        return "lost", where, f"lost its worker ({type(e).__name__})"


def run(pieces: list, be, timeout: float, progress, on_result, on_failure) -> dict:
    """Run every (job, units) piece on `be`: on_result(i, results) for each that comes back, on_failure(i, why)
    for one that failed twice. Returns the counts for the report."""
    from .cache import tool_fingerprint
    fingerprint = tool_fingerprint()
    total = sum(len(us) for _, us in pieces)
    todo = deque(range(len(pieces)))
    blobs: dict = {}
    tries, why, avoid = [0] * len(pieces), [[] for _ in pieces], [set() for _ in pieces]
    out: dict = {}  # future -> (piece, sent at)
    stats = {"executor": be.name, "slots": be.slots(), "sent": 0, "retried": 0, "failed": 0}
    limit = timeout + be.grace if timeout else None
    done = 0
    abort = True
    try:
        while todo or out:
            while todo and len(out) < be.slots():
                i = todo.popleft()
                if i not in blobs:
                    blobs[i] = pickle.dumps(pieces[i][0], protocol=pickle.HIGHEST_PROTOCOL)
                tries[i] += 1
                stats["sent"] += 1
                out[be.submit(blobs[i], fingerprint, timeout, avoid[i])] = (i, time.monotonic())
            wait = None if limit is None else max(0.0, min(t for _, t in out.values()) + limit - time.monotonic())
            finished, _ = cf.wait(list(out), timeout=wait, return_when=cf.FIRST_COMPLETED)
            now = time.monotonic()
            for f in list(out):
                i, sent = out[f]
                if f in finished:
                    kind, where, payload = _outcome(f)
                elif limit is not None and now - sent >= limit:
                    f.cancel()
                    if hasattr(be, "abandon"):
                        be.abandon(f)
                    kind, where, payload = "timeout", None, f"ran past the job timeout ({timeout:g} s)"
                else:
                    continue
                del out[f]
                if kind == "ok":
                    on_result(i, payload)
                elif kind == REFUSED:
                    raise ExecutorError(refusal(where, payload, fingerprint))
                else:
                    why[i].append(payload + (f" on {where}" if where else ""))
                    if where:
                        avoid[i].add(where)
                    if tries[i] < 2:
                        stats["retried"] += 1
                        todo.appendleft(i)
                        continue
                    stats["failed"] += 1
                    on_failure(i, why[i])
                done += len(pieces[i][1])
                if progress:
                    progress(done, total, pieces[i][0].effect)
        abort = False
    finally:
        for f in out:
            f.cancel()
        be.close(abort)
    return stats
