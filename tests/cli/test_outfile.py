"""Atomic output files (fxtool.outfile): the target is replaced whole or left as it was, and no temporary file
stays behind, whether the writer succeeds, raises, or is interrupted."""
import os

import pytest

from fxtool.outfile import atomic_path, uninterrupted, write_atomic


def _leftovers(folder):
    return [p.name for p in folder.iterdir() if p.name.startswith(".fxtool-")]


def test_a_write_replaces_the_target_and_keeps_its_mode(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    os.chmod(target, 0o640)
    write_atomic(str(target), "new\r\n")
    assert target.read_bytes() == b"new\r\n"
    assert target.stat().st_mode & 0o777 == 0o640
    assert _leftovers(tmp_path) == []


def test_a_new_file_gets_the_mode_open_gives(tmp_path):
    target = tmp_path / "new.bin"
    with atomic_path(str(target), keep_mode=False) as tmp:
        assert tmp.endswith(".bin") and os.path.dirname(tmp) == str(tmp_path)
        with open(tmp, "wb") as f:
            f.write(b"\x00")
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize("exc", [ValueError, KeyboardInterrupt])
def test_a_failed_write_leaves_the_target_as_it_was(tmp_path, exc):
    target = tmp_path / "out.txt"
    target.write_text("old")
    with pytest.raises(exc):
        with atomic_path(str(target)) as tmp:
            with open(tmp, "w") as f:
                f.write("half")
            raise exc()
    assert target.read_text() == "old"
    assert _leftovers(tmp_path) == []


def test_a_write_into_a_missing_folder_fails_cleanly(tmp_path):
    with pytest.raises(OSError):
        write_atomic(str(tmp_path / "no" / "out.txt"), "x")
    assert _leftovers(tmp_path) == []


def test_uninterrupted_blocks_sigint_only_inside(tmp_path):
    import signal
    if not hasattr(signal, "pthread_sigmask"):
        pytest.skip("no signal masks on this platform")
    before = signal.pthread_sigmask(signal.SIG_BLOCK, set())
    with uninterrupted():
        assert signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, set())
    assert signal.pthread_sigmask(signal.SIG_BLOCK, set()) == before
