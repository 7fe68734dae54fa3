"""`fxtool render`: draw a technique pass on a quad or a lit sphere to PNG or NPY (NumPy rasterizer or Mesa)."""
from __future__ import annotations


def add_arguments(parser) -> None:
    from .common import add_output, add_set_argument, add_source_arguments
    parser.add_argument("file", help="effect file (.fx)")
    parser.add_argument("--technique", help="technique (default: the first)")
    parser.add_argument("--pass", dest="pass_", metavar="PASS", help="pass name or index (default: the first)")
    parser.add_argument("--size", default="256x256", help="WIDTHxHEIGHT (default 256x256)")
    parser.add_argument("--mesh", default="sphere", choices=("sphere", "cube", "plane", "quad"))
    parser.add_argument("--camera", metavar="YAW,PITCH,DIST | eye=X,Y,Z",
                        help="orbit angles in degrees and distance, or an eye position; looks at the origin, +y up "
                             "(default: eye=0,0,3)")
    add_set_argument(parser)
    parser.add_argument("--backend", default="numpy", choices=("numpy", "gl"))
    parser.add_argument("--dtype", default="float32", choices=("float32", "float64"))
    add_output(parser, "OUT", "output .png or .npy (optional with --compare)")
    parser.add_argument("--compare", metavar="FILE.png",
                        help="draw the pass with NumPy and with GL (Mesa) and write both and their per-pixel "
                             "difference, with its scale, to FILE.png")
    add_source_arguments(parser)


def _usage(msg):
    from ..codes import E_OPTION
    from .common import usage_error
    return usage_error(E_OPTION, msg)


def parse_size(text):
    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise _usage(f"invalid --size {text!r} (expected WIDTHxHEIGHT, e.g. 256x256)") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise _usage(f"--size {text!r} out of range (1..8192)")
    return w, h


def start_up() -> None:
    """The front end, imported and its parser built during a fresh process's start-up (cli._start_up)."""
    from .common import warm_front_end
    warm_front_end()


def run(args) -> int:
    from .common import check_output_path, load_effect, require_extra, sets_of
    if args.compare is not None:
        return _compare(args)
    if args.output is None:
        raise _usage("the following argument is required: -o/--output (or --compare FILE.png)")
    if not args.output.lower().endswith((".png", ".npy")):
        raise _usage(f"output {args.output!r} must end in .png or .npy")
    if args.output.lower().endswith(".png"):
        require_extra("image", "PNG output")
    if args.backend == "gl":
        require_extra("gl", "--backend gl")
    check_output_path(args.output, "--output")
    size = parse_size(args.size)
    sets = sets_of(args)
    from ..run.conventions import parse_camera
    try:
        camera = parse_camera(args.camera) if args.camera else None
    except ValueError as e:
        raise _usage(str(e)) from None
    from ..run.render import render, save_image
    effect = load_effect(args, args.file)
    try:
        image = render(effect, args.technique, args.pass_, size, args.mesh, sets, args.backend, args.dtype,
                       camera=camera)
    except ValueError as e:  # a shader input/uniform the defaults could not provide
        raise _usage(str(e)) from None
    try:
        save_image(image, args.output)
    except OSError as e:
        raise _usage(f"cannot write {args.output}: {e.strerror or e}") from None
    from ..run.conventions import Camera
    eye = ", ".join(f"{c:g}" for c in (camera or Camera()).eye_world)
    where = "" if args.mesh == "quad" else f", camera eye ({eye})"
    print(f"wrote {args.output} ({size[0]}x{size[1]}, {args.mesh}{where})")
    return 0


def _compare(args) -> int:
    """--compare: NumPy against GL, the difference and its scale in one PNG (bench.plots.compare_image); -o, if
    given, gets the --backend image. Exit 0 (the difference is a picture and a number, not a verdict)."""
    from .common import check_output_path, load_effect, require_extra, sets_of
    if not args.compare.lower().endswith(".png"):
        raise _usage(f"--compare {args.compare!r} must end in .png")
    if args.output is not None and not args.output.lower().endswith((".png", ".npy")):
        raise _usage(f"output {args.output!r} must end in .png or .npy")
    require_extra("image", "--compare")
    require_extra("gl", "--compare")
    check_output_path(args.compare, "--compare")
    check_output_path(args.output, "--output")
    size = parse_size(args.size)
    sets = sets_of(args)
    from ..bench.plots import compare_image
    from ..run.render import render, save_image
    effect = load_effect(args, args.file)
    try:  # VPOS counted from the bottom on both, as GL does
        images = {b: render(effect, args.technique, args.pass_, size, args.mesh, sets, b, args.dtype,
                            vpos_origin="lower-left") for b in ("numpy", "gl")}
    except ValueError as e:
        raise _usage(str(e)) from None
    try:
        shown = compare_image(images["numpy"], images["gl"], args.compare)
        if args.output is not None:
            save_image(images[args.backend], args.output)
    except OSError as e:
        raise _usage(f"cannot write: {e.strerror or e}") from None
    print(f"largest difference NumPy - GL: {shown['largest']:.3g} (written to {args.compare})")
    return 0
