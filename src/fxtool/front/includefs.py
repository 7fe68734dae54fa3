"""Where the preprocessor reads included files from: the real file system, or a packed set of files by content.

The preprocessor asks four things of a file system: a path's real path (symlinks resolved), whether it names a
file, a folder's entries (the case-insensitive include fallback), and a file's text as `open(..., "r")` gives
it (UTF-8 with replacement, universal newlines, no BOM). `PackedFS` answers them from bytes gathered
beforehand, so a scene job can be preprocessed in a process that has none of the sources on disk.
"""
from __future__ import annotations

import os


def decode_include(data: bytes) -> str:
    """An include's text as the preprocessor reads it from disk: UTF-8 (replacement), universal newlines, no BOM."""
    text = data.decode("utf-8", errors="replace")
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text.removeprefix("\ufeff")


def read_text(path: str) -> str:
    """An include's text as the front end reads it: UTF-8 (undecodable bytes replaced), a BOM is no text."""
    with open(path, encoding="utf-8", errors="replace") as f:
        return f.read().removeprefix("\ufeff")


class OsFS:
    """The real file system."""

    def realpath(self, path: str) -> str:
        return os.path.realpath(path)

    def isfile(self, path: str) -> bool:
        return os.path.isfile(path)

    def listdir(self, folder: str) -> list:
        return os.listdir(folder)

    def read_text(self, path: str) -> str:
        return read_text(path)


class RecordingFS(OsFS):
    """The real file system, remembering every file whose text was read (real path -> bytes)."""

    def __init__(self):
        self.read: dict = {}

    def read_text(self, path: str) -> str:
        with open(path, "rb") as f:
            data = f.read()
        self.read[path] = data
        return decode_include(data)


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

    def listdir(self, folder: str) -> list:
        names = self.folders.get(os.path.normpath(folder))
        if names is None:
            raise FileNotFoundError(2, "No such file or directory", folder)
        return sorted(names)

    def read_text(self, path: str) -> str:
        data = self.files.get(self.realpath(path))
        if data is None:
            raise FileNotFoundError(2, "No such file or directory", path)
        return decode_include(data)
