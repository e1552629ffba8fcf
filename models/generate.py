#!/usr/bin/env python3
"""Generate the benchmark models in this folder (standard library only, deterministic).

Run from anywhere: ``python3 models/generate.py``; it rewrites exactly the files listed below,
byte-identically on every run. All meshes are in metres, closed, convex, and written as
triangles wound counter-clockwise seen from outside; every model is centred on its centre of
mass (uniform density), so the model frame is the object frame.

Models written:

- ``rock_12.obj``, ``rock_20.obj``, ``rock_30.obj``: irregular "rocks", the convex hulls of 12, 20
  and 30 seeded random points on the surface of an ellipsoid with semi-axes 0.125 x 0.1 x 0.075 m
  (about 0.25 x 0.2 x 0.15 m), squashed a little further on top (z > 0 scaled by 0.9). Points on
  a strictly convex surface are all hull vertices. The points are drawn one at a time and a draw
  is skipped when it is closer than half the mean spacing to a point already kept, or when with
  it some point would lie within 2 mm of the plane of a hull triangle it is not part of; so no 4
  points are nearly coplanar and every hull face is a genuine triangle.
- ``cylinder_12.obj`` (radius 0.06 m, length 0.25 m, 12 sides), ``cylinder_16.obj`` (0.05 m,
  0.2 m, 16 sides), ``cylinder_24.obj`` (0.08 m, 0.3 m, 24 sides): regular prisms along z, the caps
  triangulated as fans; the polygon is turned by half a side so that side faces have outward
  normals along +-x and +-y.
- ``cylinder_16_thin.obj``: the same kind of prism, radius 0.04 m, length 0.3 m, 16 sides.
- ``plate_300x200x20.obj``: a thin 0.3 x 0.2 x 0.02 m box (plate).
- ``bar_1000x50x50.obj``: a 1 m long bar, 0.05 x 0.05 m section, along x.
- ``tetrahedron.obj``: a regular tetrahedron of edge 0.2 m, base face down (outward normal -z).
- ``cube_50mm.obj``, ``cube_300mm.obj``, ``cube_2m.obj``: cubes of edge 0.05, 0.3 and 2 m.
- ``cylinder.urdf``: one link whose collision geometry is ``<cylinder radius="0.05"
  length="0.2"/>``, with an ``<inertial>`` of 0.5 kg and the solid cylinder's inertia
  (ixx = iyy = m (3 r^2 + l^2) / 12, izz = m r^2 / 2).
- Meshes as users have them: ``t_block.obj`` (a T lying flat, non-convex), ``mug.obj`` (a 24-gon
  body with a solid handle block, non-convex), ``hollow_box.obj`` (a closed box with a cubic
  cavity: two shells), ``sphere_jittered.obj`` (a 40 x 30 UV sphere with +-1% radii, seeded),
  ``sheet_300x200x2.obj`` (a 2 mm sheet), ``cylinder_2000.obj`` (a 2000-sided prism).

With ``--large`` it writes only ``ball_100k.obj`` (not kept in the repository, 3.9 MB): a scanned-like
ball of exactly 100,000 triangles, a 250 x 201 UV sphere of radius 0.1 m with +-1% radii (seed 100000).
"""

import itertools
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------------------------------------
# small vector helpers

def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


# ---------------------------------------------------------------------------------------------
# mesh utilities

def centre_of_mass(verts, tris):
    """Volume and centre of mass of a closed, outward-wound triangle mesh (uniform density)."""
    vol = 0.0
    c = [0.0, 0.0, 0.0]
    for (i, j, k) in tris:
        a, b, d = verts[i], verts[j], verts[k]
        v6 = dot(a, cross(b, d))  # 6 x signed volume of the tetrahedron (0, a, b, d)
        vol += v6
        for t in range(3):
            c[t] += v6 * (a[t] + b[t] + d[t])
    vol /= 6.0
    return vol, tuple(x / (24.0 * vol) for x in c)


def recentre(verts, tris):
    vol, com = centre_of_mass(verts, tris)
    assert vol > 0, "mesh is wound inside out"
    return [sub(v, com) for v in verts]


