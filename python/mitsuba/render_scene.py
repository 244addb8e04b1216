#!/usr/bin/env python3
"""Cross-check penumbra's exact shadow regions with Mitsuba 3's ray tracer.

usage: render_scene.py SCENE.json RESULT.json --out DIR [--spp N] [--size W] [--variant V]
                       [--render-spp M]

SCENE.json is a penumbra scene (docs/scene-format.md), RESULT.json the output of
`penumbra shadows` (docs/shadows.md) for it. For every light L and every pixel centre q = (x, y, 0)
of a W x H grid over the result's window, N points are sampled on L's surface (the same stratified
Sobol set for every pixel, area-uniform on the triangulated convex hull; for a solid light only
the points whose face looks at q, i.e. the points of L that q can see when nothing else is there),
and a shadow ray q -> p is tested with Mitsuba's `Scene.ray_test` against a scene holding every
other object (occluders and the other lights, which are opaque for L), with `maxt` just short of
|p - q|. The visible fraction V_L(q) = unblocked / facing samples is 0 in the umbra and 1 in full
light. The irradiance E_L(q) = sum over unblocked samples of cos(q) |cos(p)| / r^2 * area / N
(radiance 1) is written as an image too.

The exact regions of every layer (each light, and "*": umbra where every light is in umbra, full
where every light is in full light) are rasterised at the same pixel centres (even-odd
point-in-polygon on the GeoJSON rings), and each pixel's Mitsuba class (0 -> umbra, 1 -> full,
otherwise penumbra) is compared with the exact one. Pixels within 2 pixel widths of a boundary
curve of the layer (the polylines of RESULT.json's "boundaries") may disagree because of the
finite sample count and the pixel raster; the summary counts disagreements away from them.

Written to DIR: mitsuba_visibility.png (grey = visible fraction of the combined layer: the mean
over lights), mitsuba_irradiance.png (total irradiance, scaled to the maximum),
penumbra_regions.png (exact regions of "*"), side_by_side.png (Mitsuba | exact | disagreements),
and, with --render-spp M > 0, mitsuba_render.png: a conventional path-traced image (Mitsuba's
`path` integrator, orthographic camera looking straight down at the window, occluders black,
lights area emitters, the plane a white diffuse rectangle) - occluders hide parts of the plane
in that view; with --perspective-spp M > 0, mitsuba_perspective.png: the same from a perspective
camera above and in front of the window (python/paper_figures.py uses it for Figures 4 and 5).
--summary FILE writes the pixel counts of every layer as JSON (pixels, agree, disagreements near
and away from boundaries, exact pixels per kind). Exit status: 0 when no pixel away from boundaries disagrees, 1 otherwise, 2 on
bad input.
"""

import argparse
import json
import os
import sys
from fractions import Fraction

import numpy as np

COLOURS = {"umbra": (32, 32, 48), "penumbra": (128, 128, 150), "full": (250, 245, 220)}
KINDS = ["umbra", "penumbra", "full"]  # class codes 0, 1, 2; -1 = on no polygon


class InputError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# Scene reading and convex hulls


def number(v, where):
    if isinstance(v, bool) or not isinstance(v, (int, float, str)):
        raise InputError(f"{where}: not a number: {v!r}")
    try:
        return float(Fraction(str(v).strip()))
    except (ValueError, ZeroDivisionError):
        raise InputError(f"{where}: not an exact number: {v!r}")


