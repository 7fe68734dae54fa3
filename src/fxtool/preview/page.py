"""Builds the preview page: the effect's passes as 300es and 100es GLSL with their reflection, the scene's uniform
bindings (run/conventions.py), widgets from annotations, meshes, textures and render targets, as JSON inlined
into page.html next to the viewer (viewer_*.js; package data; no network access, no third-party code)."""
from __future__ import annotations

import base64
import json
import os
from importlib import resources

from ..diagnostics import FxError, SourceCache, render as render_diagnostic

TARGETS = ("300es", "100es")  # WebGL 2, then WebGL 1
# textures a browser decodes itself (a data: URL); anything else (DDS, TGA) gets the generated checker
BROWSER_IMAGES = {".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".gif": "image/gif",
                  ".bmp": "image/bmp", ".webp": "image/webp"}


def _b64(array, dtype) -> str:
    import numpy as np
    return base64.b64encode(np.ascontiguousarray(np.asarray(array, dtype)).tobytes()).decode("ascii")


def _jsonable(v):
    import numpy as np
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (tuple, list)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _diagnostic_text(e: FxError) -> str:
    cache = SourceCache()
    return "\n".join(render_diagnostic(d, cache, False) for d in e.diagnostics)


def _programs(effect, technique, pass_) -> dict:
    """{target: {vertex, fragment, reflection} or {error: the diagnostic}} for one pass."""
    from ..back.glsl import emit_pass
    out = {}
    for target in TARGETS:
        try:
            prog = emit_pass(effect, technique.name, pass_.name, target=target)
        except FxError as e:
            out[target] = {"error": _diagnostic_text(e)}
            continue
        out[target] = {"vertex": prog.vertex, "fragment": prog.fragment, "reflection": prog.reflection}
    return out


def _meshes(semantics: set) -> dict:
    """Every mesh with the attributes some pass reads (float32, base64) and its triangles (uint16)."""
    from ..run.render import MESHES, mesh_data
    out = {}
    for name in MESHES:
        attrs, tris = mesh_data(name)
        data = {}
        for sem in sorted(semantics):
            if sem in attrs:
                a = attrs[sem].reshape(len(attrs[sem]), -1)
                data[sem] = {"size": a.shape[1], "data": _b64(a, "<f4")}
        out[name] = {"attributes": data, "count": len(attrs["POSITION0"]), "indices": _b64(tris.ravel(), "<u2")}
    return out


def _ui(g) -> dict:
    """FX Composer's (UIName, UIWidget, UIMin, UIMax, UIStep) and DXSAS's (SasUiLabel, SasUiControl, SasUiMin,
    SasUiMax, SasUiSteps, SasUiVisible) annotations, lower-cased."""
    return {a.name.lower(): a.value for a in g.annotations}


def _number(v, default=None):
    try:
        return float(v)
    except (TypeError, ValueError):
        return default


def widget(g, value) -> dict | None:
    """The widget of a uniform: slider, color, checkbox, list, or numbers (one box per component); None when its
    annotations hide it (UIWidget "None", SasUiVisible false)."""
    from ..ir.types import NumericType
    t = g.type
    if not isinstance(t, NumericType) or t.is_matrix:
        return None
    ann = _ui(g)
    kind = str(ann.get("uiwidget", ann.get("sasuicontrol", ""))).strip().lower()
    if kind == "none" or ann.get("sasuivisible") is False:
        return None
    out = {"name": g.name, "label": str(ann.get("uiname", ann.get("sasuilabel", g.name))),
           "components": t.components, "base": t.base, "value": value}
    items = ann.get("uilist", ann.get("uiitems"))
    if isinstance(items, str) and t.components == 1 and t.base in ("int", "uint", "float"):
        out.update(kind="list", items=[s.strip() for s in items.split(";") if s.strip()])
    elif t.base == "bool" and t.components == 1:
        out["kind"] = "checkbox"
    elif kind in ("color", "colorpicker") and t.components in (3, 4):
        out["kind"] = "color"
    else:
        lo = _number(ann.get("uimin", ann.get("sasuimin")))
        hi = _number(ann.get("uimax", ann.get("sasuimax")))
        step = _number(ann.get("uistep", ann.get("uistepsize")))
        if step is None and _number(ann.get("sasuisteps")) and lo is not None and hi is not None:
            step = (hi - lo) / _number(ann.get("sasuisteps"))
        if lo is not None and hi is not None and hi > lo:
            out.update(kind="slider", min=lo, max=hi,
                       step=step or (1 if t.base in ("int", "uint") else (hi - lo) / 100))
        else:
            out["kind"] = "numbers"
    return out


