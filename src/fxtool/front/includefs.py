"""Where the preprocessor reads included files from: the real file system, or a packed set of files by content.

The preprocessor asks five things of a file system: a path's real path (symlinks resolved), whether it names a
file or a folder, a folder's entries (the case-insensitive include fallback), and a file's bytes. `PackedFS`
answers them from bytes gathered beforehand, so a scene job can be preprocessed in a process that has none of the
sources on disk. `search_folders` is the include search order, shared by the preprocessor and the scene's scan.
"""
from __future__ import annotations

import os

from ..source import decode_source, decode_text


def search_folders(angled: bool, including: tuple, root: tuple, include_dirs: list) -> list:
    """The folders an include is looked for in, in order, each once (as D3DX and FX Composer resolve them):
    `#include "x"` the including file's folder, then the root effect's folder, then each -I folder;
    `#include <x>` each -I folder, then the root effect's folder. Folders are (real, shown) pairs."""
    order = list(include_dirs) + [root] if angled else [including, root] + list(include_dirs)
    seen, out = set(), []
    for folder in order:
        if folder[0] not in seen:
            seen.add(folder[0])
            out.append(folder)
    return out


def _universal_newlines(text: str) -> str:
    return text.replace("\r\n", "\n").replace("\r", "\n") if "\r" in text else text


def decode_include(data: bytes, path: str, encoding: str = "auto", warnings: list | None = None) -> str:
    """An include's text as the preprocessor reads it: decoded as the effect is (source.decode_source: UTF-8 or
    Windows-1252, W0006 into `warnings`, FxError E0005 for a NUL byte), universal newlines, no BOM."""
    return _universal_newlines(decode_source(data, path, encoding, warnings))


def include_text(data: bytes, encoding: str = "auto") -> str:
    """decode_include's text without its diagnostics (the scene hashes and scans it; a caret shows it)."""
    return _universal_newlines(decode_text(data, encoding)[0])


def read_text(path: str) -> str:
    """An include's text as the front end reads it (include_text); OSError when unreadable."""
    with open(path, "rb") as f:
        return include_text(f.read())


class OsFS:
    """The real file system."""

    def realpath(self, path: str) -> str:
        return os.path.realpath(path)

    def isfile(self, path: str) -> bool:
        return os.path.isfile(path)

    def isdir(self, path: str) -> bool:
        return os.path.isdir(path)

    def listdir(self, folder: str) -> list:
        return os.listdir(folder)

    def read_bytes(self, path: str) -> bytes:
        with open(path, "rb") as f:
            return f.read()


class RecordingFS(OsFS):
    """The real file system, remembering every file whose text was read (real path -> bytes)."""

    def __init__(self):
        self.read: dict = {}

    def read_bytes(self, path: str) -> bytes:
        self.read[path] = data = super().read_bytes(path)
        return data


class PackedFS:
    """Files by content: `files` maps real paths to bytes; `aliases` maps a path as the preprocessor forms it
    (a real include folder joined with a relative name) to the real path where a symlink sits in between."""

    def __init__(self, files: dict, aliases: dict | None = None):
        self.files = files
        self.aliases = aliases or {}
        self.folders: dict = {}
        for p in files:
            self._add(p)
        for p in self.aliases:
            self._add(p)

    def _add(self, path: str):
        folder, name = os.path.split(path)
        while name:
            self.folders.setdefault(folder, set()).add(name)
            folder, name = os.path.split(folder)

    def realpath(self, path: str) -> str:
        p = os.path.normpath(path)
        return self.aliases.get(p, p)

    def isfile(self, path: str) -> bool:
        return self.realpath(path) in self.files

    def isdir(self, path: str) -> bool:
        # The packed set holds files, not folders: whether an -I folder exists (W0007) is the packing side's to say.
        return True

    def listdir(self, folder: str) -> list:
        names = self.folders.get(os.path.normpath(folder))
        if names is None:
            raise FileNotFoundError(2, "No such file or directory", folder)
        return sorted(names)

    def read_bytes(self, path: str) -> bytes:
        data = self.files.get(self.realpath(path))
        if data is None:
            raise FileNotFoundError(2, "No such file or directory", path)
        return data
