"""No-op scene builds answered from file metadata and the previous report, as ninja does, without planning.

After a build whose every input is known, the state (`CACHE/state/<key>`, key: the manifest, report, depfile
and cache paths and --verify) records each file the build read (includes anywhere, the manifest, fxtool's own
sources) and each file it wrote (outputs, report, depfile) with its size, mtime, ctime and inode and the hash
of its content, the folders includes are searched in, and what each path glob matched. The next build stats
those files: where the metadata is unchanged the file is; where it differs, or where the mtime falls within the
timestamp granularity of the moment from which its metadata and hash agree, or after it (git's rule for racily
clean files: an edit in that tick would not show; the moment is the build's start for what it read, the end
of the build for what it wrote and read back), the file is hashed again and compared. Only when everything is unchanged
is the build answered here; a folder whose entries changed (a new include that could shadow one) or a glob
that matches other files sends it to the full build.
"""
from __future__ import annotations

import glob
import json
import os
import time

SCHEMA = "fxtool.scene-state/2"
# The timestamp granularity allowed for: a file with nanosecond times is stamped from the kernel's coarse clock
# (one tick, at most 10 ms, behind the time the build read from), a file with whole-second times comes from a
# one- or two-second file system (ext3, HFS+, FAT). A file whose mtime falls within it of a build's start (or
# after) is hashed again by the next build. (Network file systems whose server clock is skewed by more are not
# covered, as they are not by make, ninja or git.)
FINE_NS, COARSE_NS = 20_000_000, 2_000_000_000


def racy(mtime_ns: int, start_ns: int) -> bool:
    """Whether a file with this mtime may have changed in the same tick as a build that started at `start_ns`."""
    return mtime_ns >= start_ns - (COARSE_NS if mtime_ns % 1_000_000_000 == 0 else FINE_NS)


def match_files(root: str, pattern: str) -> list:
    """The files a manifest `path` names (relative to the manifest's folder `root`): absolute, sorted."""
    full = os.path.normpath(os.path.join(root, pattern))
    if glob.has_magic(pattern):
        return sorted(os.path.normpath(p) for p in glob.glob(full, recursive=True) if os.path.isfile(p))
    return [full] if os.path.isfile(full) else []


def state_file(cache_dir: str, manifest: str, report: str, depfile, verify: bool) -> str:
    from .cache import key
    return os.path.join(cache_dir, "state", key("up-to-date", manifest, report, depfile, cache_dir, verify))


def _meta(path: str):
    try:
        st = os.stat(path)
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino]


def _dir_meta(path: str):
    m = _meta(path)
    return None if m is None else m[1:]


def _tool_files() -> tuple:
    """(digest, newest mtime) of the metadata of fxtool's sources and grammar (what tool_fingerprint hashes)."""
    import fxtool
    from .cache import key
    root = os.path.dirname(os.path.abspath(fxtool.__file__))
    metas = []
    for folder, dirs, files in os.walk(root):
        for name in files:
            if name.endswith((".py", ".lark")):
                p = os.path.join(folder, name)
                metas.append((p, _meta(p)))
    metas.sort()
    newest = max((m[1] for _, m in metas if m is not None), default=0)
    return key(metas), newest


def _unchanged(path: str, meta, digest: str, since: int):
    """0: `path` is unchanged by its metadata; 1: by its content, hashed again (the metadata differs, or its
    mtime is racy for the time `since` which its metadata and hash agree); None: it changed or is gone."""
    from .cache import file_hash
    now = _meta(path)
    if now is None:
        return None
    if now == meta and not racy(now[1], since):
        return 0
    return 1 if file_hash(path, digest[:1]) == digest else None


def check(path: str):
    """The state at `path` when nothing it records changed, else None. Adds `rehashed` (files hashed again)."""
    try:
        with open(path, "rb") as f:
            state = json.loads(f.read())
    except (OSError, ValueError):
        return None
    if not isinstance(state, dict) or state.get("schema") != SCHEMA:
        return None
    import fxtool
    start = state["start"]
    if state["version"] != fxtool.__version__:
        return None
    tool, newest = _tool_files()
    if tool != state["tool"] or racy(newest, start):
        from .cache import tool_fingerprint
        if tool_fingerprint() != state["fingerprint"]:
            return None
        state["tool"] = tool
    for folder, meta in state["dirs"].items():  # a folder has no content to hash: a racy one counts as changed
        if _dir_meta(folder) != meta or racy(meta[0], state["dirs_at"]):
            return None
    for root, pattern, files in state["globs"]:
        if match_files(root, pattern) != files:
            return None
    rehashed, now = 0, time.time_ns()
    for p, entry in state["files"].items():
        meta, digest, since = entry
        how = _unchanged(p, meta, digest, since)
        if how is None:
            return None
        rehashed += how
        if how:  # what refresh records: the content is the same, its metadata from now on
            entry[0], entry[2] = _meta(p), now
    state["rehashed"] = rehashed
    return state


def forget(path: str) -> None:
    """Remove a state that no longer describes the outputs (a full build is on its way)."""
    try:
        os.unlink(path)
    except OSError:
        pass


