"""Atomic output files: every command that writes (glsl -o, lint --fix, render -o) goes through here, so a
crash or a bad input never leaves half a file behind."""
from __future__ import annotations

import os


class atomic_path:
    """`with atomic_path(path) as tmp:` a temporary path in the target's folder; on success it replaces `path`, on
    error it is removed. (A class, not a contextlib.contextmanager: contextlib is not imported at a cold start.)"""

    def __init__(self, path: str, keep_mode: bool = True):
        self.path, self.keep_mode, self.tmp = path, keep_mode, None

    def __enter__(self) -> str:
        folder = os.path.dirname(os.path.abspath(self.path))
        ext = os.path.splitext(self.path)[1]  # writers such as PIL and np.save pick the format from the extension
        self.tmp = _create_temporary(folder, ext)
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> bool:
        # from the temporary file's creation on, whatever happens (a Ctrl-C included) it is renamed or removed
        try:
            if exc_type is None:
                # the temporary file is 0600 (as mkstemp makes it); an output is an ordinary file
                os.chmod(self.tmp, _target_mode(self.path, self.keep_mode))
                os.replace(self.tmp, self.path)
                return False
        except BaseException:
            self._remove()
            raise
        self._remove()
        return False

    def _remove(self) -> None:
        if self.tmp is not None:
            try:
                os.unlink(self.tmp)
            except OSError:
                pass


def _create_temporary(folder: str, ext: str) -> str:
    """A new empty file `.fxtool-<random>.tmp<ext>` in `folder`, mode 0600, created exclusively (as
    tempfile.mkstemp makes it; tempfile is not imported: it pulls in shutil, random, bz2, lzma at a cold start)."""
    for _ in range(100):
        name = os.path.join(folder, f".fxtool-{os.urandom(6).hex()}.tmp{ext}")
        try:
            fd = os.open(name, os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o600)
        except FileExistsError:
            continue
        os.close(fd)
        return name
    raise FileExistsError(f"no unused temporary file name in {folder}")


def _target_mode(path: str, keep_mode: bool) -> int:
    """The existing file's mode when kept, else what open() would give a new file (0666 less the umask)."""
    if keep_mode:
        try:
            return os.stat(path).st_mode & 0o7777
        except OSError:
            pass
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


class uninterrupted:
    """`with uninterrupted():` Ctrl-C (SIGINT) waits until the block ends: wrap a short write so it is whole or
    absent, never torn. The Python-level handler is swapped, not the thread's signal mask: a process-directed
    SIGINT is delivered to any thread that does not block it (a process pool's helper threads), and Python then
    raises KeyboardInterrupt in the main thread whatever the main thread's mask says."""

    def __enter__(self):
        import signal
        import threading
        self.old, self.caught = None, False
        if threading.current_thread() is threading.main_thread():
            self.old = signal.signal(signal.SIGINT, self._defer)

    def _defer(self, signum, frame) -> None:
        self.caught = True

    def __exit__(self, exc_type, exc, tb) -> bool:
        if self.old is not None:
            import signal
            signal.signal(signal.SIGINT, self.old)
            if self.caught:  # the deferred Ctrl-C, handled as the previous handler would have
                if callable(self.old):
                    self.old(signal.SIGINT, None)
                elif self.old != signal.SIG_IGN:
                    signal.raise_signal(signal.SIGINT)
        return False


def write_atomic(path: str, text: str | bytes) -> None:
    """Write `text` as UTF-8 (bytes as they are), exactly as given (no newline translation)."""
    with atomic_path(path) as tmp:
        if isinstance(text, bytes):
            with open(tmp, "wb") as f:
                f.write(text)
            return
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