def _textures(effect, base_dir: str) -> tuple[dict, dict, list]:
    """(sampler textures, render targets, notes): each sampler's texture as RGBA8 (the generated checker, as
    render uses it) or, for a ResourceName file next to the effect that a browser decodes, that file; the
    RENDERCOLORTARGET / RENDERDEPTHSTENCILTARGET textures with their size (ViewPortRatio or Dimensions)."""
    import numpy as np

    from ..ir.types import SamplerType, TextureType
    from ..run.render import default_textures
    samplers, targets, notes = {}, {}, []
    for g in effect.globals:
        if isinstance(g.type, TextureType) and g.semantic is not None and \
                g.semantic.name.upper() in ("RENDERCOLORTARGET", "RENDERDEPTHSTENCILTARGET"):
            ann = _ui(g)
            targets[g.name] = {"depth": g.semantic.name.upper() == "RENDERDEPTHSTENCILTARGET",
                               "ratio": _jsonable(ann.get("viewportratio", (1.0, 1.0))),
                               "dimensions": _jsonable(ann.get("dimensions")), "format": ann.get("format")}
    for name, img in default_textures(effect).items():
        g = effect.global_(name)
        tex = g.texture if isinstance(g.type, SamplerType) else None
        entry = {"dim": g.type.dim, "texture": tex.name if tex is not None else None}
        resource = _ui(tex).get("resourcename") if tex is not None else None
        if isinstance(resource, str) and resource:
            path = os.path.join(base_dir, resource)
            mime = BROWSER_IMAGES.get(os.path.splitext(resource)[1].lower())
            if mime and g.type.dim == "2D" and os.path.isfile(path):
                with open(path, "rb") as f:
                    entry["url"] = f"data:{mime};base64," + base64.b64encode(f.read()).decode("ascii")
                entry["source"] = resource
            else:
                why = "not found next to the effect" if not os.path.isfile(path) else "not a format a browser reads"
                notes.append(f"texture {tex.name}: {resource} {why}; drawn with the generated checker")
        rgba = np.clip(np.round(np.asarray(img) * 255), 0, 255).astype(np.uint8)
        shape = rgba.shape  # (W, 4) 1D, (H, W, 4) 2D, (D, H, W, 4) 3D, (6, S, S, 4) cube
        entry.update(width=shape[-2], height=shape[-3] if rgba.ndim >= 3 else 1,
                     depth=shape[0] if rgba.ndim == 4 else 1, rgba8=_b64(rgba, "u1"))
        samplers[name] = entry
    return samplers, targets, notes


def quantized_textures(effect) -> dict:
    """The default textures as the page uploads them (RGBA8), as floats: what `render` must be given to draw
    the same texels as the browser."""
    import numpy as np

    from ..run.render import default_textures
    return {k: np.clip(np.round(np.asarray(v) * 255), 0, 255) / 255.0 for k, v in default_textures(effect).items()}


def default_mesh(effect) -> str:
    """The full-screen quad for a post-processing effect (DXSAS `ScriptClass = "scene"` on its STANDARDSGLOBAL),
    else the sphere."""
    for g in effect.uniforms:
        if g.semantic is not None and g.semantic.name.upper() == "STANDARDSGLOBAL":
            if str(_ui(g).get("scriptclass", "")).strip().lower() == "scene":
                return "quad"
    return "sphere"