def recentre_pair(verts, tris):
    return recentre(verts, tris), tris


def check_closed(tris):
    """Every directed edge appears once and its reverse once: closed and consistently wound."""
    edges = {}
    for (i, j, k) in tris:
        for e in ((i, j), (j, k), (k, i)):
            assert e not in edges, "edge used twice in one direction"
            edges[e] = True
    for (a, b) in edges:
        assert (b, a) in edges, "open edge"


def fmt(x):
    s = "%.9f" % x
    s = s.rstrip("0").rstrip(".")
    if s in ("-0", ""):
        s = "0"
    return s


def write_obj(name, comment, verts, tris):
    check_closed(tris)
    vol, com = centre_of_mass(verts, tris)
    assert vol > 0
    path = os.path.join(HERE, name)
    with open(path, "w") as f:
        for line in comment.strip().splitlines():
            f.write("# %s\n" % line)
        f.write("# Written by models/generate.py; %d vertices, %d triangles.\n" % (len(verts), len(tris)))
        for v in verts:
            f.write("v %s %s %s\n" % tuple(fmt(x) for x in v))
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    print("wrote %s: %d vertices, %d triangles, volume %.6g m^3" % (name, len(verts), len(tris), vol))


# ---------------------------------------------------------------------------------------------
# convex hull (brute force over triples; fine for a few dozen points)

def convex_hull(points, plane_eps):
    """Triangles (outward, counter-clockwise) of the hull of points in general position.

    Returns None when the points are not in general position: some point other than a
    triangle's three lies within plane_eps of that hull triangle's plane (4 nearly coplanar
    points), so the caller can draw again.
    """
    n = len(points)
    tris = []
    for i, j, k in itertools.combinations(range(n), 3):
        nrm = cross(sub(points[j], points[i]), sub(points[k], points[i]))
        ln = norm(nrm)
        if ln < 1e-12:
            return None
        nrm = (nrm[0] / ln, nrm[1] / ln, nrm[2] / ln)
        d = [dot(nrm, sub(points[m], points[i])) for m in range(n) if m not in (i, j, k)]
        if all(x < 0 for x in d):
            face = (i, j, k)
        elif all(x > 0 for x in d):
            face = (i, k, j)
        else:
            continue
        if min(abs(x) for x in d) < plane_eps:
            return None
        tris.append(face)
    return tris


def rock(count, seed):
    """Points drawn one at a time (uniform directions on the ellipsoid); a point is kept only when
    it is at least `sep` from the others and the hull with it stays in general position."""
    ax, ay, az = 0.125, 0.1, 0.075
    area = 4 * math.pi * ((ax * ay) ** 1.6 + (ax * az) ** 1.6 + (ay * az) ** 1.6) ** (1 / 1.6) / 3 ** (1 / 1.6)
    sep = 0.5 * math.sqrt(area / count)
    rng = random.Random(seed)
    pts = []
    while len(pts) < count:
        while True:  # uniform direction
            g = (rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1))
            if norm(g) > 1e-6:
                break
        g = tuple(x / norm(g) for x in g)
        p = (ax * g[0], ay * g[1], az * g[2] * (0.9 if g[2] > 0 else 1.0))
        if any(norm(sub(p, q)) < sep for q in pts):
            continue
        cand = pts + [p]
        if len(cand) >= 4:
            tris = convex_hull(cand, 0.002)
            if tris is None or len({v for t in tris for v in t}) != len(cand):
                continue
        pts = cand
    tris = convex_hull(pts, 0.002)
    return recentre(pts, tris), tris


# ---------------------------------------------------------------------------------------------
# primitive solids

def prism(radius, length, sides):
    verts = []
    for z in (-length / 2, length / 2):
        for k in range(sides):
            a = 2 * math.pi * (k + 0.5) / sides
            verts.append((radius * math.cos(a), radius * math.sin(a), z))
    tris = []
    n = sides
    for k in range(n):
        a, b = k, (k + 1) % n            # bottom ring
        c, d = n + (k + 1) % n, n + k    # top ring
        tris.append((a, b, c))
        tris.append((a, c, d))
    for k in range(1, n - 1):
        tris.append((0, k + 1, k))               # bottom cap, seen from below
        tris.append((n, n + k, n + k + 1))       # top cap, seen from above
    return verts, tris


