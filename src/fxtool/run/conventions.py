"""Scene conventions shared by `fxtool render` and `fxtool preview`: the camera, lights from annotations, the
standard semantics and the default value of every other uniform.

The scene is D3D's (left-handed, row vectors): the default camera sits at eye (0, 0, +3) looking at the origin,
+y up, where FX Composer put it, so the FX Composer light defaults (`Object = "PointLight0"` at +z) light the
visible side. `uniform_bindings` says, as JSON-able data, where each uniform's value comes from; `evaluate`
turns a binding into a value for one camera and viewport. The preview page's script evaluates the same
bindings (preview/viewer_scene.js mirrors `standard_matrices`, viewer_gl.js `_light_value`).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

DEFAULT_EYE_WORLD = (0.0, 0.0, 3.0)
# a light above, right of and in front of the default camera (left-handed: seen from +z, +x is on the screen's
# left); the same light, relative to the camera, as before the camera moved from -z to +z
DEFAULT_LIGHT_POS_WORLD = (-2.0, 3.0, 4.0)
FOV_Y_DEGREES, Z_NEAR, Z_FAR = 45.0, 0.1, 100.0

# convention names (docs/design.md, the naming convention) -> semantic
CONVENTION_NAMES = {"object_to_world": "WORLD", "world_to_view": "VIEW", "view_to_clip": "PROJECTION",
                    "object_to_view": "WORLDVIEW", "world_to_clip": "VIEWPROJECTION",
                    "object_to_clip": "WORLDVIEWPROJECTION", "world_to_object": "WORLDINVERSE",
                    "view_to_world": "VIEWINVERSE", "clip_to_view": "PROJECTIONINVERSE",
                    "view_to_object": "WORLDVIEWINVERSE", "clip_to_world": "VIEWPROJECTIONINVERSE",
                    "clip_to_object": "WORLDVIEWPROJECTIONINVERSE"}
BASE_MATRICES = ("WORLD", "VIEW", "PROJECTION", "WORLDVIEW", "VIEWPROJECTION", "WORLDVIEWPROJECTION")
MATRIX_SEMANTICS = tuple(b + s for b in BASE_MATRICES for s in ("", "INVERSE", "TRANSPOSE", "INVERSETRANSPOSE"))
_LIGHT_OBJECT = re.compile(r"(point|directional|spot)?light\d*$", re.I)


# --------------------------------------------------------------------------- camera
def look_at_lh(eye, at, up=(0.0, 1.0, 0.0)):
    """world_to_view for the row-vector convention (D3DXMatrixLookAtLH)."""
    eye, at, up = (np.asarray(x, np.float64) for x in (eye, at, up))
    z = at - eye
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    m[3, :3] = [-x @ eye, -y @ eye, -z @ eye]
    return m


def perspective_fov_lh(fov_y, aspect, zn, zf):
    """view_to_clip (D3DXMatrixPerspectiveFovLH): z in [0, w]."""
    ys = 1.0 / np.tan(fov_y / 2)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = ys / aspect, ys
    m[2, 2], m[2, 3] = zf / (zf - zn), 1.0
    m[3, 2] = -zn * zf / (zf - zn)
    return m


@dataclass(frozen=True)
class Camera:
    """A camera looking from `eye_world` at `at_world`, +y up."""
    eye_world: tuple = DEFAULT_EYE_WORLD
    at_world: tuple = (0.0, 0.0, 0.0)

    @classmethod
    def orbit(cls, yaw_degrees: float, pitch_degrees: float, distance: float) -> "Camera":
        """On a sphere around the origin: yaw turns about +y (0 = on +z, 90 = on +x), pitch raises it."""
        yaw, pitch = math.radians(yaw_degrees), math.radians(pitch_degrees)
        eye = (distance * math.sin(yaw) * math.cos(pitch), distance * math.sin(pitch),
               distance * math.cos(yaw) * math.cos(pitch))
        return cls(tuple(float(c) for c in eye))

    def world_to_view(self):
        return look_at_lh(self.eye_world, self.at_world)

    def as_json(self) -> dict:
        return {"eye_world": list(self.eye_world), "at_world": list(self.at_world),
                "fov_y_degrees": FOV_Y_DEGREES, "z_near": Z_NEAR, "z_far": Z_FAR}


def parse_camera(text: str) -> Camera:
    """`--camera`: `YAW,PITCH,DISTANCE` (orbit, degrees) or `eye=X,Y,Z` (looking at the origin); ValueError
    with the reason otherwise."""
    body = text.strip()
    is_eye = body.lower().startswith("eye=")
    parts = (body[4:] if is_eye else body).split(",")
    try:
        nums = [float(p) for p in parts]
    except ValueError:
        nums = []
    if len(nums) != 3 or not all(math.isfinite(n) for n in nums):
        raise ValueError(f"invalid --camera {text!r} (expected YAW,PITCH,DISTANCE in degrees, e.g. 30,20,3, "
                         f"or eye=X,Y,Z)")
    cam = Camera(tuple(nums)) if is_eye else Camera.orbit(*nums)
    if np.linalg.norm(np.subtract(cam.eye_world, cam.at_world)) < 1e-6:
        raise ValueError(f"invalid --camera {text!r}: the eye is at the origin it looks at")
    if np.linalg.norm(np.cross((0.0, 1.0, 0.0), np.subtract(cam.at_world, cam.eye_world))) < 1e-9:
        raise ValueError(f"invalid --camera {text!r}: looking straight up or down (+y is the camera's up)")
    return cam


def standard_matrices(mesh, width, height, camera=None):
    """{semantic: matrix} for the standard transform semantics; the quad uses identities (clip = object)."""
    if mesh == "quad":
        world = view = proj = np.eye(4)
    else:
        world = np.eye(4)
        view = (camera or Camera()).world_to_view()
        proj = perspective_fov_lh(np.radians(FOV_Y_DEGREES), width / height, Z_NEAR, Z_FAR)
    m = {"WORLD": world, "VIEW": view, "PROJECTION": proj, "WORLDVIEW": world @ view,
         "VIEWPROJECTION": view @ proj, "WORLDVIEWPROJECTION": world @ view @ proj}
    for k in list(m):
        inv = np.linalg.inv(m[k])
        m[k + "INVERSE"] = inv
        m[k + "TRANSPOSE"] = m[k].T
        m[k + "INVERSETRANSPOSE"] = inv.T
    return m


# --------------------------------------------------------------------------- bindings
def _annotations(g) -> dict:
    return {a.name.lower(): a.value for a in g.annotations}


def light_of(g):
    """(object name, "point" | "directional" | "spot", space) for a parameter FX Composer binds to a light
    (`Object = "PointLight0"`, `Space = "World"`), else None. `Light0` without a kind is a point light unless the
    parameter is a direction (DIRECTION semantic, or Dir in its name)."""
    ann = _annotations(g)
    obj = ann.get("object")
    if not isinstance(obj, str) or not _LIGHT_OBJECT.match(obj.strip()):
        return None
    kind = (_LIGHT_OBJECT.match(obj.strip()).group(1) or "").lower()
    sem = g.semantic.name.upper() if g.semantic is not None else ""
    # the light's other parameters (colour, intensity, cone angles) carry the same Object: only its position or
    # direction is placed by the scene
    if sem not in ("POSITION", "DIRECTION") and not (not sem and re.search(r"pos|dir", g.name, re.I)):
        return None
    if "DIRECTION" in sem or (not sem and "dir" in g.name.lower() and "pos" not in g.name.lower()):
        kind = "directional"
    space = str(ann.get("space", "world")).strip().lower()
    return obj.strip(), kind or "point", space if space in ("world", "view", "object") else "world"


def uniform_bindings(effect) -> dict:
    """{uniform name: binding} for the uniforms the scene feeds: {"semantic": S} (a standard matrix),
    {"camera": "position"}, {"light": object, "kind", "space", "value_world"}, {"time": True},
    {"viewport": "pixel_size"}, or {"value": v} (a default for a uniform with no initializer). Uniforms with an
    initializer and no scene meaning are absent: their initializer is their value."""
    from ..back.glsl.effect import json_value
    from ..ir.types import ArrayType, NumericType
    from ..proc.constfold import static_value
    out = {}
    for g in effect.uniforms:
        t = g.type
        if not isinstance(t, (NumericType, ArrayType)):
            continue
        sem = g.semantic.name.upper() if g.semantic is not None else ""
        lname = g.name.lower()
        if isinstance(t, NumericType) and t.is_matrix:
            key = sem if sem in MATRIX_SEMANTICS else CONVENTION_NAMES.get(g.name)
            if key:
                out[g.name] = {"semantic": key}
            elif g.init is None:
                out[g.name] = {"value": np.eye(4)[:t.rows, :t.cols].tolist()}
            continue
        if isinstance(t, NumericType):
            n = t.components
            light = light_of(g)
            if light is not None and n >= 3:
                obj, kind, space = light
                init = json_value(static_value(g.init)) if g.init is not None else None
                if isinstance(init, list) and len(init) >= 3:
                    value = [float(c) for c in init[:3]]
                    if len(init) == 4 and init[3] == 0:  # "DirPos" lamps: w = 0 makes it a direction
                        kind = "directional"
                else:
                    p = np.asarray(DEFAULT_LIGHT_POS_WORLD)
                    value = (-p / np.linalg.norm(p)).tolist() if kind == "directional" else p.tolist()
                out[g.name] = {"light": obj, "kind": kind, "space": space, "value_world": value}
                continue
            if sem in ("CAMERAPOSITION", "VIEWPOSITION", "EYEPOSITION"):
                out[g.name] = {"camera": "position"}
                continue
            if sem == "TIME":
                out[g.name] = {"time": True}
                continue
            if sem in ("VIEWPORTPIXELSIZE", "VIEWPORTSIZE"):
                out[g.name] = {"viewport": "pixel_size"}
                continue
            if g.init is not None:
                continue
            ann = _annotations(g)
            is_color = "COLOR" in sem or "color" in lname or "colour" in lname or \
                str(ann.get("uiwidget", "")).lower() == "color"
            if is_color:
                v = [1.0] * n
            elif any(w in sem for w in ("CAMERA", "EYE", "VIEWPOS")) or "eye" in lname or "camera" in lname:
                out[g.name] = {"camera": "position"}
                continue
            elif "LIGHT" in sem or "light" in lname:
                p = np.asarray(DEFAULT_LIGHT_POS_WORLD)
                directional = "DIR" in sem or "dir" in lname
                out[g.name] = {"light": "default", "kind": "directional" if directional else "point",
                               "space": "world",
                               "value_world": (-p / np.linalg.norm(p) if directional else p).tolist()}
                continue
            elif "uimin" in ann and "uimax" in ann:
                try:
                    v = [(float(ann["uimin"]) + float(ann["uimax"])) / 2] * n
                except (TypeError, ValueError):
                    v = [0.0] * n
            else:
                v = [0.0] * n
            out[g.name] = {"value": v if n > 1 else v[0]}
            continue
        # arrays: matrices identity, the rest zeros (the shader indexes them; the values are a placeholder)
        elem = t.elem
        if isinstance(elem, NumericType) and g.init is None:
            shape = (elem.rows, elem.cols) if elem.is_matrix else (elem.cols,) if elem.is_vector else ()
            base = np.eye(4)[:elem.rows, :elem.cols] if elem.is_matrix else np.zeros(shape)
            out[g.name] = {"value": np.broadcast_to(base, (t.size,) + shape).tolist()}
    return out


def _light_value(binding, n, mats):
    """A light parameter's value in its `Space`: a position (w = 1) or a direction (w = 0), `n` components."""
    directional = binding["kind"] == "directional"
    v = np.append(np.asarray(binding["value_world"], np.float64), 0.0 if directional else 1.0)
    to_space = {"world": None, "view": "VIEW", "object": "WORLDINVERSE"}[binding["space"]]
    if to_space is not None:
        v = v @ mats[to_space]
    if directional and n == 4:
        v[3] = 0.0
    return v[:n]