def page_data(effect, sets=None, size=(512, 512), camera=None, mesh=None, technique=None) -> dict:
    """Everything the page draws, as JSON-able data (see viewer_*.js for how each part is used)."""
    from ..proc.reflect import effect_to_dict
    from ..run.conventions import Camera, uniform_bindings
    from ..run.render import select_sets
    select_sets(effect, sets)
    reflected = effect_to_dict(effect)
    bindings = uniform_bindings(effect)
    techniques, semantics = [], set()
    for ti, t in enumerate(effect.techniques):
        passes = []
        for pi, p in enumerate(t.passes):
            programs = _programs(effect, t, p)
            for prog in programs.values():
                semantics |= {a["semantic"] for a in prog.get("reflection", {}).get("attributes", [])}
            passes.append({"name": p.name, "programs": programs,
                           "script": reflected["techniques"][ti]["passes"][pi].get("script")})
        techniques.append({"name": t.name, "passes": passes, "script": reflected["techniques"][ti].get("script")})
    values = {k: _jsonable(v) for k, v in (sets or {}).items()}
    widgets = []
    for g in effect.uniforms:
        if g.name in bindings and "value" not in bindings[g.name] and "light" not in bindings[g.name]:
            continue  # fed by the scene: camera, transforms, time, viewport
        default = reflected_default(reflected, g.name)
        if g.name in bindings:
            b = bindings[g.name]
            default = b["value_world"] if "light" in b else b["value"]
        w = widget(g, values.get(g.name, default))
        if w is not None:
            w["default"] = default
            widgets.append(w)
    samplers, targets, notes = _textures(effect, os.path.dirname(os.path.abspath(effect.filename)))
    return {
        "effect": os.path.basename(effect.filename), "size": list(size), "mesh": mesh or default_mesh(effect),
        "camera": (camera or Camera()).as_json(), "bindings": bindings, "values": values, "widgets": widgets,
        # NORMAL0 and TEXCOORD0 also for the scene that ScriptExternal draws
        "meshes": _meshes(semantics | {"POSITION0", "NORMAL0", "TEXCOORD0"}),
        "textures": samplers, "render_targets": targets,
        "techniques": techniques, "technique": technique, "script": reflected.get("script"), "notes": notes,
    }


def reflected_default(reflected: dict, name: str):
    """A uniform's initial value as the reflection lists it (None when it has none or a computed one)."""
    for u in reflected["uniforms"]:
        if u["name"] == name:
            d = u.get("default")
            return None if isinstance(d, dict) else d
    return None


# the viewer, in parts that run as the body of one function (they share its variables), in this order
VIEWER_PARTS = ("viewer_scene.js", "viewer_gl.js", "viewer_draw.js", "viewer_ui.js")
VIEWER_HEADER = ("// fxtool preview viewer: draws an effect's passes from fxtool's GLSL ES output and reflection\n"
                 "// with WebGL 2 (300es), else WebGL 1 (100es). Hand-written for fxtool (MIT, as fxtool). The scene\n"
                 "// (camera, light and semantic bindings) mirrors src/fxtool/run/conventions.py: the page draws\n"
                 "// what `fxtool render` draws.\n\"use strict\";\n(function () {\n")


def build_page(data: dict, reload_url: str | None = None) -> str:
    """The HTML page: page.html with the data and the viewer (viewer_*.js) inlined (`reload_url`: --serve's
    change poll)."""
    here = resources.files(__package__)
    html = here.joinpath("page.html").read_text(encoding="utf-8")
    script = VIEWER_HEADER + "".join(here.joinpath(name).read_text(encoding="utf-8") for name in VIEWER_PARTS) \
        + "})();\n"
    blob = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = data["effect"].replace("&", "&amp;").replace("<", "&lt;")
    config = json.dumps({"reload_url": reload_url}).replace("</", "<\\/")
    return (html.replace("{{TITLE}}", title).replace("{{DATA}}", blob).replace("{{CONFIG}}", config)
            .replace("{{SCRIPT}}", script.replace("</script", "<\\/script")))
