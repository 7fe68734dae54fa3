"""Renders docs/img/oren_nayar.png: the Oren-Nayar sample at roughness 0, 0.5 and 1 next to Lambert (NumPy backend).

Run: PYTHONPATH=src python tools/make_readme_images.py [--size 192] [--backend numpy|gl]
"""
import argparse
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))

import fxtool  # noqa: E402
from fxtool.run.render import render  # noqa: E402

# Lambert with the same interface as samples/oren_nayar.fx (its vertex shader, the same uniforms).
LAMBERT_PS = r"""
float4 ps_lambert(ps_in input) : COLOR
{
   float3 normal = normalize(input.normal_world);
   float3 light = normalize(input.light_world);
   return float4(albedo * light_color * saturate(dot(normal, light)), 1);
}
technique lambert { pass p0 { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_lambert(); } }
"""
# from the upper left, grazing the right side: where the models differ most (seen from the default camera at +z,
# left-handed: +x is on the screen's left)
LIGHT = (6.0, 4.0, 3.0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=192)
    ap.add_argument("--backend", default="numpy", choices=("numpy", "gl"))
    ap.add_argument("-o", default=str(REPO / "docs" / "img" / "oren_nayar.png"))
    args = ap.parse_args(argv)
    from PIL import Image, ImageDraw
    path = REPO / "samples" / "oren_nayar.fx"
    effect = fxtool.load(path)
    lambert = fxtool.loads(path.read_text() + LAMBERT_PS, filename=str(path))
    size = (args.size, args.size)
    panels = []
    for r in (0.0, 0.5, 1.0):
        sets = {"roughness": r, "light_pos_world": LIGHT}
        panels.append((f"Oren-Nayar, roughness {r:g}", render(effect, size=size, sets=sets, backend=args.backend)))
    panels.append(("Lambert", render(lambert, "lambert", size=size, sets={"light_pos_world": LIGHT},
                                     backend=args.backend)))
    pad, label = 8, 18
    w = len(panels) * (args.size + pad) + pad
    h = args.size + 2 * pad + label
    sheet = Image.new("RGBA", (w, h), (32, 32, 36, 255))
    draw = ImageDraw.Draw(sheet)
    for i, (title, img) in enumerate(panels):
        rgba = (np.clip(np.nan_to_num(img), 0, 1) * 255 + 0.5).astype(np.uint8)
        x = pad + i * (args.size + pad)
        sheet.alpha_composite(Image.fromarray(rgba, "RGBA"), (x, pad))
        draw.text((x + 4, pad + args.size + 3), title, fill=(230, 230, 230, 255))
    Path(args.o).parent.mkdir(parents=True, exist_ok=True)
    sheet.save(args.o)
    print(f"wrote {args.o}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
