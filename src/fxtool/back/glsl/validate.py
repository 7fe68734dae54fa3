"""`--validate`: glslangValidator on the GLSL files fxtool wrote; a rejection is an internal error (E0999)."""
from __future__ import annotations

import os
import re
import shutil
import subprocess

from ...codes import E_INTERNAL, E_MISSING_PROGRAM
from ...diagnostics import Diagnostic, Span, error

VALIDATOR = "glslangValidator"
STAGES = (".vert", ".frag")
# glslangValidator's messages: "ERROR: 0:12: 'foo' : undeclared identifier" (source string 0, line 12)
_MESSAGE = re.compile(r"^ERROR: (?:\d+:(\d+): )?(.*)$")
_QUOTED = re.compile(r"^'([^']+)'")


def validator_path(where: str) -> str:
    """The validator's path, or E0013 naming what needs it (`where`: the option) and the package that has it."""
    path = shutil.which(VALIDATOR)
    if path is None:
        raise error(E_MISSING_PROGRAM, f"{where} needs {VALIDATOR} on PATH, which is not there: install it "
                    "(Debian/Ubuntu: apt-get install glslang-tools)", Span("<command line>", 1, 1))
    return path


def validate_files(paths: list, validator: str, batch: int = 200) -> list:
    """E0999 diagnostics, one per rejected file, at its first error's line: for every .vert/.frag in `paths`.

    One validator process per `batch` files (it reports each file under a line naming it); each stage is
    validated alone, for the `#version` it declares."""
    stages = [os.fspath(p) for p in paths if os.fspath(p).endswith(STAGES)]
    diags = []
    for i in range(0, len(stages), batch):
        chunk = stages[i:i + batch]
        r = subprocess.run([validator, *chunk], capture_output=True, text=True, errors="replace")
        if r.returncode == 0:
            continue
        diags += _rejections(chunk, r.stdout + r.stderr, r.returncode)
    return diags


def _rejections(chunk: list, output: str, returncode: int) -> list:
    named = set(chunk)
    errors: dict = {}
    current = None
    for line in output.splitlines():
        if line in named:
            current = line
        elif current is not None and line.startswith("ERROR: ") and not line.endswith("No code generated."):
            errors.setdefault(current, []).append(line)
    if not errors:  # it failed without naming a file's error (it could not start, ran out of memory, ...)
        tail = " ".join(output.split())[-300:]
        return [Diagnostic(E_INTERNAL, f"{VALIDATOR} exited {returncode} on the GLSL written: {tail}",
                           Span(chunk[0], 1, 1))]
    return [_diagnostic(path, lines) for path, lines in errors.items()]


def _diagnostic(path: str, lines: list) -> Diagnostic:
    m = _MESSAGE.match(lines[0])
    line = int(m.group(1)) if m and m.group(1) else 1
    text = m.group(2).strip() if m else lines[0]
    more = len([x for x in lines if "compilation terminated" not in x]) - 1
    message = (f"{VALIDATOR} rejects GLSL that fxtool wrote (an internal error, please report it): {text}"
               + (f" (and {more} more)" if more > 0 else ""))
    return Diagnostic(E_INTERNAL, message, Span(path, line, _column(path, line, text)))


def _column(path: str, line: int, message: str) -> int:
    """The column of the token the message quotes first, on that line of the file; 1 when it is not there."""
    q = _QUOTED.match(message)
    if not q:
        return 1
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for n, text in enumerate(f, 1):
                if n == line:
                    col = text.find(q.group(1))
                    return col + 1 if col >= 0 else 1
    except OSError:
        pass
    return 1
