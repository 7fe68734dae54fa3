"""vkd3d's HLSL conformance suite run as vkd3d's D3D9 runner runs it, through the NumPy backend (a sample in Mesa).

`python tests/conformance/runner.py [-v] [FILE...]` prints
`conformance: P/T probes pass in F files; R/N invalid shaders rejected` (the outcomes per probe and per invalid
shader: `results()`; test_conformance.py checks them against known_failures.txt).
"""
from __future__ import annotations

import struct
import sys
from pathlib import Path

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).parent))
import shader_test as st  # noqa: E402

WIDTH, HEIGHT = 640, 480
ENTRY = "main"
PROFILES = {0: "2_0", 1: "3_0"}
CLEAR = np.zeros(4, np.float32)  # the render target before any draw


def prefix(shader) -> str:
    """What the compile options add before the source (`options: row-major` is `#pragma pack_matrix`); `#line`
    keeps the diagnostics' line numbers the file's."""
    if "row-major" in shader.options:
        return f"#pragma pack_matrix(row_major)\n#line {shader.line + 1}\n"
    if "column-major" in shader.options:
        return f"#pragma pack_matrix(column_major)\n#line {shader.line + 1}\n"
    return f"#line {shader.line + 1}\n"


def compile_shader(shader, stage: str = "pixel"):
    """The Effect and entry function of a `[... shader]` section at its model: FxError where fxtool rejects it
    (the language, or what the ps_/vs_ profile of the model refuses)."""
    from fxtool.front.pipeline import compile_effect
    from fxtool.proc.profiles import profile_error
    from fxtool.proc.select import find_entry
    effect = compile_effect(prefix(shader) + shader.source, shader.file)
    if stage == "effect":
        return effect, None
    fn = find_entry(effect, ENTRY, "E0001")
    err = profile_error(fn, ("ps_" if stage == "pixel" else "vs_") + PROFILES[shader.model])
    if err is not None:
        raise err
    return effect, fn


def _float(word: int) -> float:
    return struct.unpack("<f", struct.pack("<I", word & 0xFFFFFFFF))[0]


def register_value(t, register: int, words: dict, packing: str):
    """A uniform of type `t` read from the constant file at `register`, as D3D9 hands it to the shader: floats
    as written; int, uint and bool as that float, truncated or tested != 0 (SetPixelShaderConstantF only)."""
    from fxtool.ir.types import ArrayType, NumericType, StructType
    from fxtool.proc.reflect import register_count

    def comp(r, k):
        f = _float(words.get(4 * r + k, 0))
        if t_base in ("int", "uint", "dword"):
            return float(np.trunc(f)) if np.isfinite(f) else 0.0
        if t_base == "bool":
            return float(f != 0)
        return f

    if isinstance(t, NumericType):
        t_base = t.base
        if t.is_matrix:
            m = np.zeros((t.rows, t.cols))
            for r in range(t.rows):
                for c in range(t.cols):
                    m[r, c] = comp(register + r, c) if packing == "row_major" else comp(register + c, r)
            return m
        if t.is_vector:
            return np.array([comp(register, k) for k in range(t.cols)])
        return comp(register, 0)
    if isinstance(t, ArrayType):
        step = register_count(t.elem, packing)
        return [register_value(t.elem, register + i * step, words, packing) for i in range(t.size)]
    if isinstance(t, StructType):
        out = {}
        for f in t.fields:
            out[f.name] = register_value(f.type, register, words, packing)
            register += register_count(f.type, packing)
        return out
    return None


def uniforms_of(effect, fn, words: dict) -> dict:
    """Every uniform's value by name, through fxc's SM 1-3 register allocation (proc.reflect)."""
    from fxtool.proc.reflect import _packing, d3d9_constant_registers
    regs = d3d9_constant_registers(effect, fn)
    pack = effect.pack_matrix or "column_major"
    variables = {g.name: g for g in effect.globals} | {p.name: p for p in fn.params}
    return {name: register_value(variables[name].type, first, words, _packing(variables[name], pack))
            for name, (first, _count) in regs.items()}