def read_mesh_vertices(path):
    """Vertices of an ASCII OBJ or OFF file (the convex hull is all that matters)."""
    with open(path) as f:
        text = f.read()
    if path.lower().endswith(".obj"):
        pts = []
        for line in text.splitlines():
            t = line.split()
            if len(t) >= 4 and t[0] == "v":
                w = float(t[4]) if len(t) > 4 else 1.0
                pts.append([float(Fraction(t[i])) / w for i in (1, 2, 3)])
        return pts
    toks = []
    for line in text.splitlines():
        line = line.split("#", 1)[0]
        toks.extend(line.split())
    if not toks or not toks[0].endswith("OFF"):
        raise InputError(f"{path}: not an ASCII OFF or OBJ file")
    header = toks[0]
    i = 1
    if header[:-3] and "n" in header[:-3].lower():
        i += 1  # nOFF: dimension
    nv = int(toks[i])
    i += 3
    stride = 3 + (3 if "N" in header else 0) + (4 if "C" in header else 0) + \
        (2 if "ST" in header else 0)
    pts = []
    for k in range(nv):
        pts.append([float(Fraction(toks[i + k * stride + j])) for j in range(3)])
    return pts


def default_plane(plane):
    want = {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0]}
    for key, val in plane.items():
        if key == "comment":
            continue
        if key not in want:
            return False
        if [number(c, "plane") for c in val] != [float(c) for c in want[key]]:
            return False
    return True


def hull(points):
    """Triangulated boundary of the convex hull: (vertices V, faces F, normals per face, flat)."""
    from scipy.spatial import ConvexHull

    P = np.asarray(points, dtype=np.float64)
    c = P.mean(axis=0)
    _, s, vt = np.linalg.svd(P - c)
    scale = max(s[0], 1e-300)
    if s[2] <= 1e-12 * scale:  # flat polygon: 2D hull in its plane, fan triangulation
        e1, e2, n = vt[0], vt[1], vt[2]
        Q = np.stack([(P - c) @ e1, (P - c) @ e2], axis=1)
        h = ConvexHull(Q)
        ring = h.vertices  # counter-clockwise in (e1, e2)
        V = P[ring]
        F = np.array([[0, k, k + 1] for k in range(1, len(ring) - 1)], dtype=np.int64)
        N = np.tile(n, (len(F), 1))
        return V, F, N, True
    h = ConvexHull(P)
    used = np.unique(h.simplices)
    remap = -np.ones(len(P), dtype=np.int64)
    remap[used] = np.arange(len(used))
    V = P[used]
    F = remap[h.simplices].copy()
    N = h.equations[:, :3].copy()
    for k in range(len(F)):  # orient every triangle counter-clockwise seen from outside
        a, b, cc = V[F[k]]
        if np.dot(np.cross(b - a, cc - a), N[k]) < 0:
            F[k] = F[k][[0, 2, 1]]
    return V, F, N, False


def read_scene(path):
    with open(path) as f:
        scene = json.load(f)
    if "plane" in scene and not default_plane(scene["plane"]):
        raise InputError(f"{path}: only the default receiving plane z = 0 is supported "
                         f"(plane {scene['plane']!r})")
    objects = []
    base = os.path.dirname(os.path.abspath(path))
    for k, o in enumerate(scene.get("objects", [])):
        name = o.get("name", f"#{k}")
        if "mesh" in o:
            mpath = os.path.join(base, o["mesh"])
            try:
                pts = read_mesh_vertices(mpath)
            except (OSError, InputError, ValueError, IndexError) as e:
                print(f"warning: object '{name}': mesh '{o['mesh']}' skipped ({e}); "
                      f"the comparison is then NOT valid for this scene", file=sys.stderr)
                continue
        else:
            pts = [[number(c, f"object '{name}'") for c in p] for p in o["vertices"]]
        V, F, N, flat = hull(pts)
        if V[:, 2].min() < 0:
            raise InputError(f"object '{name}' has a vertex below z = 0")
        # Objects resting on the plane (vertices at z = 0: docs/scene-format.md) are accepted: a
        # shadow ray from a point of the footprint starts on the object's bottom and leaves it
        # through another face, so Mitsuba finds it blocked, as the footprint rule says.
        objects.append({"name": name, "light": bool(o.get("light", False)),
                        "V": V, "F": F, "N": N, "flat": flat})
    if not any(o["light"] for o in objects):
        raise InputError(f"{path}: no light")
    return objects


