"""Draws a technique pass (full-screen quad or lit unit sphere) with a small NumPy rasterizer, or in Mesa via GLSL.

Conventions (D3D9): clip space is row-vector `pos_object * object_to_clip`, NDC y up, z in [0, 1]; image row 0
is the top; VPOS is the integer pixel position (D3D9 pixel centres), origin top-left; TEXCOORD0 of the quad
is (0, 0) at the top-left corner. VS outputs are interpolated perspective-correctly.
"""
from __future__ import annotations

import numpy as np

from ..diagnostics import Span, error
from ..codes import E_RENDER
from .conventions import (CONVENTION_NAMES, DEFAULT_EYE_WORLD, DEFAULT_LIGHT_POS_WORLD, Camera,  # noqa: F401
                          look_at_lh, perspective_fov_lh, standard_matrices, uniform_values)

EYE_POS_WORLD = np.array(DEFAULT_EYE_WORLD)
LIGHT_POS_WORLD = np.array(DEFAULT_LIGHT_POS_WORLD)


# --------------------------------------------------------------------------- meshes (D3D, left-handed)
def sphere_mesh(stacks=32, slices=48):
    """Unit sphere: POSITION0 (w = 1), NORMAL0, TEXCOORD0, TANGENT0, BINORMAL0, and triangle indices."""
    th = np.linspace(0, np.pi, stacks + 1)
    ph = np.linspace(0, 2 * np.pi, slices + 1)
    t, p = np.meshgrid(th, ph, indexing="ij")
    normal = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)], -1).reshape(-1, 3)
    uv = np.stack([p / (2 * np.pi), t / np.pi], -1).reshape(-1, 2)
    tangent = np.stack([-np.sin(p), np.zeros_like(p), np.cos(p)], -1).reshape(-1, 3)
    binormal = np.cross(normal, tangent)
    idx = []
    for i in range(stacks):
        for j in range(slices):
            a, b = i * (slices + 1) + j, (i + 1) * (slices + 1) + j
            idx += [(a, a + 1, b), (a + 1, b + 1, b)]
    pos = np.concatenate([normal, np.ones((len(normal), 1))], 1)
    attrs = {"POSITION0": pos, "NORMAL0": normal, "TEXCOORD0": uv, "TANGENT0": tangent, "BINORMAL0": binormal}
    return with_defaults(attrs), np.array(idx, np.int64)


def with_defaults(attrs):
    """Vertex colour white, and skinning inputs that bind every vertex fully to bone 0; BLENDWEIGHT0..3 are the
    identity's registers, so a matrix read from them (`float4x4 world : BLENDWEIGHT`, instancing) is the identity."""
    n = len(attrs["POSITION0"])
    attrs.setdefault("COLOR0", np.ones((n, 4)))
    for k in range(4):
        attrs.setdefault(f"BLENDWEIGHT{k}", np.tile(np.eye(4)[k], (n, 1)))
    attrs.setdefault("BLENDINDICES0", np.zeros((n, 4)))
    attrs.setdefault("PSIZE0", np.ones(n))
    return attrs


def cube_mesh():
    """Unit cube (corners at +-1), four vertices per face so that each face has its own normal and UVs."""
    pos, normal, uv, tangent, idx = [], [], [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(n, u)
            base = len(pos)
            for du, dv in ((-1, -1), (1, -1), (-1, 1), (1, 1)):
                pos.append(n + du * u + dv * v)
                normal.append(n)
                uv.append(((du + 1) / 2, (1 - dv) / 2))
                tangent.append(u)
            # clockwise seen from outside (D3D's front faces)
            idx += [(base, base + 1, base + 2), (base + 1, base + 3, base + 2)]
    pos, normal = np.array(pos), np.array(normal)
    attrs = {"POSITION0": np.concatenate([pos, np.ones((len(pos), 1))], 1), "NORMAL0": normal,
             "TEXCOORD0": np.array(uv), "TANGENT0": np.array(tangent),
             "BINORMAL0": np.cross(normal, np.array(tangent))}
    return with_defaults(attrs), np.array(idx, np.int64)


def plane_mesh():
    """A 2 x 2 ground plane at y = 0 facing +y, UV (0, 0) at its far-left corner seen from the default camera."""
    pos = np.array([[1, 0, -1, 1], [-1, 0, -1, 1], [1, 0, 1, 1], [-1, 0, 1, 1]], np.float64)
    uv = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], np.float64)
    attrs = {"POSITION0": pos, "NORMAL0": np.tile([0.0, 1.0, 0.0], (4, 1)), "TEXCOORD0": uv,
             "TANGENT0": np.tile([-1.0, 0, 0], (4, 1)), "BINORMAL0": np.tile([0.0, 0, 1], (4, 1))}
    return with_defaults(attrs), np.array([(0, 1, 2), (1, 3, 2)], np.int64)