def textures_of(effect, fn, block) -> dict:
    """The `[srv N]` texture of each sampler's register sN, by sampler name, row 0 the top (v = 0)."""
    from fxtool.proc.reflect import d3d9_sampler_registers
    out = {}
    for name, slot in d3d9_sampler_registers(effect, fn).items():
        tex = block.textures.get(slot)
        if tex is None:
            continue
        channels = 1 if tex.format == "r32-float" else 4
        texels = tex.width * tex.height * channels
        data = np.array(tex.data[:texels] + [0.0] * max(0, texels - len(tex.data)), np.float32)
        out[name] = data.reshape(tex.height, tex.width, channels)
    return out


def sampler_states(block, effect, fn) -> dict:
    """name -> sampler states of the `[sampler N]` section for register sN (D3D9's defaults where none)."""
    from fxtool.proc.reflect import d3d9_sampler_registers
    out = {}
    for name, slot in d3d9_sampler_registers(effect, fn).items():
        s = block.samplers.get(slot)
        if s is not None:
            out[name] = {"MinFilter": s.filter, "MagFilter": s.filter, "AddressU": s.address[0],
                         "AddressV": s.address[1], "AddressW": s.address[2]}
    return out


def probed_pixels(probes) -> tuple:
    """x, y (int arrays) of whole 2x2 quads covering every probed pixel (derivatives need the quad); the
    probes of a whole file, as the render target keeps what one block draws for the next."""
    pixels = set()
    for p in probes:
        left, top, right, bottom = p.rect
        for y in range(top & ~1, bottom, 2):
            for x in range(left & ~1, right, 2):
                pixels.add((x, y))
    quads = sorted(pixels)
    xs = np.array([[x, x + 1, x, x + 1] for x, y in quads]).reshape(-1)
    ys = np.array([[y, y, y + 1, y + 1] for x, y in quads]).reshape(-1)
    return xs, ys


def run_numpy(block, effect, fn, draw: int, before: np.ndarray) -> np.ndarray:
    """The (n, 4) RGBA32F colours draw `draw` of the block leaves at its probed pixels (probed_pixels), over
    `before`, what the earlier draws left (a discarded pixel keeps it)."""
    from fxtool.back.numpy import compile_entry
    shader = compile_entry(effect, fn, stage="pixel", missing="d3d9",
                           sampler_states=sampler_states(block, effect, fn))
    xs, ys = block.pixels
    n = len(xs)
    pos = np.stack([xs + 0.5, ys + 0.5, np.zeros(n), np.ones(n)], -1)
    inputs = {"VPOS0": pos, "POSITION0": pos}
    out = shader(inputs, uniforms_of(effect, fn, block.draws[draw]), textures_of(effect, fn, block), n=n,
                 quads=True)
    color = np.asarray(out.get("COLOR0", np.zeros((n, 4))), np.float32).reshape(n, -1)
    if color.shape[1] == 1:
        color = np.repeat(color, 4, axis=1)  # a scalar written to oC0 fills every component
    elif color.shape[1] < 4:
        color = np.concatenate([color, np.zeros((n, 4 - color.shape[1]), np.float32)], 1)
    keep = ~np.asarray(out["discarded"]).reshape(n) if "discarded" in out else np.ones(n, bool)
    return np.where(keep[:, None], color, before).astype(np.float32)


def draw_all(block, effect, fn, target: np.ndarray) -> list:
    """{(x, y): colour} at the file's probed pixels after each draw of the block, in order, over `target` (what
    the file's earlier blocks left: vkd3d keeps one render target), which is updated."""
    xs, ys = block.pixels
    out = []
    for d in range(len(block.draws)):
        target[:] = run_numpy(block, effect, fn, d, target)
        out.append({(int(x), int(y)): target[i].copy() for i, (x, y) in enumerate(zip(xs, ys))})
    return out


