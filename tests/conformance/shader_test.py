"""vkd3d `.shader_test` files as vkd3d's D3D9 runner reads them: the blocks it executes, the shaders meant to fail."""
from __future__ import annotations

import re
import struct
from dataclasses import dataclass, field
from pathlib import Path

SUITE = Path(__file__).parent / "vkd3d"
MODELS = ("2.0", "3.0", "4.0", "4.1", "5.0", "5.1", "6.0", "6.2")
D3D9_CAPS = {"clip-planes", "fog", "point-size"}  # what vkd3d's D3D9 runner reports
D3D9_FORMATS = {"r32g32b32a32-float", "r32-float"}
# What this project's runner does not model (README: custom vertex shaders, fixed-function fog, point size and
# clip planes, 3D and cube textures, a second render target): blocks using them are not eligible.
FIXED_FUNCTION_COMMANDS = ("fog", "point-size", "point-sprite", "clip-plane")


def model_index(text: str) -> int:
    """`3.0` / `3` -> its index in MODELS."""
    text = text.strip()
    if text in MODELS:
        return MODELS.index(text)
    if text + ".0" in MODELS:
        return MODELS.index(text + ".0")
    raise ValueError(f"unknown shader model {text!r}")


def qualifier_holds(args: str, model: int) -> bool:
    """A `(sm<4 | sm>=6 & glsl)` argument list at `model`, every runner tag false (a D3D9 runner has none)."""
    for conj in args.split("|"):
        holds = True
        for term in conj.split("&"):
            term = term.strip()
            if term.startswith("sm>="):
                holds &= model >= model_index(term[4:])
            elif term.startswith("sm<"):
                holds &= model < model_index(term[3:])
            elif term:
                holds = False  # a runner tag (d3d12, glsl, msl, mvk, vulkan, opengl, llvmpipe...)
        if holds:
            return True
    return False


_QUALIFIER = re.compile(r"\s*(todo|bug|if|fail|notimpl)(\(([^)]*)\))?(?=\s|$)")


def split_qualifiers(text: str, model: int) -> tuple:
    """(qualifiers {name: holds}, rest) of a line or section header's leading `todo(...)`, `if(...)`..."""
    quals = {}
    while True:
        m = _QUALIFIER.match(text)
        if not m:
            return quals, text.strip()
        holds = True if m.group(2) is None else qualifier_holds(m.group(3), model)
        quals[m.group(1)] = quals.get(m.group(1), False) or holds
        text = text[m.end():]


@dataclass
class Texture:
    slot: int
    width: int = 1
    height: int = 1
    dim: str = "2d"
    levels: int = 1
    format: str = "r32g32b32a32-float"
    data: list = field(default_factory=list)


@dataclass
class Sampler:
    slot: int
    filter: str = "point"  # the magnification filter
    address: tuple = ("clamp", "clamp", "clamp")
    min_filter: str = "point"
    mip_filter: str = "point"


@dataclass
class Probe:
    line: int
    rect: tuple  # left, top, right (exclusive), bottom (exclusive)
    expected: tuple  # the components probed, from red (`rgba`: 4, `r`: 1, `f32(...)`: as many as given)
    ulps: int
    kind: str  # "rgba", "f32" or "r"
    draw: int = -1  # the draw whose image it reads (index into Block.draws; -1: none yet, the cleared target)


@dataclass
class Shader:
    """A `[pixel shader]` section at the model its block runs at."""
    file: str
    line: int
    source: str
    model: int
    fails: bool
    options: tuple = ()
    stage: str = "pixel"  # "vertex", "pixel" or "effect"


@dataclass
class Block:
    """A `[test]` section a D3D9 runner executes: its shader, resources, uniform words, probes."""
    file: str
    line: int
    shader: Shader
    textures: dict
    samplers: dict
    draws: list  # per `draw quad`: the constant file then, {float-component offset: 32-bit word}
    probes: list
    eligible: bool = True
    why_not: str = ""
    pixels: tuple = ((), ())  # x, y of the pixels the runner computes (set by it)

    @property
    def name(self) -> str:
        return f"{self.file}:{self.line}"


