#!/usr/bin/env python3
"""Write the object set (assets/objects/): obj meshes and index.json, from the dimensions below.

  scripts/make_objects.py [--out assets/objects]

Every object fits a Panda hand (opening 8 cm) across at least one pair of faces. Boxes and
cylinders are exact shapes in the index (no mesh); the others are obj meshes made of convex
parts, one "o" object each (bullet takes each part's convex hull; docs/objects.md). Each mesh's
origin is its centre of mass (uniform density), so bullet, which puts a body's mass at its
frame's origin, needs no offset. Units: metres, kilograms. Same dimensions, same bytes.
"""
import argparse
import json
import math
import os

# density (kg/m^3) and friction of each material
MATERIALS = {"wood": (650.0, 0.7), "plastic": (1050.0, 0.6)}


def loft(bottom, top):
    """a convex solid between two rings of points (same count, same order): its faces"""
    n = len(bottom)
    faces = [list(reversed(bottom)), list(top)]
    for i in range(n):
        j = (i + 1) % n
        faces.append([bottom[i], bottom[j], top[j], top[i]])
    return faces


def prism(polygon_xy, z0, z1):
    """a convex polygon (x, y) extruded from z0 to z1"""
    return loft([(x, y, z0) for x, y in polygon_xy], [(x, y, z1) for x, y in polygon_xy])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def triangles(part):
    """the part's faces as triangles wound counter-clockwise seen from outside"""
    points = [p for face in part for p in face]
    centre = tuple(sum(p[k] for p in points) / len(points) for k in range(3))
    out = []
    for face in part:
        # drop repeated points (a wedge's edge), then fan
        ring = []
        for p in face:
            if not ring or max(abs(a - b) for a, b in zip(p, ring[-1])) > 1e-12:
                ring.append(p)
        if len(ring) > 1 and max(abs(a - b) for a, b in zip(ring[0], ring[-1])) <= 1e-12:
            ring.pop()
        if len(ring) < 3:
            continue
        normal = cross(sub(ring[1], ring[0]), sub(ring[2], ring[0]))
        if dot(normal, sub(ring[0], centre)) < 0:
            ring.reverse()
        for i in range(1, len(ring) - 1):
            out.append((ring[0], ring[i], ring[i + 1]))
    return out


def volume_and_centroid(tris):
    """of a closed surface, by tetrahedra from the origin"""
    volume, moment = 0.0, [0.0, 0.0, 0.0]
    for a, b, c in tris:
        v = dot(a, cross(b, c)) / 6.0
        volume += v
        for k in range(3):
            moment[k] += v * (a[k] + b[k] + c[k]) / 4.0
    return volume, tuple(m / volume for m in moment)


def regular_polygon(n, radius, phase=0.0):
    return [(radius * math.cos(phase + 2 * math.pi * i / n), radius * math.sin(phase + 2 * math.pi * i / n)) for i in range(n)]