def _ordered(f: np.float32) -> int:
    i = int(np.array(f, np.float32).view(np.int32))
    return -(i & 0x7FFFFFFF) if i < 0 else i


def close(got: float, expected: float, ulps: int) -> bool:
    """vkd3d's compare_float: the float bit patterns, negative ones mirrored, at most `ulps` apart."""
    return abs(_ordered(np.float32(got)) - _ordered(np.float32(expected))) <= ulps


def probe_passes(probe, image: dict) -> bool:
    left, top, right, bottom = probe.rect
    for y in range(top, bottom):
        for x in range(left, right):
            px = image.get((x, y), CLEAR)
            if not all(close(px[k], e, probe.ulps) for k, e in enumerate(probe.expected)):
                return False
    return True


def results(files=None, glsl=False):
    """{key: (outcome, detail)}: per probe `FILE:LINE` "pass"/"fail"/"error"; per invalid shader `FILE:LINE`
    "rejected"/"accepted". And the count of files with an eligible block."""
    from fxtool.diagnostics import FxError
    out = {}
    eligible_files = set()
    for path in files or st.suite_files():
        blocks, negatives = st.parse(path)
        for shader in negatives:
            key = f"{shader.file}:{shader.line}"
            try:
                compile_shader(shader, shader.stage)
                out[key] = ("accepted", "")
            except FxError as e:
                out[key] = ("rejected", e.diagnostics[0].code)
            except Exception as e:  # a crash is no diagnostic: it does not count as a rejection
                out[key] = ("crashed", f"{type(e).__name__}: {e}")
        pixels = probed_pixels([p for b in blocks if b.eligible for p in b.probes])
        target = np.zeros((len(pixels[0]), 4), np.float32)
        for block in blocks:
            if not block.eligible:
                continue
            block.pixels = pixels
            eligible_files.add(block.file)
            keys = [f"{block.file}:{p.line}" for p in block.probes]
            try:
                effect, fn = compile_shader(block.shader)
                images = draw_all(block, effect, fn, target)
            except FxError as e:
                d = e.diagnostics[0]
                for k in keys:
                    out[k] = ("error", f"{d.code} {d.span.line}: {d.message}")
                continue
            except Exception as e:  # a crash of the backend is a failure of the probe, reported as such
                for k in keys:
                    out[k] = ("error", f"{type(e).__name__}: {e}")
                continue
            for p, k in zip(block.probes, keys):
                image = images[p.draw] if p.draw >= 0 else dict(zip(zip(*map(list, pixels)), target))
                out[k] = ("pass", "") if probe_passes(p, image) else ("fail", _describe(p, image))
    return out, eligible_files


def _describe(probe, image) -> str:
    left, top, right, bottom = probe.rect
    for y in range(top, bottom):
        for x in range(left, right):
            px = image.get((x, y), CLEAR)
            if not all(close(px[k], e, probe.ulps) for k, e in enumerate(probe.expected)):
                return f"({x}, {y}): got {tuple(float(v) for v in px[:len(probe.expected)])}, " \
                       f"expected {probe.expected}"
    return ""


def summary(out: dict, files: set) -> str:
    probes = [v for v in out.values() if v[0] in ("pass", "fail", "error")]
    negatives = [v for v in out.values() if v[0] in ("rejected", "accepted", "crashed")]
    return (f"conformance: {sum(v[0] == 'pass' for v in probes)}/{len(probes)} probes pass in {len(files)} files; "
            f"{sum(v[0] == 'rejected' for v in negatives)}/{len(negatives)} invalid shaders rejected")


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    verbose = "-v" in args
    files = [Path(a) for a in args if a != "-v"] or None
    out, eligible = results(files)
    if verbose:
        for k, (outcome, detail) in sorted(out.items()):
            if outcome not in ("pass", "rejected"):
                print(f"{k}: {outcome} {detail}")
    print(summary(out, eligible))
    return 0


if __name__ == "__main__":
    sys.exit(main())
