"""`fxtool render`: draw a technique pass on a quad or a lit sphere to PNG or NPY (NumPy rasterizer or Mesa)."""
from __future__ import annotations


def add_arguments(parser) -> None:
    from ...cli import add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    parser.add_argument("--technique", help="technique (default: the first)")
    parser.add_argument("--pass", dest="pass_", metavar="PASS", help="pass name or index (default: the first)")
    parser.add_argument("--size", default="256x256", help="WIDTHxHEIGHT (default 256x256)")
    parser.add_argument("--mesh", default="sphere", choices=("sphere", "quad"))
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                        help="set a uniform: a number, true/false, or comma-separated components")
    parser.add_argument("--backend", default="numpy", choices=("numpy", "gl"))
    parser.add_argument("--dtype", default="float32", choices=("float32", "float64"))
    parser.add_argument("-o", dest="output", required=True, metavar="OUT", help="output .png or .npy")
    add_source_arguments(parser)


def _usage(msg):
    from ...diagnostics import Diagnostic, FxError, Span
    return FxError([Diagnostic("E0511", msg, Span("<command line>", 1, 1))])


def parse_size(text):
    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise _usage(f"invalid --size {text!r} (expected WIDTHxHEIGHT, e.g. 256x256)") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise _usage(f"--size {text!r} out of range (1..8192)")
    return w, h


def parse_set(text):
    from .command import parse_value
    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise _usage(f"invalid --set {text!r} (expected NAME=VALUE)")
    v = value.strip()
    if "," in v and not v.startswith("("):
        v = f"({v})"
    return name.strip(), parse_value(v)


def save_image(image, path):
    import numpy as np

    from ...outfile import atomic_path
    with atomic_path(path, keep_mode=False) as tmp:
        if path.lower().endswith(".npy"):
            with open(tmp, "wb") as f:  # a file object: np.save would append ".npy" to a name
                np.save(f, image)
            return
        from PIL import Image
        rgba = (np.clip(np.nan_to_num(image, nan=0.0), 0, 1) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(rgba, "RGBA").save(tmp, format="PNG")


def render(effect, technique=None, pass_=None, size=(256, 256), mesh="sphere", sets=None, backend="numpy",
           dtype="float32", textures=None, vpos_origin="upper-left"):
    """Render a pass with defaults for unset uniforms and textures (`textures` replaces the default texture of
    the samplers it names); returns the (H, W, 4) float image. `vpos_origin="lower-left"` makes the NumPy
    backend's VPOS count rows from the bottom, as the GLSL backend's does (the D3D9 default is upper-left)."""
    from . import find_pass
    from .render import default_textures, default_uniforms, render_gl, render_numpy
    p = find_pass(effect, technique, pass_)
    tech = next(t for t in effect.techniques if p in t.passes)
    uniforms = default_uniforms(effect, mesh, *size)
    uniforms.update(sets or {})
    known = {g.name for g in effect.uniforms} | {q.name for b in (p.vertex_shader, p.pixel_shader) if b
                                                 for q in b.function.params if "uniform" in q.storage}
    for name in (sets or {}):
        if name not in known:
            raise _usage(f"--set {name}: the effect has no uniform '{name}'")
    textures = {**default_textures(effect), **(textures or {})}
    if backend == "gl":
        return render_gl(effect, tech.name, p.name, mesh, size, uniforms, textures)
    from . import compile_pass
    shaders = compile_pass(effect, tech.name, p.name, dtype=dtype)
    return render_numpy(effect, shaders, mesh, size, uniforms, textures, vpos_origin)


def run(args) -> int:
    from ...cli import load_effect
    effect = load_effect(args, args.file)
    size = parse_size(args.size)
    sets = dict(parse_set(s) for s in args.sets)
    if not args.output.lower().endswith((".png", ".npy")):
        raise _usage(f"output {args.output!r} must end in .png or .npy")
    try:
        image = render(effect, args.technique, args.pass_, size, args.mesh, sets, args.backend, args.dtype)
    except ValueError as e:  # a shader input/uniform the defaults could not provide
        raise _usage(str(e)) from None
    try:
        save_image(image, args.output)
    except OSError as e:
        raise _usage(f"cannot write {args.output}: {e.strerror or e}") from None
    return 0