# ----------------------------------------------------------------------------------------------
# Mitsuba


def mitsuba_mesh(mi, obj):
    m = mi.Mesh(obj["name"], len(obj["V"]), len(obj["F"]), has_vertex_normals=False,
                has_vertex_texcoords=False)
    p = mi.traverse(m)
    p["vertex_positions"] = mi.Float(obj["V"].astype(np.float32).ravel())
    p["faces"] = mi.UInt32(obj["F"].astype(np.uint32).ravel())
    p.update()
    return m


def points_on_light(obj, u):
    """Area-uniform points on the light's triangulated surface from uniform numbers u in [0, 1)^3.

    u has shape (..., 3); returns the points and their face normals (both of shape (..., 3)) and
    the light's total area. u[..., 0] picks the triangle (by area), u[..., 1:] the point in it."""
    V, F, N = obj["V"], obj["F"], obj["N"]
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    total = areas.sum()
    cdf = np.cumsum(areas) / total
    tri = np.minimum(np.searchsorted(cdf, u[..., 0], side="right"), len(F) - 1)
    s1 = np.sqrt(u[..., 1])
    w0, w1, w2 = 1 - s1, s1 * (1 - u[..., 2]), s1 * u[..., 2]
    P = w0[..., None] * a[tri] + w1[..., None] * b[tri] + w2[..., None] * c[tri]
    return P, N[tri], total


def light_samples(obj, n, seed):
    """n stratified area-uniform points on the light's surface, with their face normals."""
    from scipy.stats import qmc

    return points_on_light(obj, qmc.Sobol(d=3, scramble=True, seed=seed).random(n))


def shadow_terms(mi, blockers, q, P, Nrm, flat):
    """Per-sample terms of the irradiance estimator at the points q (m, 3) of the plane z = 0.

    P, Nrm: the light samples and their face normals, shape (S, 3) (the same for every q) or
    (m, S, 3) (a set per q). Returns (facing, unblocked, g), each of shape (m, S): facing = the
    sample's face looks at q (always true for a flat light, which emits from both sides),
    unblocked = facing and the shadow ray q -> p is not blocked by `blockers` (a Mitsuba scene, or
    None), g = cos(q) |cos(p)| / r^2 (the integrand of E = int cos dw over the light's area)."""
    m = len(q)
    if P.ndim == 2:
        P = np.broadcast_to(P, (m,) + P.shape)
        Nrm = np.broadcast_to(Nrm, (m,) + Nrm.shape)
    S = P.shape[1]
    d = P - q[:, None, :]  # (m, S, 3)
    r = np.linalg.norm(d, axis=2)
    cos_p = -np.einsum("msk,msk->ms", d, Nrm) / r
    facing = np.ones_like(r, dtype=bool) if flat else cos_p > 0
    idx = np.nonzero(facing.ravel())[0]
    o = np.repeat(q, S, axis=0)[idx]
    dirs = (d / r[:, :, None]).reshape(-1, 3)[idx]
    if blockers is None or len(idx) == 0:
        hit = np.zeros(len(idx), dtype=bool)
    else:
        ray = mi.Ray3f(mi.Point3f(o.T.astype(np.float32)), mi.Vector3f(dirs.T.astype(np.float32)))
        ray.maxt = mi.Float((r.ravel()[idx] * (1 - 1e-5)).astype(np.float32))
        hit = np.array(blockers.ray_test(ray), dtype=bool)
    unb = np.zeros(r.size, dtype=bool)
    unb[idx[~hit]] = True
    unb = unb.reshape(r.shape)
    g = (d[:, :, 2] / r) * np.abs(cos_p) / r ** 2
    return facing, unb, g