def evaluate(binding: dict, n: int, mats: dict, camera, size, time: float = 0.0):
    """The value of one binding (`n`: the uniform's component count, 16 for a 4x4 matrix)."""
    if "semantic" in binding:
        return mats[binding["semantic"]]
    if "camera" in binding:
        return np.append(np.asarray(camera.eye_world, np.float64), 1.0)[:n]
    if "light" in binding:
        return _light_value(binding, n, mats)
    if "time" in binding:
        return np.full(n, time) if n > 1 else float(time)
    if "viewport" in binding:
        return np.array([size[0], size[1], 1.0 / size[0], 1.0 / size[1]])[:n] if n > 1 else float(size[0])
    v = binding["value"]
    return np.asarray(v, np.float64) if isinstance(v, list) else v


def uniform_values(effect, mesh="sphere", width=256, height=256, camera=None, time=0.0):
    """{uniform name: value} for the uniforms `uniform_bindings` names, for one camera and viewport."""
    from ..ir.types import NumericType
    camera = camera or Camera()
    mats = standard_matrices(mesh, width, height, camera)
    out = {}
    for name, b in uniform_bindings(effect).items():
        t = effect.global_(name).type
        n = t.components if isinstance(t, NumericType) else 0
        v = evaluate(b, n, mats, camera, (width, height), time)
        if isinstance(t, NumericType) and t.is_matrix:
            v = np.asarray(v)[:t.rows, :t.cols]
        out[name] = v
    return out