def rectangle(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def hex_prism(across_flats, length):
    return [prism(regular_polygon(6, across_flats / math.sqrt(3.0)), -length / 2, length / 2)]


def tri_prism(side, length):
    return [prism(regular_polygon(3, side / math.sqrt(3.0), math.pi / 2), -length / 2, length / 2)]


def l_shape(x, y, arm, height):
    # the long arm along x, the short one along y at x's low end: two boxes, touching
    return [prism(rectangle(0, 0, x, arm), 0, height), prism(rectangle(0, arm, arm, y), 0, height)]


def wedge(x, y, height):
    # a ramp: full height at x = 0, down to nothing at x = x, extruded along y
    tri_at = lambda yy: [(0, yy, 0), (x, yy, 0), (0, yy, height)]
    return [loft(tri_at(-y / 2), tri_at(y / 2))]


def bowl(rim_radius, foot_radius, height, wall, floor, segments):
    # a floor disk and a ring of wall segments flaring from the foot to the rim: each convex
    def outer(z):
        return foot_radius + (rim_radius - foot_radius) * z / height

    parts = [prism(regular_polygon(segments, outer(floor) - wall), 0, floor)]
    for i in range(segments):
        a0, a1 = 2 * math.pi * i / segments, 2 * math.pi * (i + 1) / segments

        def ring(z):
            ro, ri = outer(z), outer(z) - wall
            return [(ri * math.cos(a0), ri * math.sin(a0), z), (ro * math.cos(a0), ro * math.sin(a0), z),
                    (ro * math.cos(a1), ro * math.sin(a1), z), (ri * math.cos(a1), ri * math.sin(a1), z)]

        parts.append(loft(ring(0.0), ring(height)))
    return parts


# name, kind, material, dimensions, what it is
OBJECTS = [
    ("box_cube", "box", "wood", {"size_m": [0.05, 0.05, 0.05]}, "the 5 cm cube of every generator"),
    ("box_small", "box", "wood", {"size_m": [0.03, 0.03, 0.03]}, "a 3 cm cube"),
    ("box_flat", "box", "wood", {"size_m": [0.07, 0.05, 0.02]}, "a flat slab"),
    ("box_long", "box", "wood", {"size_m": [0.12, 0.04, 0.03]}, "a bar, held across its 4 cm"),
    ("box_tall", "box", "wood", {"size_m": [0.04, 0.04, 0.09]}, "a standing post"),
    ("cylinder_can", "cylinder", "plastic", {"radius_m": 0.03, "length_m": 0.07}, "a can, 6 cm across"),
    ("cylinder_rod", "cylinder", "plastic", {"radius_m": 0.015, "length_m": 0.12}, "a rod, 3 cm across"),
    ("cylinder_puck", "cylinder", "plastic", {"radius_m": 0.035, "length_m": 0.025}, "a puck, 7 cm across"),
    ("prism_hex", "mesh", "wood", {"parts": hex_prism(0.05, 0.06)}, "hexagonal prism, 5 cm across flats, 6 cm long"),
    ("prism_tri", "mesh", "wood", {"parts": tri_prism(0.06, 0.05)}, "triangular prism, 6 cm sides, 5 cm long"),
    ("l_shape", "mesh", "wood", {"parts": l_shape(0.07, 0.05, 0.025, 0.03)}, "an L, 7 x 5 cm, arms 2.5 cm wide, 3 cm high"),
    ("wedge", "mesh", "wood", {"parts": wedge(0.07, 0.05, 0.035)}, "a ramp, 7 x 5 cm, 3.5 cm high"),
    ("bowl", "mesh", "plastic", {"parts": bowl(0.035, 0.025, 0.03, 0.005, 0.005, 16)},
     "a low bowl, 7 cm across the rim, 3 cm high, 5 mm walls (not convex)"),
]


def fmt(x):
    # 9 decimals: nanometres, and the same text everywhere
    s = "%.9f" % x
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write_obj(path, name, parts):
    tri_parts = [triangles(p) for p in parts]
    volume, centre = 0.0, [0.0, 0.0, 0.0]
    for tris in tri_parts:
        v, c = volume_and_centroid(tris)
        volume += v
        for k in range(3):
            centre[k] += v * c[k]
    centre = [c / volume for c in centre]
    lines = ["# %s: written by scripts/make_objects.py; metres, origin at the centre of mass" % name,
             "# %d convex part(s), one 'o' each" % len(tri_parts)]
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    v_base, n_base = 1, 1
    for i, tris in enumerate(tri_parts):
        lines.append("o %s_part%d" % (name, i))
        verts, index = [], {}
        for tri in tris:
            for p in tri:
                q = tuple(round(p[k] - centre[k], 9) for k in range(3))
                if q not in index:
                    index[q] = len(verts)
                    verts.append(q)
        for q in verts:
            lines.append("v %s %s %s" % tuple(fmt(c) for c in q))
            for k in range(3):
                lo[k], hi[k] = min(lo[k], q[k]), max(hi[k], q[k])
        normals = []
        for a, b, c in tris:
            n = cross(sub(b, a), sub(c, a))
            length = math.sqrt(dot(n, n))
            normals.append(tuple(x / length for x in n))
            lines.append("vn %s %s %s" % tuple(fmt(x) for x in normals[-1]))
        for t, tri in enumerate(tris):
            ids = [index[tuple(round(p[k] - centre[k], 9) for k in range(3))] + v_base for p in tri]
            lines.append("f %d//%d %d//%d %d//%d" % (ids[0], t + n_base, ids[1], t + n_base, ids[2], t + n_base))
        v_base += len(verts)
        n_base += len(tris)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    size = [round(hi[k] - lo[k], 9) for k in range(3)]
    return volume, size, len(tri_parts)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(here, "..", "assets", "objects"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    index = []
    for name, kind, material, dims, note in OBJECTS:
        density, friction = MATERIALS[material]
        entry = {"name": name, "kind": kind}
        if kind == "box":
            size = dims["size_m"]
            volume = size[0] * size[1] * size[2]
        elif kind == "cylinder":
            r, length = dims["radius_m"], dims["length_m"]
            entry.update({"radius_m": r, "length_m": length})
            size = [2 * r, 2 * r, length]
            volume = math.pi * r * r * length
        else:
            volume, size, parts = write_obj(os.path.join(args.out, name + ".obj"), name, dims["parts"])
            entry.update({"file": name + ".obj", "convex_parts": parts})
        entry.update({"size_m": size, "mass_kg": round(density * volume, 4), "friction": friction,
                      "material": material, "note": note})
        index.append(entry)
    with open(os.path.join(args.out, "index.json"), "w") as f:
        f.write(json.dumps({"schema_version": 1, "objects": index}, indent=2) + "\n")
    print("wrote %d objects to %s" % (len(index), os.path.normpath(args.out)))


if __name__ == "__main__":
    main()