def visibility(mi, dr, blockers, P, Nrm, area, flat, qx, qy, batch_rays=1 << 21):
    """Visible fraction and irradiance of one light at the points (qx, qy, 0)."""
    M, S = len(qx), len(P)
    frac = np.zeros(M)
    irr = np.zeros(M)
    per = max(1, batch_rays // S)
    Pf = P.astype(np.float64)
    for start in range(0, M, per):
        sl = slice(start, min(M, start + per))
        q = np.stack([qx[sl], qy[sl], np.zeros(sl.stop - sl.start)], axis=1)
        facing, unb, g = shadow_terms(mi, blockers, q, Pf, Nrm, flat)
        nf = facing.sum(axis=1)
        frac[sl] = unb.sum(axis=1) / np.maximum(nf, 1)
        irr[sl] = (unb * g).sum(axis=1) * area / S
    return frac, irr


def blocker_scene(mi, objects, light):
    """A Mitsuba scene of every object but `light` (occluders and other lights), or None."""
    others = [o for o in objects if o is not light]
    if not others:
        return None
    sd = {"type": "scene"}
    for j, o in enumerate(others):
        sd[f"o{j}"] = mitsuba_mesh(mi, o)
    return mi.load_dict(sd)


def write_ply(fn, V, F):
    with open(fn, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(V)}\nproperty float x\n"
                f"property float y\nproperty float z\nelement face {len(F)}\n"
                f"property list uchar int vertex_indices\nend_header\n")
        for v in V:
            f.write(f"{float(v[0])!r} {float(v[1])!r} {float(v[2])!r}\n")
        for t in F:
            f.write(f"3 {t[0]} {t[1]} {t[2]}\n")


def path_render(mi, objects, window, W, H, spp, out):
    """Conventional render: orthographic camera above the scene looking down at the window.

    Uses the scalar_rgb variant (the LLVM JIT of this machine's drjit failed to compile the path
    integrator in llvm_ad_rgb)."""
    mi.set_variant("scalar_rgb")
    x0, y0, x1, y1 = window
    d = scene_dict(mi, objects, window, out, occluder_reflectance=0.05)
    ztop = max(o["V"][:, 2].max() for o in objects) + 1.0
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    d["sensor"] = {
        "type": "orthographic",
        "to_world": mi.ScalarTransform4f().look_at(origin=[cx, cy, ztop], target=[cx, cy, 0],
                                                    up=[0, 1, 0])
        @ mi.ScalarTransform4f().scale([(x1 - x0) / 2, (x1 - x0) / 2, 1]),
        "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "box"}},
        "sampler": {"type": "independent", "sample_count": spp},
    }
    img = mi.render(mi.load_dict(d))
    a = np.array(img)[:, :, 0]
    return a


def scene_dict(mi, objects, window, out, margin=1.01, occluder_reflectance=0.3):
    """The Mitsuba scene of path_render without its sensor: the plane z = 0 over the window (a
    white diffuse rectangle), occluders dark diffuse, lights unit-radiance area emitters (a flat
    light on both sides)."""
    x0, y0, x1, y1 = window
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    d = {"type": "scene", "integrator": {"type": "path", "max_depth": 3}}
    d["plane"] = {"type": "rectangle", "bsdf": {"type": "diffuse", "reflectance": {
        "type": "rgb", "value": [0.8, 0.8, 0.8]}},
        "to_world": mi.ScalarTransform4f().translate([cx, cy, 0])
        @ mi.ScalarTransform4f().scale([(x1 - x0) / 2 * margin, (y1 - y0) / 2 * margin, 1])}
    for k, o in enumerate(objects):
        fn = os.path.join(out, f"mesh_{k}.ply")
        write_ply(fn, o["V"], o["F"])
        e = {"type": "ply", "filename": fn, "face_normals": True}
        if o["light"]:
            e["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [1, 1, 1]}}
            e["bsdf"] = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0, 0, 0]}}
            if o["flat"]:  # area emitters emit on the front side only: add the flipped copy
                fn2 = os.path.join(out, f"mesh_{k}_back.ply")
                write_ply(fn2, o["V"], o["F"][:, [0, 2, 1]])
                d[f"obj{k}b"] = dict(e, filename=fn2)
        else:
            r = occluder_reflectance
            e["bsdf"] = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [r, r, r]}}
        d[f"obj{k}"] = e
    return d


