"""The scene build's content-hash cache: blake2b keys, checksummed entries, atomic writes, size-bounded gc.

Two levels (as ccache's direct mode): `a/` maps a job's inputs as given (fxtool, options, the effect's bytes,
its defines) to the files its preprocessing read with their hashes and to the content keys of its outputs;
`b/` maps a content key to the emitted files. Every entry carries a checksum of its payload: an entry that
does not match (a torn or edited file) is deleted and reported as a miss, never used. Writes go through
fxtool.outfile (a temporary file in the same folder, then an atomic rename), so concurrent builds only
ever see whole entries; two builds writing the same key write the same bytes.
"""
from __future__ import annotations

import hashlib
import json
import os

from ..outfile import atomic_path, uninterrupted

MAGIC = b"fxtool-scene-cache 1\n"
_FINGERPRINT = None


def digest(data: bytes, size: int = 20) -> str:
    return hashlib.blake2b(data, digest_size=size).hexdigest()


def key(*parts) -> str:
    """The key of JSON-ready parts (order matters, dict order does not)."""
    return digest(json.dumps(parts, sort_keys=True, separators=(",", ":"), default=str).encode())


def bytes_hash(data: bytes) -> str:
    """The hash of an input read as bytes (the effect a job carries)."""
    return "b:" + digest(data)


def text_hash(text: str) -> str:
    """The hash of an input as the preprocessor read it (an include: text, newlines translated, no BOM)."""
    return "t:" + digest(text.encode("utf-8"))


def file_hash(path: str, kind: str = "t") -> str:
    """An input file's current hash, read the way its recorded hash was made ("" when unreadable)."""
    try:
        if kind == "b":
            with open(path, "rb") as f:
                return bytes_hash(f.read())
        from ..front.includefs import read_text  # here: the no-op check (scene.uptodate) may need no text
        return text_hash(read_text(path))
    except OSError:
        return ""


def tool_fingerprint() -> str:
    """fxtool's version and a hash of its own sources and grammar: a new fxtool never reuses old outputs."""
    global _FINGERPRINT
    import fxtool
    if _FINGERPRINT is None or _FINGERPRINT[0] != fxtool.__version__:
        root = os.path.dirname(os.path.abspath(fxtool.__file__))
        h = hashlib.blake2b(digest_size=20)
        for folder, dirs, files in sorted(os.walk(root)):
            dirs.sort()
            for name in sorted(files):
                if name.endswith((".py", ".lark")):
                    with open(os.path.join(folder, name), "rb") as f:
                        h.update(name.encode() + b"\0" + f.read())
        _FINGERPRINT = (fxtool.__version__, f"{fxtool.__version__}+{h.hexdigest()}")
    return _FINGERPRINT[1]


class Cache:
    """One cache folder. `corrupt` counts the entries found damaged (and removed) in this run."""

    def __init__(self, root: str, writable: bool = True):
        self.root = root
        self.writable = writable
        self.corrupt = 0

    def _path(self, level: str, k: str) -> str:
        return os.path.join(self.root, level, k[:2], k)

    def get(self, level: str, k: str):
        """The payload stored under `k`, or None (missing or damaged)."""
        path = self._path(level, k)
        try:
            with open(path, "rb") as f:
                data = f.read()
        except OSError:
            return None
        head, _, rest = data.partition(b"\n" + b"\0")
        payload = rest
        ok = head.startswith(MAGIC) and head[len(MAGIC):].decode("ascii", "replace") == digest(payload)
        obj = None
        if ok:
            try:
                obj = json.loads(payload.decode("utf-8"))
            except (UnicodeDecodeError, ValueError):
                ok = False
        if not ok:
            self.corrupt += 1
            try:
                os.unlink(path)
            except OSError:
                pass
            return None
        try:
            os.utime(path)  # recently used: gc removes the oldest first
        except OSError:
            pass
        return obj

    def put(self, level: str, k: str, obj) -> None:
        if not self.writable:
            return
        payload = json.dumps(obj, sort_keys=True, separators=(",", ":")).encode("utf-8")
        path = self._path(level, k)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        tag = os.path.join(self.root, "CACHEDIR.TAG")
        if not os.path.exists(tag):
            with uninterrupted(), atomic_path(tag, keep_mode=False) as tmp, open(tmp, "w") as f:
                f.write("Signature: 8a477f597d28d172789f06886806bc55\n# fxtool scene cache; see `fxtool scene gc`\n")
        with uninterrupted(), atomic_path(path, keep_mode=False) as tmp, open(tmp, "wb") as f:
            f.write(MAGIC + digest(payload).encode("ascii") + b"\n\0" + payload)


def parse_size(text: str):
    """`500K`, `20M`, `1G`, `4096` (bytes) -> int, or None when malformed."""
    t = text.strip().upper().removesuffix("B").removesuffix("I")
    mult = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
    n = t[:-1] if t and t[-1] in mult else t
    try:
        v = float(n)
    except ValueError:
        return None
    return int(v * mult.get(t[-1], 1)) if v >= 0 else None


def gc(root: str, max_bytes: int) -> dict:
    """Delete the least recently used entries until the cache holds at most `max_bytes`."""
    import time
    now = time.time()
    entries = []
    for level in ("a", "b", "state"):  # state: scene.uptodate's (without it the next build is a full one)
        base = os.path.join(root, level)
        for folder, _, files in os.walk(base):
            for name in files:
                p = os.path.join(folder, name)
                try:
                    st = os.stat(p)
                except OSError:
                    continue
                if name.startswith(".fxtool-") and st.st_mtime > now - 3600:
                    continue  # another build's entry being written
                entries.append((st.st_mtime, st.st_size, p))
    total = sum(e[1] for e in entries)
    before, removed = total, 0
    for _, size, p in sorted(entries):
        if total <= max_bytes:
            break
        try:
            os.unlink(p)
        except OSError:
            continue
        total -= size
        removed += 1
    return {"entries": len(entries), "removed": removed, "bytes_before": before, "bytes_after": total}