def cone(radius, height, sides):
    """A right circular cone as a pyramid over a regular polygon: base at z = 0, apex on +z."""
    n = sides
    verts = [(radius * math.cos(2 * math.pi * (k + 0.5) / n),
              radius * math.sin(2 * math.pi * (k + 0.5) / n), 0.0) for k in range(n)]
    verts.append((0.0, 0.0, height))
    tris = [(k, (k + 1) % n, n) for k in range(n)]
    tris += [(0, k + 1, k) for k in range(1, n - 1)]   # base, seen from below
    return verts, tris


def box(sx, sy, sz):
    verts = [((i - 0.5) * sx, (j - 0.5) * sy, (k - 0.5) * sz)
             for i in (0, 1) for j in (0, 1) for k in (0, 1)]

    def vid(i, j, k):
        return 4 * i + 2 * j + k

    quads = [
        (vid(0, 0, 0), vid(0, 1, 0), vid(1, 1, 0), vid(1, 0, 0)),  # -z
        (vid(0, 0, 1), vid(1, 0, 1), vid(1, 1, 1), vid(0, 1, 1)),  # +z
        (vid(0, 0, 0), vid(1, 0, 0), vid(1, 0, 1), vid(0, 0, 1)),  # -y
        (vid(0, 1, 0), vid(0, 1, 1), vid(1, 1, 1), vid(1, 1, 0)),  # +y
        (vid(0, 0, 0), vid(0, 0, 1), vid(0, 1, 1), vid(0, 1, 0)),  # -x
        (vid(1, 0, 0), vid(1, 1, 0), vid(1, 1, 1), vid(1, 0, 1)),  # +x
    ]
    tris = []
    for (a, b, c, d) in quads:
        tris.append((a, b, c))
        tris.append((a, c, d))
    return verts, tris


def tetrahedron(edge):
    h = edge * math.sqrt(2.0 / 3.0)
    r = edge / math.sqrt(3.0)
    verts = [(r * math.cos(a), r * math.sin(a), -h / 4)
             for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]
    verts.append((0.0, 0.0, 3 * h / 4))
    tris = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (2, 0, 3)]
    return verts, tris


# ---------------------------------------------------------------------------------------------
# non-convex and finely tessellated solids