def perspective_render(mi, objects, window, W, H, spp, out):
    """Path-traced image from a perspective camera above the plane, in front of the window's
    lower side and looking at its centre (the paper's Figures 4 and 5 used PBRT this way); the
    plane is drawn over three times the window so the shadows falling outside it still show."""
    mi.set_variant("scalar_rgb")
    x0, y0, x1, y1 = window
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    size = max(x1 - x0, y1 - y0)
    ztop = max(o["V"][:, 2].max() for o in objects)
    d = scene_dict(mi, objects, window, out, margin=3.0)
    eye = [cx, cy - 1.1 * size, max(1.2 * size, 1.3 * ztop)]
    d["sensor"] = {
        "type": "perspective", "fov": 45, "fov_axis": "x",
        "to_world": mi.ScalarTransform4f().look_at(origin=eye, target=[cx, cy, 0], up=[0, 0, 1]),
        "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "gaussian"}},
        "sampler": {"type": "independent", "sample_count": spp},
    }
    img = mi.render(mi.load_dict(d))
    return np.array(img)[:, :, 0]


# ----------------------------------------------------------------------------------------------
# Exact regions


def rings_contain(rings, x, y):
    """Even-odd point-in-polygon over all the given rings."""
    inside = np.zeros(len(x), dtype=bool)
    for ring in rings:
        R = np.asarray(ring, dtype=np.float64)
        ax, ay = R[:-1, 0], R[:-1, 1]
        bx, by = R[1:, 0], R[1:, 1]
        for k in range(len(ax)):
            cond = (ay[k] > y) != (by[k] > y)
            if not cond.any():
                continue
            t = (y[cond] - ay[k]) / (by[k] - ay[k])
            xc = ax[k] + t * (bx[k] - ax[k])
            sub = inside[cond]
            sub ^= x[cond] < xc
            inside[cond] = sub
    return inside


def classify_exact(result, layer, x, y):
    cls = -np.ones(len(x), dtype=np.int64)
    for g in result["regions"]:
        if g["light"] != layer:
            continue
        k = KINDS.index(g["kind"])
        rings = [ring for poly in g["geometry"]["coordinates"] for ring in poly]
        cls[rings_contain(rings, x, y)] = k
    return cls


def boundary_distance(result, layer, x, y, cap):
    """Distance (capped at cap) from each point to the layer's boundary polylines."""
    dist = np.full(len(x), cap)
    segs = []
    for b in result["boundaries"]:
        if b["light"] != layer:
            continue
        for c in b["curves"]:
            pl = np.asarray(c["polyline"], dtype=np.float64)
            if len(pl) >= 2:
                segs.append(np.concatenate([pl[:-1], pl[1:]], axis=1))
    if not segs:
        return dist
    S = np.concatenate(segs)
    for start in range(0, len(S), 64):
        s = S[start:start + 64]
        ax, ay, bx, by = s[:, 0:1], s[:, 1:2], s[:, 2:3], s[:, 3:4]
        vx, vy = bx - ax, by - ay
        L2 = np.maximum(vx * vx + vy * vy, 1e-300)
        t = np.clip(((x[None] - ax) * vx + (y[None] - ay) * vy) / L2, 0, 1)
        dx, dy = x[None] - (ax + t * vx), y[None] - (ay + t * vy)
        dist = np.minimum(dist, np.sqrt(dx * dx + dy * dy).min(axis=0))
    return dist


# ----------------------------------------------------------------------------------------------
# Images


def class_image(cls, H, W):
    img = np.zeros((H * W, 3), dtype=np.uint8)
    img[:] = (255, 0, 255)  # unclassified (on a boundary exactly): magenta
    for k, name in enumerate(KINDS):
        img[cls == k] = COLOURS[name]
    return img.reshape(H, W, 3)