MESHES = ("sphere", "cube", "plane", "quad")


def mesh_data(mesh):
    """(attributes, triangles) of a mesh by name (MESHES)."""
    return {"sphere": sphere_mesh, "cube": cube_mesh, "plane": plane_mesh, "quad": quad_mesh}[mesh]()


def quad_mesh():
    pos = np.array([[-1, 1, 0, 1], [1, 1, 0, 1], [-1, -1, 0, 1], [1, -1, 0, 1]], np.float64)
    uv = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], np.float64)
    normal = np.tile([0.0, 0.0, -1.0], (4, 1))
    attrs = {"POSITION0": pos, "NORMAL0": normal, "TEXCOORD0": uv, "TANGENT0": np.tile([1.0, 0, 0], (4, 1)),
             "BINORMAL0": np.tile([0.0, 1, 0], (4, 1))}
    return with_defaults(attrs), np.array([(0, 1, 2), (1, 3, 2)], np.int64)


# --------------------------------------------------------------------------- default uniforms
def default_uniforms(effect, mesh="sphere", width=256, height=256, camera=None, time=0.0):
    """Values for the uniforms the scene feeds (run/conventions.py): transforms by semantic or name, camera and
    lights, TIME, VIEWPORTPIXELSIZE, and defaults for uniforms with no initializer (colour widgets white,
    UIMin/UIMax midpoints); the rest are left to the shader's own initializers."""
    return uniform_values(effect, mesh, width, height, camera, time)