def record(path: str, start: int, m, hashes: dict, written: list, report_path: str, report: dict, log: list,
           diagnostics: list, status: int) -> None:
    """Write the state of a finished build: `hashes` (input -> hash of what it read), `written` (the report and
    depfile it wrote), its `report` (whose outputs it wrote or kept), the printed `log` ([word, text]) and
    `diagnostics` (dicts). Each file is kept with the time from which its metadata and hash are known to agree:
    an input's the build's start (it was read after), a written file's now (it is read back here, and an
    output must still hold what the build emitted: its level-b content key), for the racy rule."""
    from .cache import bytes_hash, tool_fingerprint
    from .jobs import content_key
    import fxtool
    files = {m.path: [_meta(m.path), bytes_hash(m.text.encode("utf-8")), start]}
    for p, h in hashes.items():
        files[p] = [_meta(p), h, start]
    now = time.time_ns()
    for o in report["outputs"]:
        if o.get("failed") or o.get("same_as") or not o.get("files"):
            continue
        data = {}
        for rel in o["files"]:
            p = os.path.join(m.root, rel)
            meta = _meta(p)
            try:
                with open(p, "rb") as f:
                    data[os.path.basename(p)] = f.read()
            except OSError:
                return
            files[p] = [meta, bytes_hash(data[os.path.basename(p)]), now]
        if content_key(o["target"], data) != o["content"]:
            return  # changed since it was written: not what this build made, so no state
    for p in written:
        meta = _meta(p)
        try:
            with open(p, "rb") as f:
                files[p] = [meta, bytes_hash(f.read()), now]
        except OSError:
            return
    if any(entry[0] is None for entry in files.values()):
        return
    folders = {os.path.dirname(p) for p in hashes} | set(m.include_dirs)
    dirs = {d: _dir_meta(d) for d in sorted(folders)}
    globs = [[m.root, e.pattern, e.files] for e in m.entries]
    state = {"schema": SCHEMA, "start": start, "version": fxtool.__version__, "fingerprint": tool_fingerprint(),
             "tool": _tool_files()[0], "dirs": dirs, "dirs_at": now, "globs": globs, "files": files,
             "report_path": report_path, "log": log, "diagnostics": diagnostics, "status": status}
    noop = noop_report(report)
    state["counts"], state["executor"] = noop["counts"], noop["jobs"]["executor"]
    # the no-op report as cli.common.write_report writes it (json, indent 2) less its closing brace: made here,
    # once, so that a no-op serialises only its timings (json's indented encoder is pure Python)
    state["noop_head"] = json.dumps(noop, indent=2)[:-2]
    _write(path, state)


def refresh(path: str, state: dict, start: int, written_at: int, report_bytes: bytes) -> None:
    """Record again a state just answered by a build that started at `start` and began writing its report at
    `written_at`: the report, the folders' metadata now (the report's was written in), the files as check()
    saw them."""
    from .cache import bytes_hash
    state.pop("rehashed", None)
    state["start"] = start
    state["dirs_at"] = time.time_ns()
    state["dirs"] = {d: _dir_meta(d) for d in state["dirs"]}
    state["files"][state["report_path"]] = [_meta(state["report_path"]), bytes_hash(report_bytes), written_at]
    _write(path, state)


def _write(path: str, state: dict) -> None:
    from ..outfile import atomic_path, uninterrupted
    try:
        os.makedirs(os.path.dirname(path), exist_ok=True)
        text = json.dumps(state, separators=(",", ":"))  # dumps, not dump: the C encoder
        with uninterrupted(), atomic_path(path, keep_mode=False) as tmp, open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError:
        pass  # no state: the next build is a full one


def diag_in(d: dict):
    """A Diagnostic from its to_dict() form (the cache's entries, the state's diagnostics)."""
    from ..diagnostics import Diagnostic, Span
    return Diagnostic(d["code"], d["message"], Span(d["file"], d["line"], d["column"], d["end_line"],
                                                    d["end_column"]), d.get("severity", "error"))


def noop_report(previous: dict) -> dict:
    """The report a full no-change rebuild would write, from the previous one (every output from the cache),
    without its `seconds` and `up_to_date`."""
    r = {k: v for k, v in previous.items() if k not in ("seconds", "up_to_date")}
    c = dict(r["counts"])
    c["cache_hits"] += c["emitted"]
    c["emitted"] = 0
    r["counts"] = c
    r["outputs"] = [dict(o, cached=True) if not o.get("failed") else o for o in r["outputs"]]
    forms = r["work"]["forms"]
    r["cache"] = dict(r["cache"], corrupt_entries=0, jobs_from_cache=forms, jobs_run=0)
    r["work"] = dict(r["work"], from_cache=forms, edits_not_reaching=0, parsed=0, answered=0)
    r["jobs"] = dict(r["jobs"], slots=0, sent=0, retried=0, failed=0)
    r["files_written"] = 0
    r["removed"] = []
    return r


def noop_text(head: str, seconds: float, rehashed: int, checked: int) -> str:
    """The report's text: the head, then `seconds` and `up_to_date` as json.dumps(indent=2) places them."""
    tail = {"seconds": {"plan": 0.0, "cache": 0.0, "build": 0.0, "write": 0.0, "total": round(seconds, 4)},
            "up_to_date": {"from_metadata": True, "files_checked": checked, "rehashed": rehashed}}
    return head + ",\n" + ",\n".join(f'  "{k}": ' + json.dumps(v, indent=2).replace("\n", "\n  ")
                                      for k, v in tail.items()) + "\n}\n"
