#!/usr/bin/python3
"""Writes the STL meshes of the ready scenarios into scenarios/meshes/.

    /usr/bin/python3 tools/make_meshes.py [OUT_DIR]

  paper_bar.stl   the paper's bar (its front and top faces, as the two
                  rectangles of scenarios/paper.toml), each face split into
                  8 x 8 squares of two triangles: ASCII, metres.
  drum.stl        a closed drum: a cylinder of radius 0.1 m about the z axis
                  through (0.11, 0.11), from z = 0.005 to 0.055 m, 96 facets
                  around, with its two end caps; wound with its normals
                  inward (a container: particles are placed inside). Binary.
  mixer_vessel.stl  a closed vertical vessel: radius 0.1 m about the y axis
                  through (0.11, ., 0.11), y from 0.005 to 0.205 m, 96 facets,
                  bottom and lid; wound inward. Binary.
  mixer_blades.stl  a square shaft (0.012 m) on the vessel's axis and four
                  blades (0.07 x 0.03 x 0.006 m) inclined at 45 degrees,
                  closed boxes wound outward (solids). Binary.
"""
import math
import struct
import sys
from pathlib import Path


def write_binary(path, tris):
    with open(path, "wb") as f:
        f.write(b"demix tools/make_meshes.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def write_ascii(path, tris, name):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for tri in tris:
            f.write("  facet normal 0 0 0\n    outer loop\n")
            for p in tri:
                f.write("      vertex {:.17g} {:.17g} {:.17g}\n".format(*p))
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def add(p, q):
    return tuple(a + b for a, b in zip(p, q))


def scale(p, s):
    return tuple(a * s for a in p)


def grid_rectangle(origin, u, v, n):
    """The rectangle origin + s u + t v, s, t in [0, 1], as n x n squares."""
    tris = []
    for i in range(n):
        for j in range(n):
            p = [add(origin, add(scale(u, (i + di) / n), scale(v, (j + dj) / n)))
                 for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1))]
            tris += [(p[0], p[1], p[2]), (p[0], p[2], p[3])]
    return tris


def cylinder(center, axis, radius, a0, a1, facets, inward):
    """A closed cylinder; `axis` 1 (y) or 2 (z); center the axis's other two
    coordinates. Wound outward unless `inward`."""
    def point(ang, h):
        c, s = radius * math.cos(ang), radius * math.sin(ang)
        if axis == 2:
            return (center[0] + c, center[1] + s, h)
        return (center[0] + c, h, center[1] + s)

    def mid(h):
        return (center[0], center[1], h) if axis == 2 else (center[0], h, center[1])

    tris = []
    for k in range(facets):
        t0, t1 = 2 * math.pi * k / facets, 2 * math.pi * (k + 1) / facets
        p00, p10, p01, p11 = point(t0, a0), point(t1, a0), point(t0, a1), point(t1, a1)
        tris += [(p00, p10, p11), (p00, p11, p01)]
        tris += [(mid(a0), p10, p00), (mid(a1), p01, p11)]
    # For axis z the side (p00, p10, p11) winds outward; for axis y the
    # (x, y, z) -> (x, z, y) swap mirrors it: flip to keep outward.
    if axis == 1:
        tris = [(a, c, b) for a, b, c in tris]
    if inward:
        tris = [(a, c, b) for a, b, c in tris]
    return tris


def box(center, half, rot):
    """A closed box wound outward: half extents `half` in its own axes, turned
    by the 3x3 rows `rot`, centred at `center`."""
    def place(x, y, z):
        p = (x * half[0], y * half[1], z * half[2])
        return tuple(center[r] + sum(rot[r][c] * p[c] for c in range(3)) for r in range(3))

    faces = [  # corners counter-clockwise seen from outside
        [(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)],
        [(-1, -1, -1), (-1, -1, 1), (-1, 1, 1), (-1, 1, -1)],
        [(-1, 1, -1), (-1, 1, 1), (1, 1, 1), (1, 1, -1)],
        [(-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1)],
        [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)],
        [(-1, -1, -1), (-1, 1, -1), (1, 1, -1), (1, -1, -1)],
    ]
    tris = []
    for f in faces:
        p = [place(*c) for c in f]
        tris += [(p[0], p[1], p[2]), (p[0], p[2], p[3])]
    return tris


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return [[c, 0, s], [0, 1, 0], [-s, 0, c]]


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return [[1, 0, 0], [0, c, -s], [0, s, c]]


def mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def blades():
    cx, cz = 0.11, 0.11
    tris = box((cx, 0.1, cz), (0.006, 0.09, 0.006), rot_y(0.0))
    for k in range(4):
        turn = rot_y(k * math.pi / 2)
        # a blade along +x from the shaft, pitched 45 degrees about its length
        r = mul(turn, rot_x(math.pi / 4))
        arm = (0.006 + 0.035, 0.0, 0.0)
        centre = (cx + sum(turn[0][c] * arm[c] for c in range(3)), 0.04,
                  cz + sum(turn[2][c] * arm[c] for c in range(3)))
        tris += box(centre, (0.035, 0.003, 0.015), r)
    return tris


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent.parent / "scenarios" / "meshes")
    out.mkdir(parents=True, exist_ok=True)
    bar = grid_rectangle((0.05, 0.0, 0.0), (0.0, 0.05, 0.0), (0.0, 0.0, 0.2), 8)
    bar += grid_rectangle((-0.15, 0.05, 0.0), (0.2, 0.0, 0.0), (0.0, 0.0, 0.2), 8)
    write_ascii(out / "paper_bar.stl", bar, "paper_bar")
    write_binary(out / "drum.stl", cylinder((0.11, 0.11), 2, 0.1, 0.005, 0.055, 96, True))
    write_binary(out / "mixer_vessel.stl", cylinder((0.11, 0.11), 1, 0.1, 0.005, 0.205, 96, True))
    write_binary(out / "mixer_blades.stl", blades())


if __name__ == "__main__":
    main()