def default_textures(effect, size=64):
    """A checkerboard for every 2D/3D sampler (its first row for 1D), coloured faces for cube samplers, by sampler
    name."""
    from ..ir.types import SamplerType
    out = {}
    yy, xx = np.mgrid[0:size, 0:size]
    check = (((xx // 8) + (yy // 8)) % 2).astype(np.float64)
    tex2d = np.stack([0.25 + 0.75 * check, 0.25 + 0.5 * check, 0.3 + 0.2 * check, np.ones_like(check)], -1)
    faces = np.array([[1, .3, .3, 1], [.3, 1, 1, 1], [.3, 1, .3, 1], [1, .3, 1, 1], [.3, .3, 1, 1], [1, 1, .3, 1]])
    for g in effect.globals:
        if isinstance(g.type, SamplerType):
            if g.type.dim == "CUBE":
                out[g.name] = np.broadcast_to(faces[:, None, None, :], (6, size, size, 4)).copy()
            elif g.type.dim == "3D":
                out[g.name] = np.broadcast_to(tex2d, (4,) + tex2d.shape).copy()
            elif g.type.dim == "1D":
                out[g.name] = tex2d[0].copy()
            else:
                out[g.name] = tex2d
    return out


# --------------------------------------------------------------------------- rasterizer
def screen_coords(pos_clip, width, height):
    """Window x, y (D3D: y grows downward, pixel centres at +0.5) and NDC of clip-space positions."""
    w = pos_clip[:, 3]
    safe_w = np.where(np.abs(w) < 1e-12, 1e-12, w)
    ndc = pos_clip[:, :3] / safe_w[:, None]
    return (ndc[:, 0] + 1) * 0.5 * width, (1 - ndc[:, 1]) * 0.5 * height, ndc


def rasterize(pos_clip, tris, width, height, fragments=None):
    """Z-buffered coverage (D3D: 0 <= z <= 1): per pixel the index of the nearest triangle, -1 for none.
    With a list as `fragments`, every covered (x, y, triangle) is also appended to it, hidden or not."""
    w = pos_clip[:, 3]
    sx, sy, ndc = screen_coords(pos_clip, width, height)
    zbuf = np.full((height, width), np.inf)
    tri_id = np.full((height, width), -1, np.int64)
    for t, (a, b, c) in enumerate(tris):
        if min(w[a], w[b], w[c]) <= 1e-9:  # reaches behind the eye: the part in front, as a clipping GPU draws it
            _rasterize_homogeneous(t, pos_clip[[a, b, c]], width, height, zbuf, tri_id, fragments)
            continue
        xa, xb, xc, ya, yb, yc = sx[a], sx[b], sx[c], sy[a], sy[b], sy[c]
        area = (xb - xa) * (yc - ya) - (xc - xa) * (yb - ya)
        if abs(area) < 1e-12:
            continue
        x0, x1 = int(max(np.floor(min(xa, xb, xc)), 0)), int(min(np.ceil(max(xa, xb, xc)), width))
        y0, y1 = int(max(np.floor(min(ya, yb, yc)), 0)), int(min(np.ceil(max(ya, yb, yc)), height))
        if x0 >= x1 or y0 >= y1:
            continue
        py, px = np.mgrid[y0:y1, x0:x1] + 0.5
        l0 = ((xb - px) * (yc - py) - (xc - px) * (yb - py)) / area
        l1 = ((xc - px) * (ya - py) - (xa - px) * (yc - py)) / area
        l2 = 1 - l0 - l1
        inside = (l0 >= 0) & (l1 >= 0) & (l2 >= 0)
        z = l0 * ndc[a, 2] + l1 * ndc[b, 2] + l2 * ndc[c, 2]
        zb = zbuf[y0:y1, x0:x1]
        if fragments is not None:
            fy, fx = np.nonzero(inside & (z >= 0) & (z <= 1))
            fragments.append((fx + x0, fy + y0, np.full(len(fx), t)))
        win = inside & (z < zb) & (z >= 0) & (z <= 1)
        if not win.any():
            continue
        zb[win] = z[win]
        tri_id[y0:y1, x0:x1][win] = t
    return tri_id


def homogeneous_barycentrics(corners_clip, px, py, width, height):
    """Perspective-correct barycentrics (..., 3) at window positions px, py of a triangle given in clip space
    ((3, 4): x, y, z, w), and the clip w there; without dividing by a vertex's w, so a vertex behind the eye
    (w <= 0, at infinity when 0) is no special case (Olano and Greer's 2D homogeneous rasterization). A point
    with w > 0 and every barycentric >= 0 is on the part of the triangle in front of the eye."""
    ndc = np.stack([2 * px / width - 1, 1 - 2 * py / height, np.ones_like(px)], -1)
    v = corners_clip[:, [0, 1, 3]]
    e = np.stack([ndc @ np.cross(v[1], v[2]), ndc @ np.cross(v[2], v[0]), ndc @ np.cross(v[0], v[1])], -1)
    det = v[0] @ np.cross(v[1], v[2])
    total = e.sum(-1) / (det if abs(det) > 1e-300 else 1e-300)
    with np.errstate(divide="ignore", invalid="ignore"):
        return e / e.sum(-1, keepdims=True), 1.0 / total


def _rasterize_homogeneous(t, corners_clip, width, height, zbuf, tri_id, fragments):
    """rasterize's triangle t that reaches behind the eye: every pixel where it is in front and in depth range."""
    py, px = np.mgrid[0:height, 0:width] + 0.5
    bary, w = homogeneous_barycentrics(corners_clip, px, py, width, height)
    with np.errstate(invalid="ignore"):
        z = (bary @ corners_clip[:, 2]) / w
        inside = (w > 1e-9) & (bary >= 0).all(-1) & (z >= 0) & (z <= 1)
    if fragments is not None:
        fy, fx = np.nonzero(inside)
        fragments.append((fx, fy, np.full(len(fx), t)))
    win = inside & (z < zbuf)
    zbuf[win] = z[win]
    tri_id[win] = t


def quad_lanes(tri_id, pos_clip, tris, width, height):
    """The pixel-shader lanes of a draw, as a GPU runs them: each triangle's 2x2 pixel quads with a pixel the
    triangle covers (and wins the depth test for) run whole, lanes in the order (x, y), (x+1, y), (x, y+1),
    (x+1, y+1); a lane whose pixel is not that triangle's is a helper on it (its barycentrics extrapolate), so
    ddx/ddy difference one triangle's values, as in D3D9 and GL, never two triangles' (a quad on an edge runs once
    per triangle). Returns lane x, y, triangle, screen barycentrics, front-facing flag and the covered mask."""
    qy, qx = np.nonzero(tri_id >= 0)
    return fragment_lanes([(qx, qy, tri_id[qy, qx])], pos_clip, tris, width, height)


def fragment_lanes(fragments, pos_clip, tris, width, height):
    """Like quad_lanes, for every fragment of every triangle (hidden ones too): quads are per triangle."""
    fx, fy, ft = (np.concatenate(parts) for parts in zip(*fragments))
    qw, qh = (width + 1) // 2, (height + 1) // 2
    keys = np.unique((ft * qh + fy // 2) * qw + fx // 2)
    lane_tri = np.repeat(keys // (qh * qw), 4)
    q = keys % (qh * qw)
    lane_x = (((q % qw) * 2)[:, None] + np.array([0, 1, 0, 1])).ravel()
    lane_y = (((q // qw) * 2)[:, None] + np.array([0, 0, 1, 1])).ravel()
    code = lambda t, x, y: (t * (height + 1) + y) * (width + 1) + x  # noqa: E731
    covered = np.isin(code(lane_tri, lane_x, lane_y), code(ft, fx, fy))
    return (lane_x, lane_y, lane_tri, *_lane_barycentrics(lane_x, lane_y, lane_tri, pos_clip, tris, width, height),
            covered)


def _lane_barycentrics(lane_x, lane_y, lane_tri, pos_clip, tris, width, height):
    """Screen barycentrics of each lane's pixel centre in its triangle, and whether that triangle faces front
    (clockwise on screen with y down, as D3D9 decides). For a triangle that reaches behind the eye the
    perspective-correct ones (homogeneous_barycentrics) times each vertex's w, which `interpolate` undoes."""
    sx, sy, _ = screen_coords(pos_clip, width, height)
    a, b, c = tris[lane_tri].T
    px, py = lane_x + 0.5, lane_y + 0.5
    area = (sx[b] - sx[a]) * (sy[c] - sy[a]) - (sx[c] - sx[a]) * (sy[b] - sy[a])
    with np.errstate(divide="ignore", invalid="ignore"):
        l0 = ((sx[b] - px) * (sy[c] - py) - (sx[c] - px) * (sy[b] - py)) / area
        l1 = ((sx[c] - px) * (sy[a] - py) - (sx[a] - px) * (sy[c] - py)) / area
    bary, front = np.stack([l0, l1, 1 - l0 - l1], -1), area > 0
    w = pos_clip[:, 3]
    behind = np.nonzero(np.minimum(np.minimum(w[a], w[b]), w[c]) <= 1e-9)[0]
    for t in np.unique(lane_tri[behind]):
        lanes = behind[lane_tri[behind] == t]
        corners = pos_clip[tris[t]]
        h, _ = homogeneous_barycentrics(corners, px[lanes], py[lanes], width, height)
        bary[lanes] = h * np.where(np.abs(corners[:, 3]) < 1e-12, 1e-12, corners[:, 3])
        v = corners[:, [0, 1, 3]]
        front[lanes] = v[0] @ np.cross(v[1], v[2]) < 0  # the sign area > 0 has when every w > 0 (y down)
    return bary, front


def interpolate(values, tris, lane_tri, bary, inv_w):
    """Perspective-correct interpolation of per-vertex values at each lane: (lanes, k)."""
    t = tris[lane_tri]
    b = bary * inv_w[t]
    b /= b.sum(-1, keepdims=True)
    v = values.reshape(len(values), -1)
    return np.einsum("nk,nkc->nc", b, v[t])


def _writes_depth(effect, ps) -> bool:
    """Does the pixel shader entry write DEPTH (return semantic, out parameter or output struct field)?"""
    fn = effect.function(ps.entry)
    if fn is None:
        return False
    sems = [fn.return_semantic] + [p.semantic for p in fn.params if p.direction != "in"]
    sems += [f.semantic for f in getattr(fn.return_type, "fields", [])]
    return any(s is not None and s.name == "DEPTH" for s in sems)


def d3d_columns(data, k: int):
    """The first `k` columns of per-vertex `data` ((N, c), or (N,) for a scalar), a missing one read as D3D9 reads
    an unwritten register component: (0, 0, 0, 1)."""
    if data.ndim == 1:
        data = data[:, None]
    c = data.shape[1]
    if c >= k:
        return data[:, :k]
    fill = np.array([0, 0, 0, 1], data.dtype)[c:k]
    return np.concatenate([data, np.broadcast_to(fill, (len(data), k - c))], 1)


def render_numpy(effect, shaders, mesh="sphere", size=(256, 256), uniforms=None, textures=None,
                 vpos_origin="upper-left", derivatives="coarse"):
    """(H, W, 4) float image of a pass's (vertex, pixel) shaders drawn by the NumPy rasterizer; background 0.
    `mesh`: a name of MESHES or (vertex arrays by semantic, (T, 3) triangle indices); `derivatives`: "coarse"
    (one ddx/ddy per 2x2 quad) or "fine" (per row / column, as Mesa's llvmpipe)."""
    width, height = size
    vs, ps = shaders
    attrs, tris = mesh if isinstance(mesh, tuple) else mesh_data(mesh)
    if vs is not None:
        vout = vs(attrs, uniforms, textures)
        if "POSITION0" not in vout:  # e.g. its position output has a semantic D3D9 does not know
            raise error(E_RENDER, "the vertex shader writes no POSITION (nothing to rasterize)",
                        Span(effect.filename, 1, 1))
        pos_clip = d3d_columns(np.asarray(vout["POSITION0"], np.float64), 4)  # a float3 one: w = 1, as GL's
        varyings = {k: v for k, v in vout.items() if k not in ("POSITION0", "discarded")}
    else:
        pos_clip = attrs["POSITION0"]
        varyings = dict(attrs)
    image = np.zeros((height, width, 4), np.float32)
    if ps is None:
        return image
    writes_depth = _writes_depth(effect, ps)
    fragments = [] if writes_depth else None
    tri_id = rasterize(pos_clip, tris, width, height, fragments)
    if not (tri_id >= 0).any():
        return image
    if writes_depth:  # the shader's DEPTH takes part in the depth test: shade every fragment, hidden or not
        xx, yy, lane_tri, bary, front, covered = fragment_lanes(fragments, pos_clip, tris, width, height)
    else:
        xx, yy, lane_tri, bary, front, covered = quad_lanes(tri_id, pos_clip, tris, width, height)
    count = len(xx)
    inv_w = 1.0 / np.where(np.abs(pos_clip[:, 3]) < 1e-12, 1e-12, pos_clip[:, 3])
    ins = {}
    for key, v in varyings.items():
        v = np.asarray(v, np.float64)
        ins[key] = interpolate(v, tris, lane_tri, bary, inv_w)
    # D3D9's VPOS counts rows from the top; "lower-left" gives the GLSL backend's documented convention
    vpos_y = yy if vpos_origin == "upper-left" else height - 1 - yy
    ins["VPOS0"] = np.stack([xx, vpos_y], -1).astype(np.float64)
    ins["VFACE0"] = np.where(front, 1.0, -1.0)
    ins.setdefault("POSITION0", np.stack([xx + 0.5, yy + 0.5, np.zeros(count), np.ones(count)], -1))
    out = ps(ins, uniforms, textures, quads="fine" if derivatives == "fine" else True)
    color = out.get("COLOR0")
    if color is None:
        raise error(E_RENDER, "the pixel shader writes no COLOR0", Span(effect.filename, 1, 1))
    color = np.asarray(color, np.float32)
    keep = covered & ~out["discarded"] if "discarded" in out else covered  # helper lanes write nothing
    if writes_depth:
        # D3D's default ZFunc LessEqual over the written depth (clamped to the viewport's [0, 1]); the
        # nearest fragment of each pixel wins, the earlier-drawn one on ties
        depth = np.clip(np.asarray(out["DEPTH0"], np.float64).reshape(-1), 0.0, 1.0)
        idx = np.nonzero(keep)[0]
        idx = idx[np.lexsort((idx, depth[idx], yy[idx] * width + xx[idx]))]
        first = np.ones(len(idx), bool)
        first[1:] = (yy[idx] * width + xx[idx])[1:] != (yy[idx] * width + xx[idx])[:-1]
        keep = np.zeros_like(keep)
        keep[idx[first]] = True
    image[yy[keep], xx[keep]] = color[keep]
    return image


def render_gl(effect, technique, pass_name, mesh="sphere", size=(256, 256), uniforms=None, textures=None,
              target="330"):
    """(H, W, 4) float image of a pass drawn by the GLSL backend in Mesa (moderngl, EGL), row 0 = top.
    Everything is fed through the reflection (fxtool.run.mesa), as an application would; Mesa's GL 3.3+
    context also compiles the 110, 120 and 100es targets."""
    import moderngl

    from ..back.glsl import emit_pass
    from . import mesa
    ctx = mesa.context()
    width, height = size
    prog_src = emit_pass(effect, technique, pass_name, target=target)
    refl = prog_src.reflection
    objects = []
    try:
        prog = ctx.program(vertex_shader=prog_src.vertex, fragment_shader=prog_src.fragment)
        objects.append(prog)
        attrs, tris = mesh_data(mesh)
        buffers = []
        for a in refl.get("attributes", []):
            if a["name"] not in prog:
                continue
            k = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4}.get(a["type"], 4)
            data = np.asarray(attrs.get(a["semantic"], np.zeros((len(attrs["POSITION0"]), k))), np.float32)
            data = np.ascontiguousarray(d3d_columns(data, k))
            buffers.append((ctx.buffer(data.tobytes()), f"{k}f", a["name"]))
        ibo = ctx.buffer(np.asarray(tris, np.int32).tobytes())
        objects += [b for b, _, _ in buffers] + [ibo]
        vao = ctx.vertex_array(prog, [(b, f, n) for b, f, n in buffers], index_buffer=ibo)
        objects.append(vao)
        mesa.upload_uniforms(prog, refl, dict(uniforms or {}))
        objects += mesa.bind_samplers(ctx, prog, refl, textures or {})
        fbo = ctx.framebuffer(color_attachments=[ctx.texture((width, height), 4, dtype="f4")],
                              depth_attachment=ctx.depth_texture((width, height)))
        objects += [fbo, *fbo.color_attachments, fbo.depth_attachment]
        fbo.use()
        fbo.clear(0, 0, 0, 0, depth=1.0)
        # the shared context may carry another draw's state: set everything this draw relies on
        ctx.disable(moderngl.BLEND | moderngl.CULL_FACE)
        ctx.front_face = "cw"  # D3D9's front faces, as the reflection's convention says
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<="  # D3D9's default ZFunc, LessEqual: a fragment at depth 1 passes the cleared 1.0
        vao.render(moderngl.TRIANGLES)
        data = np.frombuffer(fbo.color_attachments[0].read(), np.float32).reshape(height, width, 4)
        return data[::-1].copy()  # GL row 0 is the bottom
    except moderngl.Error as e:
        raise error(E_RENDER, f"GL draw failed: {str(e).strip()[:500]}",
                                  Span(effect.filename, 1, 1)) from None
    finally:
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.front_face = "ccw"
        for o in reversed(objects):
            o.release()


def save_image(image, path):
    import numpy as np

    from ..outfile import atomic_path
    with atomic_path(path, keep_mode=False) as tmp:
        if path.lower().endswith(".npy"):
            with open(tmp, "wb") as f:  # a file object: np.save would append ".npy" to a name
                np.save(f, image)
            return
        from PIL import Image
        rgba = (np.clip(np.nan_to_num(image, nan=0.0), 0, 1) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(rgba, "RGBA").save(tmp, format="PNG")


def select_sets(effect, sets) -> None:
    """--set as render and preview take it: what it means on glsl/reflect/numpy (it selects indexed shader arrays,
    the value must fit the uniform), but the value is uploaded at draw time; the entries' uniform parameters can
    be set too. FxError E0012 for a value that does not fit."""
    from ..proc.select import set_values
    params = {q.name for t in effect.techniques for ps in t.passes for b in (ps.vertex_shader, ps.pixel_shader)
              if b for q in b.function.params if "uniform" in q.storage and effect.global_(q.name) is None}
    set_values(effect, sets or {}, Span("<command line>", 1, 1), fold=False, also=params)


def render(effect, technique=None, pass_=None, size=(256, 256), mesh="sphere", sets=None, backend="numpy",
           dtype="float32", textures=None, vpos_origin="upper-left", target="330", camera=None,
           derivatives="coarse"):
    """Render a pass with defaults for unset uniforms and textures (`textures` replaces the default texture of
    the samplers it names); returns the (H, W, 4) float image. `vpos_origin="lower-left"` makes the NumPy
    backend's VPOS count rows from the bottom, as the GLSL backend's does (the D3D9 default is upper-left).
    `target`: the GLSL target drawn with backend="gl"; `camera`: a conventions.Camera (default: eye (0, 0, 3));
    `derivatives`: the NumPy rasterizer's (render_numpy)."""
    from ..back.numpy import find_pass
    p = find_pass(effect, technique, pass_)
    tech = next(t for t in effect.techniques if p in t.passes)
    select_sets(effect, sets)
    uniforms = default_uniforms(effect, mesh, *size, camera=camera)
    uniforms.update(sets or {})
    textures = {**default_textures(effect), **(textures or {})}
    if backend == "gl":
        return render_gl(effect, tech.name, p.name, mesh, size, uniforms, textures, target)
    from ..back.numpy import compile_pass
    shaders = compile_pass(effect, tech.name, p.name, dtype=dtype)
    return render_numpy(effect, shaders, mesh, size, uniforms, textures, vpos_origin, derivatives)