def label(img_pil, text, y=2):
    from PIL import ImageDraw
    dr_ = ImageDraw.Draw(img_pil)
    dr_.text((4, y), text, fill=(255, 40, 40))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("result")
    ap.add_argument("--out", required=True)
    ap.add_argument("--spp", type=int, default=256, help="light samples per pixel and light")
    ap.add_argument("--size", type=int, default=256, help="image width in pixels")
    ap.add_argument("--variant", default=None, help="Mitsuba variant (default llvm_ad_rgb, "
                    "else scalar_rgb)")
    ap.add_argument("--render-spp", type=int, default=0,
                    help="also path-trace the plane seen from above with M samples per pixel")
    ap.add_argument("--perspective-spp", type=int, default=0,
                    help="also path-trace the scene from a perspective camera above and beside the "
                    "plane with M samples per pixel (mitsuba_perspective.png)")
    ap.add_argument("--summary", default=None,
                    help="write the pixel counts per layer as JSON to this file")
    ap.add_argument("--boundary-pixels", type=float, default=2.0)
    ap.add_argument("--refine", type=int, default=64,
                    help="re-cast pixels disagreeing away from boundaries with REFINE x spp "
                    "samples (1: no refinement)")
    args = ap.parse_args(argv)

    import mitsuba as mi
    import drjit as dr
    variants = [args.variant] if args.variant else ["llvm_ad_rgb", "scalar_rgb"]
    for v in variants:
        if v in mi.variants():
            mi.set_variant(v)
            break
    else:
        print(f"error: none of the Mitsuba variants {variants} is available", file=sys.stderr)
        return 2
    variant_used = mi.variant()

    try:
        objects = read_scene(args.scene)
        with open(args.result) as f:
            result = json.load(f)
        if result.get("format") != "penumbra-shadows-1":
            raise InputError(f"{args.result}: not a penumbra result")
    except (OSError, json.JSONDecodeError, InputError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)

    x0, y0, x1, y1 = result["window"]
    W = args.size
    H = max(1, int(round(W * (y1 - y0) / (x1 - x0))))
    px, py = (x1 - x0) / W, (y1 - y0) / H
    ii, jj = np.meshgrid(np.arange(W), np.arange(H))
    qx = (x0 + (ii + 0.5) * px).ravel()
    qy = (y1 - (jj + 0.5) * py).ravel()  # image row 0 = top = largest y
    print(f"Mitsuba {mi.__version__} variant {mi.variant()}; {len(objects)} objects; "
          f"{W} x {H} pixel centres over window [{x0}, {y0}] x [{x1}, {y1}]; "
          f"{args.spp} light samples per pixel and light")

    lights = [o for o in objects if o["light"]]
    layer_names = [o["name"] for o in lights]
    fracs, irrs, blockers = {}, {}, {}
    import time
    t0 = time.time()
    for k, L in enumerate(lights):
        blockers[k] = blocker_scene(mi, objects, L)
        P, Nrm, area = light_samples(L, args.spp, seed=1234 + k)
        fracs[L["name"]], irrs[L["name"]] = visibility(mi, dr, blockers[k], P, Nrm, area,
                                                       L["flat"], qx, qy)
    print(f"ray casting: {len(lights) * W * H * args.spp} shadow rays (at most), "
          f"{time.time() - t0:.1f} s")

    # Mitsuba classes per layer
    def mi_class(f):
        c = np.ones(len(f), dtype=np.int64)
        c[f <= 0] = 0
        c[f >= 1] = 2
        return c

    def classes():
        mc = {n: mi_class(fracs[n]) for n in layer_names}
        allf = np.stack([fracs[n] for n in layer_names])
        comb = np.ones(W * H, dtype=np.int64)
        comb[(allf <= 0).all(axis=0)] = 0
        comb[(allf >= 1).all(axis=0)] = 2
        mc["*"] = comb
        return mc, allf

    cap = args.boundary_pixels * max(px, py)
    exact, nears = {}, {}
    for layer in layer_names + ["*"]:
        exact[layer] = classify_exact(result, layer, qx, qy)
        dist = boundary_distance(result, layer, qx, qy, 10 * cap)
        nears[layer] = (dist <= cap) | (exact[layer] < 0)
    mcls, allf = classes()
    bad = np.zeros(W * H, dtype=bool)
    refined = np.zeros(W * H, dtype=bool)
    for layer in layer_names + ["*"]:
        bad |= (mcls[layer] != exact[layer]) & ~nears[layer]
    if args.refine > 1 and bad.any():
        # Second pass on the pixels that disagree away from boundaries: many more light samples
        # (a fresh Sobol set), to tell sampling misses from real disagreements.
        sel = np.nonzero(bad)[0]
        refined[sel] = True
        n2 = args.spp * args.refine
        t1 = time.time()
        for k, L in enumerate(lights):
            P, Nrm, area = light_samples(L, n2, seed=99991 + k)
            f2, i2 = visibility(mi, dr, blockers[k], P, Nrm, area, L["flat"], qx[sel], qy[sel])
            fracs[L["name"]][sel] = f2
            irrs[L["name"]][sel] = i2
        print(f"refinement: {len(sel)} pixels disagreeing away from boundaries re-cast with "
              f"{n2} light samples per light ({time.time() - t1:.1f} s)")
        mcls, allf = classes()
    total_bad = 0
    summary = {}
    counts = {}
    for layer in layer_names + ["*"]:
        ex = exact[layer]
        near = nears[layer]
        m = mcls[layer]
        dis = m != ex
        far_bad = dis & ~near
        total_bad += int(far_bad.sum())
        print(f"layer {layer}:")
        for k, name in enumerate(KINDS):
            sel = ex == k
            print(f"  exact {name:8s}: {int(sel.sum()):7d} pixels ({int((sel & near).sum())} near "
                  f"a boundary); Mitsuba {name}: {int((m == k).sum())}; "
                  f"disagree {int((sel & dis).sum())} (near boundary {int((sel & dis & near).sum())},"
                  f" away {int((sel & far_bad).sum())})")
        pen = ex == 1
        print(f"  exact penumbra seen by Mitsuba as umbra: {int((pen & (m == 0)).sum())} "
              f"(away from boundaries {int((pen & (m == 0) & ~near).sum())}), as full: "
              f"{int((pen & (m == 2)).sum())} (away {int((pen & (m == 2) & ~near).sum())})")
        if (ex < 0).any():
            print(f"  {int((ex < 0).sum())} pixel centres on no exact polygon")
        if layer in fracs:
            f = fracs[layer]
            print(f"  visible fraction: max in exact umbra {f[ex == 0].max() if (ex == 0).any() else '-'}, "
                  f"min in exact full {f[ex == 2].min() if (ex == 2).any() else '-'}")
        print(f"  disagreements away from boundaries (> {args.boundary_pixels:g} px): "
              f"{int(far_bad.sum())}")
        summary[layer] = (ex, dis, near)
        counts[layer] = {"pixels": int(W * H), "agree": int((~dis).sum()),
                         "disagree_near_boundary": int((dis & near).sum()),
                         "disagree_away": int(far_bad.sum()),
                         "exact": {name: int((ex == k).sum()) for k, name in enumerate(KINDS)}}

    # images of the combined layer
    from PIL import Image
    ex, dis, near = summary["*"]
    vis = allf.mean(axis=0).reshape(H, W)
    vis_img = np.repeat((np.clip(vis, 0, 1) * 255 + 0.5).astype(np.uint8)[:, :, None], 3, axis=2)
    Image.fromarray(vis_img).save(os.path.join(args.out, "mitsuba_visibility.png"))
    irr = sum(irrs[n] for n in layer_names).reshape(H, W)
    irr_img = (np.clip(irr / max(irr.max(), 1e-300), 0, 1) * 255 + 0.5).astype(np.uint8)
    Image.fromarray(irr_img).save(os.path.join(args.out, "mitsuba_irradiance.png"))
    Image.fromarray(class_image(mcls["*"], H, W)).save(os.path.join(args.out,
                                                                   "mitsuba_classes.png"))
    reg = class_image(ex, H, W)
    Image.fromarray(reg).save(os.path.join(args.out, "penumbra_regions.png"))
    diff = (class_image(ex, H, W).astype(np.float64) * 0.35 + 0.65 * 255 * 0.5).astype(np.uint8)
    diff = diff.reshape(-1, 3)
    diff[dis & near] = (255, 170, 60)  # near a boundary: orange
    diff[refined & ~dis] = (60, 120, 255)  # agreeing after the refinement pass: blue
    diff[dis & ~near] = (255, 0, 0)  # away from boundaries: red
    diff = diff.reshape(H, W, 3)
    gap = 6
    top = 28
    sbs = np.full((H + top, 3 * W + 2 * gap, 3), 255, dtype=np.uint8)
    for k, panel in enumerate([vis_img, reg, diff]):
        sbs[top:, k * (W + gap):k * (W + gap) + W] = panel
    im = Image.fromarray(sbs)
    from PIL import ImageDraw
    draw = ImageDraw.Draw(im)
    draw.text((2, 2), "Mitsuba ray-traced", fill=(0, 0, 0))
    draw.text((2, 14), f"visible fraction, {args.spp} spp", fill=(0, 0, 0))
    draw.text((W + gap + 2, 2), "penumbra exact regions", fill=(0, 0, 0))
    draw.text((W + gap + 2, 14), "(layer *)", fill=(0, 0, 0))
    draw.text((2 * (W + gap) + 2, 2), f"disagree: red {int((dis & ~near).sum())} (far), "
              f"orange {int((dis & near).sum())}", fill=(0, 0, 0))
    draw.text((2 * (W + gap) + 2, 14), f"(<= {args.boundary_pixels:g} px); blue {int((refined & ~dis).sum())}"
              f" refined ok", fill=(0, 0, 0))
    im.save(os.path.join(args.out, "side_by_side.png"))
    written = ["mitsuba_visibility.png", "mitsuba_irradiance.png", "mitsuba_classes.png",
               "penumbra_regions.png",
               "side_by_side.png"]
    if args.render_spp > 0:
        a = path_render(mi, objects, (x0, y0, x1, y1), W, H, args.render_spp, args.out)
        a = a / max(np.percentile(a, 97), 1e-300)  # the lights themselves saturate
        g = (np.clip(a, 0, 1) ** (1 / 2.2) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(g).save(os.path.join(args.out, "mitsuba_render.png"))
        written.append("mitsuba_render.png")
    if args.perspective_spp > 0:
        a = perspective_render(mi, objects, (x0, y0, x1, y1), W, (3 * W) // 4, args.perspective_spp,
                               args.out)
        a = a / max(np.percentile(a, 97), 1e-300)  # the lights themselves saturate
        g = (np.clip(a, 0, 1) ** (1 / 2.2) * 255 + 0.5).astype(np.uint8)
        Image.fromarray(g).save(os.path.join(args.out, "mitsuba_perspective.png"))
        written.append("mitsuba_perspective.png")
    if args.summary:
        with open(args.summary, "w") as f:
            json.dump({"mitsuba": mi.__version__, "variant": variant_used, "spp": args.spp,
                       "size": [W, H], "boundary_pixels": args.boundary_pixels,
                       "refine": args.refine, "layers": counts,
                       "disagree_away_total": total_bad}, f, indent=1)
        written.append(os.path.relpath(args.summary, args.out)
                       if os.path.dirname(os.path.abspath(args.summary)) == os.path.abspath(args.out)
                       else args.summary)
    for w in written:
        print(f"wrote {os.path.join(args.out, w)}")
    print(f"total disagreements away from boundaries: {total_bad}")
    return 0 if total_bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
