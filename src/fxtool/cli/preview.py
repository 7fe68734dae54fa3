"""`fxtool preview`: write a self-contained WebGL page that draws an effect, or serve it on 127.0.0.1 with reload."""
from __future__ import annotations

import sys


def add_arguments(parser) -> None:
    from .common import add_output, add_set_argument, add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    add_output(parser, "PAGE", "the HTML page to write (default: <effect name>.html in the current folder)")
    parser.add_argument("--serve", action="store_true",
                        help="serve the page on 127.0.0.1 and reload it when the effect or an include changes")
    parser.add_argument("--port", type=int, default=8765, help="--serve's port (default 8765)")
    parser.add_argument("--technique", help="the technique shown first (default: the effect's Script, else the first)")
    parser.add_argument("--mesh", choices=("sphere", "cube", "plane", "quad"),
                        help="the mesh shown first (default: the quad for post-processing effects, else the sphere)")
    parser.add_argument("--camera", metavar="YAW,PITCH,DIST | eye=X,Y,Z",
                        help="the starting camera, as `fxtool render --camera` (default: eye=0,0,3)")
    parser.add_argument("--size", default="512x512", help="canvas WIDTHxHEIGHT (default 512x512)")
    add_set_argument(parser)
    add_source_arguments(parser)


def start_up() -> None:
    from .common import warm_front_end
    warm_front_end()


def _options(args):
    """(sets, size, camera) from the command line; usage errors exit 2 before any work."""
    from ..codes import E_OPTION
    from ..run.conventions import parse_camera
    from .common import sets_of, usage_error
    from .render import parse_size
    sets = sets_of(args)
    size = parse_size(args.size)
    try:
        camera = parse_camera(args.camera) if args.camera else None
    except ValueError as e:
        raise usage_error(E_OPTION, str(e)) from None
    if args.serve and args.output:
        raise usage_error(E_OPTION, "-o/--output and --serve exclude each other (the server builds the page)")
    if not 1 <= args.port <= 65535:
        raise usage_error(E_OPTION, f"--port {args.port} out of range (1..65535)")
    if args.technique is not None and not args.technique:
        raise usage_error(E_OPTION, "--technique needs a name")
    return sets, size, camera


def build(args, sets, size, camera, reload_url=None):
    """(page HTML, the files it was built from) for the effect on the command line."""
    from ..codes import E_OPTION
    from ..preview import build_page, page_data
    from .common import load_effect, usage_error
    effect = load_effect(args, args.file)
    if args.technique and all(t.name != args.technique for t in effect.techniques):
        names = ", ".join(t.name for t in effect.techniques) or "none"
        raise usage_error(E_OPTION, f"--technique {args.technique}: no such technique (techniques: {names})")
    data = page_data(effect, sets, size, camera, args.mesh, args.technique)
    return build_page(data, reload_url), sorted(set(effect.files) | {effect.filename})


def run(args) -> int:
    import os
    sets, size, camera = _options(args)
    if args.serve:
        from ..preview.serve import serve
        return serve(lambda: build(args, sets, size, camera, reload_url="/changes"), args.port)
    from .common import check_output_path
    out = args.output or os.path.splitext(os.path.basename(args.file))[0] + ".html"
    check_output_path(out, "--output")
    page, _ = build(args, sets, size, camera)
    from ..codes import E_OUTPUT
    from ..outfile import write_atomic
    from .common import usage_error
    try:
        write_atomic(out, page)
    except OSError as e:
        raise usage_error(E_OUTPUT, f"cannot write {out}: {e.strerror or e}") from None
    sys.stdout.write(f"wrote {out}\n")
    return 0
