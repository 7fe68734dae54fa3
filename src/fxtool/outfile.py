"""Atomic output files: every command that writes (glsl -o, lint --fix, render -o) goes through here, so a
crash or a bad input never leaves half a file behind."""
from __future__ import annotations

import contextlib
import os


@contextlib.contextmanager
def atomic_path(path: str, keep_mode: bool = True):
    """Yield a temporary path in the target's folder; on success it replaces `path`, on error it is removed."""
    folder = os.path.dirname(os.path.abspath(path))
    ext = os.path.splitext(path)[1]  # writers such as PIL and np.save pick the format from the extension
    tmp = None
    try:  # from the temporary file's creation on: a Ctrl-C between two statements must not leave it behind
        tmp = _create_temporary(folder, ext)
        yield tmp
        os.chmod(tmp, _target_mode(path, keep_mode))  # mkstemp makes 0600; outputs are ordinary files
        os.replace(tmp, path)
    except BaseException:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        raise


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
        with contextlib.suppress(OSError):
            return os.stat(path).st_mode & 0o7777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def uninterrupted():
    """Ctrl-C (SIGINT) waits until the block ends: wrap a short write so it is whole or absent, never torn."""
    import signal
    import threading
    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)  # a pending Ctrl-C is raised here


def write_atomic(path: str, text: str) -> None:
    """Write `text` as UTF-8, exactly as given (no newline translation)."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
