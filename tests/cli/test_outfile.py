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


def test_uninterrupted_defers_ctrl_c_to_the_end_of_the_block():
    import os
    import signal
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with uninterrupted():
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs at the next check: well within these iterations
                steps.append(1)
            steps.append("end")
    assert steps[-1] == "end"  # the whole block ran; the interrupt came after it
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_uninterrupted_holds_when_another_thread_takes_the_signal():
    # a process pool's helper threads, started before the block, do not block SIGINT: the kernel may hand them a
    # Ctrl-C, and Python then raises in the main thread, whatever the main thread's signal mask says
    import os
    import signal
    import threading
    go = threading.Event()

    def helper():
        go.wait(10)
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Thread(target=helper)
    t.start()
    done = []
    with pytest.raises(KeyboardInterrupt):
        with uninterrupted():
            go.set()
            t.join()
            for _ in range(1000):
                done.append(1)
            done.append("end")
    assert done[-1] == "end"
