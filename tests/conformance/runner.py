"""vkd3d's HLSL conformance suite run as vkd3d's D3D9 runner runs it, through the NumPy backend (a sample in Mesa).

`python tests/conformance/runner.py [-v] [--glsl] [--write-known] [FILE...]` prints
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
    """What the compile options add before the source (`options: row-major` is `#pragma pack_matrix`; with both
    majorities given column-major holds, as the suite shows fxc's flags combine); `#line` keeps the diagnostics'
    line numbers the file's."""
    if "column-major" in shader.options:
        return f"#pragma pack_matrix(column_major)\n#line {shader.line + 1}\n"
    if "row-major" in shader.options:
        return f"#pragma pack_matrix(row_major)\n#line {shader.line + 1}\n"
    return f"#line {shader.line + 1}\n"


def compile_shader(shader, stage: str = "pixel"):
    """The Effect and entry function of a `[... shader]` section at its model: FxError where fxtool rejects it
    (the language, or what the ps_/vs_ profile of the model refuses)."""
    from fxtool.front.pipeline import compile_effect
    from fxtool.proc.interface import interface
    from fxtool.proc.profiles import profile_error
    from fxtool.codes import E_ENTRY
    from fxtool.proc.select import find_entry
    effect = compile_effect(prefix(shader) + shader.source, shader.file)
    if stage == "effect":  # a D3D9 runner compiles an [effect] for fx_2_0
        from fxtool.proc.profiles import effect_profile_error
        err = effect_profile_error(effect, "fx_2_0")
        if err is not None:
            raise err
        return effect, None
    fn = find_entry(effect, ENTRY, E_ENTRY)
    interface(fn, stage, require=E_ENTRY)  # every input and output of an entry needs a semantic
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
            out[f.name] = register_value(f.type, register, words, f.packing or packing)
            register += register_count(f.type, f.packing or packing)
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


def texture_levels(tex) -> list:
    """The mip levels of an `[srv]` (`levels N`, the data level after level), each (H, W, channels), row 0 the
    top (v = 0)."""
    channels = 1 if tex.format == "r32-float" else 4
    levels, at = [], 0
    for level in range(tex.levels):
        w, h = max(1, tex.width >> level), max(1, tex.height >> level)
        texels = w * h * channels
        part = tex.data[at:at + texels]
        at += texels
        levels.append(np.array(part + [0.0] * (texels - len(part)), np.float32).reshape(h, w, channels))
    return levels


def textures_of(effect, fn, block) -> dict:
    """The `[srv N]` texture of each sampler's register sN, by sampler name: an array, or a MipChain of its
    levels."""
    from fxtool.back.numpy.runtime import MipChain
    out = {}
    for name, slot in sampler_slots(effect, fn).items():
        tex = block.textures.get(slot)
        if tex is None:
            continue
        levels = texture_levels(tex)
        out[name] = levels[0] if len(levels) == 1 else MipChain(levels)
    return out


def sampler_slots(effect, fn) -> dict:
    """name -> sampler register of each sampler fxc allocates, a sampler array's elements as `name[i]`."""
    from fxtool.proc.reflect import d3d9_sampler_allocation
    out = {}
    for name, (first, count) in d3d9_sampler_allocation(effect, fn).items():
        g = effect.global_(name)
        if g is not None and hasattr(g.type, "elem"):
            out |= {f"{name}[{i}]": first + i for i in range(count)}
        else:
            out[name] = first
    return out


def sampler_states(block, effect, fn) -> dict:
    """name -> sampler states of the `[sampler N]` section for register sN (D3D9's defaults where none)."""
    out = {}
    for name, slot in sampler_slots(effect, fn).items():
        s = block.samplers.get(slot)
        if s is not None:
            out[name] = {"MinFilter": s.min_filter, "MagFilter": s.filter, "MipFilter": s.mip_filter,
                         "AddressU": s.address[0],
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


def unfed_input(semantic: str, model: int) -> np.ndarray:
    """What a pixel shader input reads that the runner's vertex shader (position only) does not write: D3D9's
    (0, 0, 0, 1), but at SM 2 the colour outputs of a vs_2_0 are white (the suite: "2.0 consistently yields
    white"; at 3.0 the colour has no consistent value either)."""
    if model == 0 and semantic.startswith("COLOR"):
        return np.ones(4, np.float32)
    return np.float32([0, 0, 0, 1])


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
    inputs |= {f"COLOR{i}": np.tile(unfed_input(f"COLOR{i}", block.shader.model), (n, 1)) for i in (0, 1)}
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
    with np.errstate(over="ignore"):  # an expected 1e99 reads as sscanf's float: infinity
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
                out[key] = ("accepted", _what_it_tests(shader))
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


# --------------------------------------------------------------------------- the GLSL sample, in Mesa
def glsl_sample(eligible_files) -> list:
    """Every 8th file by name of those with an eligible block."""
    return sorted(eligible_files)[::8]


def _reads_position(effect, fn) -> bool:
    """The GLSL backend's VPOS is GL's (gl_FragCoord, bottom-left origin): such blocks are left out of the
    sample, which compares the same pixels as the NumPy run."""
    from fxtool.proc.interface import interface
    return any(s.sem is not None and s.sem.name in ("VPOS", "POSITION") for s in interface(fn, "pixel").inputs)


def run_glsl_file(path, ctx) -> dict:
    """{probe key: ("pass"|"fail", detail)} for the eligible blocks of one file drawn through the GLSL backend in
    Mesa: a full-screen quad into one 640x480 RGBA32F target the file's draws share (as vkd3d's runner keeps it),
    uniforms through the same register allocation, the `[sampler N]` states; varyings as unfed_input."""
    import moderngl

    from fxtool.back.glsl import emit_stages
    from fxtool.diagnostics import FxError
    from fxtool.run import mesa
    out = {}
    blocks, _negatives = st.parse(Path(path))
    target = ctx.texture((WIDTH, HEIGHT), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[target])
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE | moderngl.BLEND)
    quad = np.array([(-1, -1, 0, 1), (1, -1, 0, 1), (1, 1, 0, 1), (-1, -1, 0, 1), (1, 1, 0, 1), (-1, 1, 0, 1)],
                    np.float32)
    for block in blocks:
        if not block.eligible:
            continue
        keys = [f"{block.file}:{p.line}" for p in block.probes]
        try:
            effect, fn = compile_shader(block.shader)
            if _reads_position(effect, fn):
                continue
            program = emit_stages(effect, ps=ENTRY, ps_profile="ps_" + PROFILES[block.shader.model])
        except FxError:
            continue  # the NumPy run reports it
        refl = program.reflection
        states = sampler_states(block, effect, fn)
        for smp in refl["samplers"]:
            smp["states"] = states.get(smp["name"], smp.get("states", {}))
        try:
            prog = ctx.program(vertex_shader=program.vertex, fragment_shader=program.fragment)
        except Exception as e:  # GLSL Mesa refuses: a finding of the backend, reported per probe
            for k in keys:
                out[k] = ("error", " ".join(str(e).split())[:200])
            continue
        keep = mesa.bind_samplers(ctx, prog, refl, textures_of(effect, fn, block))
        content = []
        for a in refl["attributes"]:
            data = quad if a["semantic"] == "POSITION0" else \
                np.tile(unfed_input(a["semantic"], block.shader.model), (6, 1))
            if a["name"] in prog:
                content.append((ctx.buffer(data.tobytes()), "4f", a["name"]))
        vao = ctx.vertex_array(prog, content)
        images = []
        for words in block.draws:
            mesa.upload_uniforms(prog, refl, uniforms_of(effect, fn, words))
            vao.render(moderngl.TRIANGLES, vertices=6)
            rows = np.frombuffer(target.read(), np.float32).reshape(HEIGHT, WIDTH, 4)[::-1]  # row 0 the top
            images.append(rows)
        for p, k in zip(block.probes, keys):
            rows = images[p.draw] if p.draw >= 0 else np.zeros((HEIGHT, WIDTH, 4), np.float32)
            image = {(x, y): rows[y, x] for y in range(p.rect[1], p.rect[3]) for x in range(p.rect[0], p.rect[2])}
            out[k] = ("pass", "") if probe_passes(p, image) else ("fail", _describe(p, image))
        for obj in [vao, prog, *keep, *(c[0] for c in content)]:
            obj.release()
    fbo.release()
    target.release()
    return out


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


# What each kind of failure is, for known_failures.txt (the first pattern found in the detail decides).
FAILURE_CLASSES = (
    ("syntax error", "syntax fxc accepts is not accepted"),
    ("not assignable", "an l-value cast (`(int)x = ...`) is refused"),
    ("on every path", "return paths through switch/loops are not seen as complete"),
    ("cannot combine", "a shape rule of a binary or ?: operator refuses what fxc allows"),
    ("cannot cast", "a cast fxc makes (componentwise-compatible) is refused"),
    ("cannot convert", "a conversion fxc makes (componentwise-compatible, through casts) is refused"),
    ("cannot index", "indexing a scalar (fxc allows `f[0]`) is refused"),
    ("no matching overload", "an overload or intrinsic shape fxc accepts is refused"),
    ("must be a positive integer", "an array size or register from a constant expression is refused"),
    ("non-negative integer constant", "an array size or register from a constant expression is refused"),
    ("needs an initializer", "a declaration fxc accepts without an initializer is refused"),
    ("array size must be given", "an implicitly sized array fxc accepts is refused"),
    ("components", "a nested or struct initializer is refused"),
    ("not a shader model 2/3 register", "a register reservation fxc ignores or accepts is refused"),
    ("missing uniform", "a sampler fxc allocates is not bound by the runner's model"),
    ("Error", "the backend fails on this shader"),
)


def _what_it_tests(shader) -> str:
    """The shader's own first comment (the suite says there what is invalid), else its first code line."""
    lines = [t.strip() for t in shader.source.splitlines() if t.strip()]
    note = next((t for t in lines if t.startswith("//")), None)
    return note or (f"{shader.stage} shader starting '{lines[0]}'" if lines else "an empty shader")


def reason_of(outcome: str, detail: str) -> str:
    if outcome == "accepted":
        return f"fxc rejects this shader at SM2/3; fxtool accepts it ({detail})"
    if outcome == "crashed":
        return f"the front end crashes instead of diagnosing: {detail}"
    if outcome == "fail":
        return f"wrong value: {detail}"
    for pattern, what in FAILURE_CLASSES:
        if pattern in detail:
            return f"{what}: {detail}"
    return f"rejected: {detail}"


def write_known(path: Path, out: dict, glsl: dict) -> None:
    """Rewrite the known-failure list from a run, keeping the reason already written for an unchanged entry."""
    old = {}
    if path.exists():
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.strip() and not line.startswith("#"):
                key, outcome, reason = line.split(None, 2)
                old[(key, outcome)] = reason
    lines = ["# The probes and invalid shaders of vkd3d's suite fxtool does not yet get right (test_conformance.py:",
             "# strict both ways). KEY OUTCOME REASON; OUTCOME: fail (wrong value), error (valid shader refused",
             "# or failing), accepted (invalid shader accepted), crashed, glsl (the GLSL sample differs from NumPy)."]
    entries = [(k, o, d) for k, (o, d) in out.items() if o not in ("pass", "rejected")]
    entries += [(k, "glsl", d) for k, d in glsl.items()]
    for key, outcome, detail in sorted(entries, key=lambda e: (e[0].split(":")[0], int(e[0].split(":")[1]), e[1])):
        reason = old.get((key, outcome)) or reason_of(outcome, detail) if outcome != "glsl" else \
            old.get((key, outcome)) or f"GLSL backend: {detail}"
        lines.append(f"{key}  {outcome}  {' '.join(reason.split())[:300]}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    verbose = "-v" in args
    files = [Path(a) for a in args if not a.startswith("-")] or None
    out, eligible = results(files)
    glsl = {}
    if "--glsl" in args or "--write-known" in args:
        from fxtool.run import mesa
        ctx = mesa.context()
        for path in glsl_sample(eligible):
            for k, (outcome, detail) in run_glsl_file(st.SUITE / path, ctx).items():
                if outcome != out[k][0]:
                    glsl[k] = f"{outcome} {detail} (NumPy: {out[k][0]})"
                    print(f"{k}: GLSL {outcome} {detail}, NumPy {out[k][0]} {out[k][1]}")
    if "--write-known" in args:
        write_known(Path(__file__).parent / "known_failures.txt", out, glsl)
    if verbose:
        for k, (outcome, detail) in sorted(out.items()):
            if outcome not in ("pass", "rejected"):
                print(f"{k}: {outcome} {detail}")
    print(summary(out, eligible))
    return 0


if __name__ == "__main__":
    sys.exit(main())