def ear_clip(poly):
    """Triangles (counter-clockwise) of a simple counter-clockwise polygon, by ear clipping."""
    idx = list(range(len(poly)))
    tris = []

    def area2(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, l = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = poly[i], poly[j], poly[l]
            if area2(a, b, c) <= 1e-15:
                continue
            inside = any(
                area2(a, b, poly[m]) >= 0 and area2(b, c, poly[m]) >= 0 and area2(c, a, poly[m]) >= 0
                for m in idx if m not in (i, j, l))
            if not inside:
                tris.append((i, j, l))
                idx.pop(k)
                break
        else:
            raise ValueError("polygon is not simple")
    tris.append(tuple(idx))
    return tris


def extrude(poly, height):
    """A closed solid: the simple counter-clockwise polygon `poly` (x, y) extruded along z."""
    n = len(poly)
    verts = [(x, y, 0.0) for x, y in poly] + [(x, y, height) for x, y in poly]
    tris = []
    for a, b, c in ear_clip(poly):
        tris.append((a, c, b))               # bottom, seen from below
        tris.append((n + a, n + b, n + c))   # top
    for k in range(n):
        a, b = k, (k + 1) % n
        tris.append((a, b, n + b))
        tris.append((a, n + b, n + a))
    return verts, tris


def hollow_box(outer, wall):
    """A closed box with a closed box-shaped cavity (two shells, the inner one wound inwards)."""
    v, t = box(outer, outer, outer)
    inner = outer - 2 * wall
    vi, ti = box(inner, inner, inner)
    n = len(v)
    return v + vi, t + [(n + a, n + c, n + b) for a, b, c in ti]


def uv_sphere(radius, sectors, rings, jitter, seed):
    """A closed UV sphere; each vertex's radius varied by up to +-jitter/2 (seeded)."""
    rng = random.Random(seed)
    verts = [(0.0, 0.0, radius)]
    for i in range(1, rings):
        th = math.pi * i / rings
        for j in range(sectors):
            ph = 2 * math.pi * j / sectors
            r = radius * (1 + jitter * (rng.random() - 0.5))
            verts.append((r * math.sin(th) * math.cos(ph), r * math.sin(th) * math.sin(ph), r * math.cos(th)))
    verts.append((0.0, 0.0, -radius))
    south = len(verts) - 1
    tris = [(0, 1 + j, 1 + (j + 1) % sectors) for j in range(sectors)]
    for i in range(rings - 2):
        for j in range(sectors):
            a, b = 1 + i * sectors + j, 1 + i * sectors + (j + 1) % sectors
            tris.append((a, a + sectors, b + sectors))
            tris.append((a, b + sectors, b))
    last = 1 + (rings - 2) * sectors
    tris += [(south, last + (j + 1) % sectors, last + j) for j in range(sectors)]
    return verts, tris


def mug(radius, height, sides, handle):
    """A cylinder-like body (a `sides`-gon) with a solid handle block on +x, extruded along z."""
    hw, hl = handle
    poly = []
    for k in range(sides):
        a = 2 * math.pi * k / sides
        x, y = radius * math.cos(a), radius * math.sin(a)
        poly.append((x, y))
    # Replace the arc near +x by the handle: the polygon runs counter-clockwise from angle 0.
    keep = [p for p in poly if not (p[0] > 0 and abs(p[1]) < hw / 2)]
    start = next(i for i, p in enumerate(keep) if p[1] > 0)
    keep = keep[start:] + keep[:start]
    x0 = math.sqrt(radius ** 2 - (hw / 2) ** 2) * 0.98
    outline = keep + [(x0, -hw / 2), (radius + hl, -hw / 2), (radius + hl, hw / 2), (x0, hw / 2)]
    return extrude(outline, height)


def cylinder_urdf(radius, length, mass):
    ixx = mass * (3 * radius ** 2 + length ** 2) / 12.0
    izz = mass * radius ** 2 / 2.0
    return """<?xml version="1.0"?>
<!-- A solid cylinder, radius {r} m, length {l} m, axis along z, of {m} kg with its inertial
     (uniform density): ixx = iyy = m (3 r^2 + l^2) / 12, izz = m r^2 / 2.
     Written by models/generate.py. -->
<robot name="cylinder">
  <link name="cylinder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="{m}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{ixx}" iyz="0" izz="{izz}"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="{r}" length="{l}"/></geometry>
    </collision>
  </link>
</robot>
""".format(r=radius, l=length, m=mass, ixx=repr(ixx), izz=repr(izz))


def main():
    for count, seed in ((12, 1012), (20, 1020), (30, 1030)):
        v, t = rock(count, seed)
        write_obj("rock_%d.obj" % count,
                  "An irregular rock: convex hull of %d random points (seed %d) on an ellipsoid of\n"
                  "about 0.25 x 0.2 x 0.15 m, squashed on top; centred on its centre of mass." % (count, seed),
                  v, t)
    for (r, l, n) in ((0.06, 0.25, 12), (0.05, 0.2, 16), (0.08, 0.3, 24)):
        v, t = prism(r, l, n)
        write_obj("cylinder_%d.obj" % n,
                  "A %d-sided cylinder (prism), radius %g m, length %g m, axis along z; side faces\n"
                  "face +-x and +-y; centred on its centre of mass." % (n, r, l), v, t)
    v, t = prism(0.04, 0.3, 16)
    write_obj("cylinder_16_thin.obj",
              "A thin 16-sided cylinder (prism), radius 0.04 m, length 0.3 m, axis along z; side\n"
              "faces face +-x and +-y; centred on its centre of mass.", v, t)
    for name, (sx, sy, sz), what in (
            ("plate_300x200x20.obj", (0.3, 0.2, 0.02), "A thin plate"),
            ("bar_1000x50x50.obj", (1.0, 0.05, 0.05), "A 1 m bar along x"),
            ("cube_50mm.obj", (0.05, 0.05, 0.05), "A small cube"),
            ("cube_300mm.obj", (0.3, 0.3, 0.3), "A cube"),
            ("cube_2m.obj", (2.0, 2.0, 2.0), "A big cube")):
        v, t = box(sx, sy, sz)
        write_obj(name, "%s, %g x %g x %g m, centred on its centre of mass." % (what, sx, sy, sz), v, t)
    v, t = tetrahedron(0.2)
    write_obj("tetrahedron.obj",
              "A regular tetrahedron of edge 0.2 m, base face down (outward normal -z), centred on\n"
              "its centre of mass.", v, t)
    t_outline = [(-0.03, 0.0), (0.03, 0.0), (0.03, 0.1), (0.15, 0.1), (0.15, 0.16), (-0.15, 0.16),
                 (-0.15, 0.1), (-0.03, 0.1)]
    v, t = extrude(t_outline, 0.05)
    write_obj("t_block.obj",
              "A T-shaped block lying flat: a 0.3 x 0.06 m bar on a 0.06 x 0.1 m stem, 0.05 m thick\n"
              "(non-convex: its hull bridges the gaps beside the stem); centred on its centre of mass.",
              *recentre_pair(v, t))
    v, t = mug(0.04, 0.1, 24, (0.02, 0.03))
    write_obj("mug.obj",
              "A mug-like solid: a 24-gon body of radius 0.04 m with a solid 0.02 x 0.03 m handle block,\n"
              "0.1 m tall (non-convex beside the handle); centred on its centre of mass.", *recentre_pair(v, t))
    v, t = hollow_box(0.2, 0.02)
    write_obj("hollow_box.obj",
              "A closed 0.2 m box with a 0.16 m cubic cavity (walls 0.02 m): hull and surface agree,\n"
              "the mass is that of the walls; centred on its centre of mass.", *recentre_pair(v, t))
    v, t = uv_sphere(0.08, 40, 30, 0.02, 2040)
    write_obj("sphere_jittered.obj",
              "A scanned-like ball: a 40 x 30 UV sphere of radius 0.08 m whose vertex radii vary by\n"
              "+-1% (seed 2040); closed, slightly non-convex; centred on its centre of mass.", *recentre_pair(v, t))
    v, t = box(0.3, 0.2, 0.002)
    write_obj("sheet_300x200x2.obj", "A thin sheet, 0.3 x 0.2 x 0.002 m, centred on its centre of mass.", v, t)
    v, t = prism(0.05, 0.1, 2000)
    write_obj("cylinder_2000.obj",
              "A finely tessellated cylinder: a 2000-sided prism, radius 0.05 m, length 0.1 m, axis\n"
              "along z; centred on its centre of mass.", v, t)
    v, t = cone(0.05, 0.15, 200)
    write_obj("cone_200.obj",
              "A finely tessellated cone: a 200-sided pyramid, base radius 0.05 m, height 0.15 m, axis\n"
              "along z; centred on its centre of mass.", *recentre_pair(v, t))
    with open(os.path.join(HERE, "cylinder.urdf"), "w") as f:
        f.write(cylinder_urdf(0.05, 0.2, 0.5))
    print("wrote cylinder.urdf")


def large():
    v, t = uv_sphere(0.1, 250, 201, 0.02, 100000)
    assert len(t) == 100000
    write_obj("ball_100k.obj",
              "A finely tessellated scanned-like ball: a 250 x 201 UV sphere of radius 0.1 m whose vertex\n"
              "radii vary by +-1% (seed 100000); 100,000 triangles; centred on its centre of mass.",
              *recentre_pair(v, t))


if __name__ == "__main__":
    import sys
    if sys.argv[1:] == ["--large"]:
        large()
    elif sys.argv[1:]:
        sys.exit("usage: generate.py [--large]")
    else:
        main()
