"""NumPy backend: compiles an effect's entry point to a generated, vectorized Python module (docs/numpy.md).

`compile_entry(effect, "ps_main")` returns a callable `shader(inputs, uniforms=None, textures=None)` that
runs every lane of a batch at once and returns a dict of output arrays keyed by semantic (`COLOR0`).
min/max/clamp/saturate follow the D3D10+ IEEE 754-2008 rules: a NaN operand yields the other operand and
saturate(NaN) is 0. With `nan_checks=True` the outputs carry `nan_line`: per lane, the id of the first
source site whose result was NaN or Inf (0 = none); `shader.nan_source(id)` gives (file, line, text).
"""
from __future__ import annotations

from ...proc import select
from ...proc.select import find_entry
from ...codes import E_ENTRY, E_UNSUPPORTED
from .program import generate_source, infer_stage

__all__ = ["E_ENTRY", "E_UNSUPPORTED", "CompiledShader", "compile_entry", "compile_pass", "find_pass",
           "generate_source", "infer_stage"]


class CompiledShader:
    """A compiled entry point: call it with a batch; `.source` is the generated module text."""

    def __init__(self, source, namespace, entry, stage, dtype, missing="error", effect=None, function=None):
        self.source = source
        self.effect = effect  # what it was compiled from: the effect and its ir Function (fxtool.testing reads them)
        self.function = function
        self.missing = missing
        self._fn = namespace["shader"]
        self.namespace = namespace
        self.entry = entry
        self.stage = stage
        self.dtype = dtype
        self.nan_sites = namespace["NAN_SITES"]
        self.can_discard = namespace["CAN_DISCARD"]

    def __call__(self, inputs, uniforms=None, textures=None, n=None, quads=False, block=None):
        """quads=True: every 4 lanes are a 2x2 pixel quad (x, y), (x+1, y), (x, y+1), (x+1, y+1), which gives
        ddx/ddy/fwidth their screen-space meaning (coarse derivatives; quads="fine": fine ones, as llvmpipe's);
        otherwise they are 0.
        block: lanes per block (a multiple of 4; default runtime.BLOCK_LANES, docs/numpy.md)."""
        if self.missing == "d3d9":
            from .runtime import D3D9Inputs
            inputs = D3D9Inputs(inputs or {}, n)
        return self._fn(inputs, uniforms, textures, n, quads, block)

    def nan_source(self, site_id):
        """(file, line, source text) of a `nan_line` value, or None for 0."""
        site_id = int(site_id)
        return self.nan_sites[site_id] if 0 < site_id < len(self.nan_sites) else None

    def __repr__(self):
        return f"<CompiledShader {self.entry} ({self.stage}, {self.dtype})>"


def _key(v):
    try:
        hash(v)
        return v
    except TypeError:
        return repr(v)


def compile_entry(effect, entry, args=(), dtype="float32", nan_checks=False, stage=None, binding=None,
                  missing="error", sampler_states=None, **kw):
    """Compile (once, then cached per effect, entry, args, dtype and options) an entry point to a CompiledShader.
    Without `binding` or `args`, the compile arguments of the first pass that binds the entry are the defaults of
    its uniform parameters (`default_binding`). missing="error": calling it without one of its inputs is a
    ValueError naming the input; missing="d3d9": a missing input reads D3D9's default (0, 0, 0, 1), as a pixel
    shader input no vertex shader output feeds.
    sampler_states: sampler name -> {state: value} in place of the effect's states (SetSamplerState)."""
    if kw:
        raise TypeError(f"unexpected options: {', '.join(sorted(kw))}")
    if missing not in ("error", "d3d9"):
        raise ValueError(f"missing must be 'error' or 'd3d9', not {missing!r}")
    fn = find_entry(effect, entry, E_ENTRY)
    stage = stage or infer_stage(effect, fn)
    if binding is None and not args:
        binding = default_binding(effect, fn, stage)
    cache = _cache_for(effect)
    key = (id(fn), tuple(_key(a) for a in args), dtype, bool(nan_checks), stage, id(binding) if binding else None,
           missing, repr(sorted((sampler_states or {}).items())))
    hit = cache.get(key)
    if hit is not None:
        return hit
    source = generate_source(effect, fn, args, dtype, nan_checks, stage, binding, sampler_states)
    namespace = {"__name__": f"fxtool_generated_{fn.name}"}
    # Only our own generated text is compiled; no input text is ever evaluated.
    exec(compile(source, f"<fxtool numpy {effect.filename}:{fn.name}>", "exec"), namespace)
    shader = CompiledShader(source, namespace, fn.name, stage, dtype, missing, effect, fn)
    cache[key] = shader
    return shader


def default_binding(effect, fn, stage):
    """The first pass's binding of `fn` as a `stage` shader: its compile arguments are the defaults of the entry's
    uniform parameters when it is compiled on its own (each still given by its own name, docs/numpy.md)."""
    for t in effect.techniques:
        for p in t.passes:
            b = p.pixel_shader if stage == "pixel" else p.vertex_shader
            if b is not None and b.function is fn and b.args:
                return b
    return None


_CACHES: dict = {}  # id(effect) -> (effect, {key: CompiledShader}); Effect has slots and no weakrefs
_MAX_EFFECTS = 64


def _cache_for(effect):
    entry = _CACHES.get(id(effect))
    if entry is not None and entry[0] is effect:
        _CACHES[id(effect)] = _CACHES.pop(id(effect))  # most recently used last
        return entry[1]
    while len(_CACHES) >= _MAX_EFFECTS:
        _CACHES.pop(next(iter(_CACHES)))
    _CACHES[id(effect)] = (effect, {})
    return _CACHES[id(effect)][1]


def find_pass(effect, technique=None, pass_=None):
    """The Pass named (or the first technique / first pass), raising FxError when missing."""
    return select.find_pass(effect, technique, pass_, E_ENTRY)


def compile_pass(effect, technique=None, pass_=None, dtype="float32", nan_checks=False):
    """(vertex shader, pixel shader) of a technique pass, compile arguments bound; None where the pass has none.
    The pixel shader of a linked pass reads D3D9's (0, 0, 0, 1) for inputs the vertex shader does not write."""
    p = find_pass(effect, technique, pass_)
    out = []
    for b, stage in ((p.vertex_shader, "vertex"), (p.pixel_shader, "pixel")):
        missing = "d3d9" if stage == "pixel" and p.vertex_shader is not None else "error"
        out.append(None if b is None else compile_entry(effect, b.function, dtype=dtype, nan_checks=nan_checks,
                                                        stage=stage, binding=b, missing=missing))
    return tuple(out)