def _word(kind: str, text: str) -> int:
    if kind == "float":  # as sscanf("%f") reads it: out of range is infinity
        v = float(text)
        v = v if abs(v) <= 3.4028234663852886e38 else v * float("inf")
        return struct.unpack("<I", struct.pack("<f", v))[0]
    v = int(text, 0)
    return v & 0xFFFFFFFF


def _texel(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        return float(int(text, 0))


def _uniform_words(rest: str) -> tuple:
    off, kind, *values = rest.split()
    base = {"float4": "float", "float": "float", "int4": "int", "int": "int", "uint4": "uint", "uint": "uint"}
    if kind not in base:
        raise ValueError(kind)
    return int(off), [_word(base[kind], v) for v in values]


_PROBE = re.compile(r"probe\s*\(([^)]*)\)\s*(rgba|f32|r)\s*\(([^)]*)\)\s*(\d+)?")


def _parse_probe(line_no: int, text: str):
    m = _PROBE.match(text)
    if not m:
        return None
    coords = [int(c) for c in m.group(1).split(",")]
    if len(coords) == 4:
        rect = tuple(coords)
    elif len(coords) == 2:
        rect = (coords[0], coords[1], coords[0] + 1, coords[1] + 1)
    else:
        return None
    values = tuple(float(v) for v in m.group(3).split(","))
    return Probe(line_no, rect, values, int(m.group(4) or 0), m.group(2))


def parse(path: Path):
    """(blocks, negative shaders) of one file, as vkd3d's D3D9 runner sees them: every `[test]` block that
    runner executes (`eligible` False where this runner cannot model it, with `why_not`), and every pixel shader
    the suite expects to fail at the model its `[require]` range runs at."""
    name = path.name
    lines = path.read_text(encoding="utf-8").splitlines()
    sections = []  # (header, first line number, body lines)
    for i, line in enumerate(lines, 1):
        if line.startswith("["):
            sections.append((line.strip(), i, []))
        elif sections:
            sections[-1][2].append((i, line))
    lo, hi, caps_ok, options = 0, len(MODELS) - 1, True, ()
    model = 1
    shader = None
    custom_vs = False
    textures: dict = {}
    samplers: dict = {}
    second_target = False
    unsupported: set = set()  # UAVs, depth targets, vertex buffers: D3D9 runs none of these
    blocks, negatives = [], []

    def runs():
        return caps_ok and model is not None

    for header, start, body in sections:
        if header == "[require]":
            lo, hi, caps_ok, options = 0, len(MODELS) - 1, True, ()
            for _, text in body:
                t = text.strip()
                if not t or t.startswith("%"):
                    continue
                if t.startswith("shader model >="):
                    lo = max(lo, model_index(t[len("shader model >="):]))
                elif t.startswith("shader model <"):
                    hi = min(hi, model_index(t[len("shader model <"):]) - 1)
                elif t.startswith("options:"):
                    options = tuple(t[len("options:"):].split())
                elif t.startswith("format"):
                    caps_ok &= t.split()[1] in D3D9_FORMATS and False  # format caps are UAV caps
                else:
                    caps_ok &= t in D3D9_CAPS
            model = 1 if lo <= 1 <= hi else 0 if lo <= 0 <= hi else None
            continue
        m = re.match(r"\[(pixel|vertex|compute|geometry|hull|domain) shader(.*)\]$", header)
        m = m or re.match(r"\[(effect)(.*)\]$", header)
        if m:
            stage = m.group(1)
            if stage == "vertex":
                custom_vs = True
            if stage not in ("pixel", "vertex", "effect") or model is None:
                continue
            quals, rest = split_qualifiers(m.group(2), model)
            if rest:  # a precompiled (`d3dbc-hex`, `dxbc-tpf-hex`) shader: not HLSL
                shader = None if stage == "pixel" else shader
                continue
            # a `%` line is a comment of the test file, in a shader too (it stays an empty line: same numbering)
            src = "\n".join("" if t.startswith("%") else t for _, t in body) + "\n"
            compiled = Shader(name, start, src, model, quals.get("fail", False) or quals.get("notimpl", False),
                              options, stage)
            if compiled.fails and runs():
                negatives.append(compiled)
            if stage == "pixel":
                shader = compiled
            continue
        m = re.match(r"\[(srv|sampler|rtv|uav|dsv|vb|input layout)\s*(\d*)\]$", header)
        if m:
            kind, slot = m.group(1), int(m.group(2) or 0)
            if kind == "srv":
                tex = Texture(slot)
                for _, text in body:
                    t = text.strip()
                    if t.startswith("size"):
                        parts = [p.strip() for p in t[t.index("(") + 1:t.index(")")].split(",")]
                        tex.dim = parts[0]
                        dims = [int(p) for p in parts[1:]]
                        tex.width = dims[0]
                        tex.height = dims[1] if len(dims) > 1 else 1
                    elif t.startswith("levels"):
                        tex.levels = int(t.split()[1])
                    elif t.startswith("format"):
                        tex.format = t.split()[1]
                    elif t.startswith("stride"):
                        tex.format = "structured"
                    elif t and not t.startswith("%"):
                        tex.data += [_texel(v) for v in t.split()]
                textures[slot] = tex
            elif kind == "sampler":
                smp = Sampler(slot)
                for _, text in body:
                    t = text.split()
                    if t and t[0] == "filter":  # filter MIN MAG MIP
                        smp.min_filter, smp.filter, smp.mip_filter = ("linear" if f == "linear" else "point"
                                                                      for f in t[1:4])
                    elif t and t[0] == "address":
                        smp.address = tuple(t[1:4])
                samplers[slot] = smp
            elif kind == "rtv" and slot > 0:
                second_target = True
            elif kind in ("uav", "dsv", "vb"):
                unsupported.add(kind)
            continue
        if header != "[test]" or not runs():
            continue
        if shader is None or shader.fails:
            continue  # a shader expected to fail: the runner skips its test
        block = Block(name, start, shader, dict(textures), dict(samplers), [], [])
        words: dict = {}
        why = []
        for i, text in body:
            quals, rest = split_qualifiers(text, shader.model)
            if not rest or rest.startswith("%") or ("if" in quals and not quals["if"]):
                continue
            if rest.startswith("uniform"):
                off, values = _uniform_words(rest[len("uniform"):])
                for k, w in enumerate(values):
                    words[off + k] = w
            elif rest.startswith("probe"):
                probe = _parse_probe(i, rest)
                if probe is None:
                    why.append(f"line {i}: '{rest}'")
                else:
                    probe.draw = len(block.draws) - 1
                    block.probes.append(probe)
            elif rest.startswith("draw"):
                block.draws.append(dict(words))
                if rest.split()[1:2] != ["quad"]:
                    why.append(f"line {i}: '{rest}' needs a vertex buffer")
            elif rest.split()[0] in FIXED_FUNCTION_COMMANDS:
                why.append(f"line {i}: fixed-function '{rest.split()[0]}'")
            elif not rest.startswith(("clear rtv", "alpha test", "shade mode", "sample mask")):
                why.append(f"line {i}: '{rest}'")
        if custom_vs:
            why.append("a custom vertex shader")
        if unsupported:
            why.append("a " + "/".join(sorted(unsupported)) + " resource")
        if second_target:
            why.append("a second render target")
        if any(t.dim not in ("2d",) or t.format not in D3D9_FORMATS for t in textures.values()):
            why.append("a texture other than a 2D RGBA32F/R32F one")
        block.eligible = not why
        block.why_not = "; ".join(why)
        blocks.append(block)
    return blocks, negatives


def suite_files():
    return sorted(SUITE.glob("*.shader_test"))
