"""SAS / FX Composer `Script` annotations parsed into their commands, and the parameters the commands name.

A script is a string of `Command=Value;` pairs (DirectX 9 SDK, "Standard Annotation Scripting Syntax"):
the effect's on the `STANDARDSGLOBAL` parameter (`float Script : STANDARDSGLOBAL < string Script = ...; >`),
a technique's and a pass's in their own `Script` annotation. The host application runs it: it binds render
targets (`RenderColorTarget0=gSceneTexture`), clears them (`ClearSetColor=gClearColor`, `Clear=Color`), loops
(`LoopByCount=gPasses`, `LoopGetIndex=gIndex`, `LoopEnd`), runs passes (`Pass=p0`) and draws (`Draw=Buffer`).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..diagnostics import Span
from ..ir import nodes as N

STANDARDS_GLOBAL = "STANDARDSGLOBAL"

# Commands whose value names something other than an effect parameter: a pass, technique, draw or clear kind,
# an external script or port. Every other command's value names parameters (RenderColorTarget0, ClearSetColor,
# LoopByCount, LoopGetIndex, ...), each maybe with options (`a,b`) and a hint (`value!hint`).
NON_PARAMETER_COMMANDS = frozenset(["pass", "technique", "draw", "clear", "scriptexternal", "scriptsignature",
                                    "geometrylist", "renderport", "loopend", "hint"])

_NAME = re.compile(r"[A-Za-z_]\w*")


@dataclass(frozen=True, slots=True)
class ScriptCommand:
    """One `Command=Value` of a script, in order; `span` covers it in the source where the string is written
    there as literals (else the annotation's name)."""
    command: str
    value: str
    span: Span | None = None

    def as_json(self) -> dict:
        return {"command": self.command, "value": self.value}

    @property
    def names(self) -> list:
        """The parameter names the value gives (none for Pass, Technique, Draw, Clear, ...)."""
        if self.command.lower() in NON_PARAMETER_COMMANDS:
            return []
        return _NAME.findall(self.value)


def script_annotation(annotations) -> N.Annotation | None:
    """The `Script` string annotation in `annotations`, if any."""
    for a in annotations:
        if a.name.lower() == "script" and isinstance(a.value, str):
            return a
    return None


def parse(text: str, positions: list | None = None, fallback: Span | None = None) -> list:
    """The commands of script `text` in order; `positions[i]` is the source (file, line, col) of text[i]."""
    out = []
    start = 0
    for piece in text.split(";"):
        lead = len(piece) - len(piece.lstrip())
        body = piece.strip()
        if body:
            command, _, value = body.partition("=")
            a, b = start + lead, start + lead + len(body)
            span = fallback
            if positions is not None and b <= len(positions):
                f, line, col = positions[a]
                _, end_line, end_col = positions[b - 1]
                span = Span(f, line, col, end_line, end_col + 1)
            out.append(ScriptCommand(command.strip(), value.strip(), span))
        start += len(piece) + 1
    return out


def _literal_positions(effect: N.Effect, ann: N.Annotation) -> list | None:
    """Where each character of a string annotation's value is in the source: after the name, `=` and one or
    more adjacent string literals. None where the source does not read so (a macro, an escape)."""
    text = (effect.files or {}).get(ann.span.file)
    if not isinstance(text, str):
        return None
    lines = text.split("\n")
    if not 1 <= ann.span.line <= len(lines):
        return None
    line, i = ann.span.line - 1, ann.span.col - 1 + len(ann.name)
    if lines[line][ann.span.col - 1:i] != ann.name:
        return None
    positions: list = []
    seen_equals = False
    while line < len(lines):
        s = lines[line]
        while i < len(s):
            c = s[i]
            if c in " \t\r":
                i += 1
            elif s.startswith("//", i):
                i = len(s)
            elif c == "=" and not seen_equals:
                seen_equals, i = True, i + 1
            elif c == '"' and seen_equals:
                j = i + 1
                while j < len(s) and s[j] != '"':
                    if s[j] == "\\":
                        return None
                    positions.append((ann.span.file, line + 1, j + 1))
                    j += 1
                if j >= len(s):
                    return None  # a literal over a line break: not HLSL
                i = j + 1
            else:
                return positions if seen_equals and len(positions) == len(ann.value) else None
        line, i = line + 1, 0
    return None


def annotation_script(effect: N.Effect, annotations) -> list:
    """The commands of the `Script` annotation among `annotations` (empty without one)."""
    ann = script_annotation(annotations)
    if ann is None:
        return []
    return parse(ann.value, _literal_positions(effect, ann), ann.span)


def standards_global(effect: N.Effect) -> N.Variable | None:
    """The parameter with the STANDARDSGLOBAL semantic (FX Composer's effect-wide `Script` global)."""
    for g in effect.globals:
        if g.semantic is not None and g.semantic.name == STANDARDS_GLOBAL:
            return g
    return None


def effect_script(effect: N.Effect) -> list:
    g = standards_global(effect)
    return annotation_script(effect, g.annotations) if g is not None else []


def all_scripts(effect: N.Effect):
    """Every script of the effect: the STANDARDSGLOBAL one, then each technique's and each of its passes'."""
    yield effect_script(effect)
    for t in effect.techniques:
        yield annotation_script(effect, t.annotations)
        for p in t.passes:
            yield annotation_script(effect, p.annotations)


def named_parameters(effect: N.Effect) -> set:
    """The names of parameters that some script of the effect names (render targets, clear values, loops)."""
    return {name for commands in all_scripts(effect) for c in commands for name in c.names}
