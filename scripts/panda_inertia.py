#!/usr/bin/env python3
"""print <inertial> elements for assets/robots/panda/panda.urdf.

masses: the identified link masses of Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic
identification of the Franka Emika Panda robot with retrieval of feasible parameters using
penalty-based optimization", IEEE RA-L 4(4), 2019 (table of feasible parameters); the hand's
0.73 kg and the fingers' 0.015 kg from Franka's franka_description.
centre of mass and inertia: a uniform solid over the link's collision primitives in the urdf
(cylinders, boxes), scaled to the mass: an approximation, documented as such in docs/execute.md.
usage: scripts/panda_inertia.py [assets/robots/panda/panda.urdf]
"""
import math
import sys
import xml.etree.ElementTree as ET

MASS_KG = {
    "panda_link0": 2.814,  # not identified (the base is fixed); franka_description's value
    "panda_link1": 4.970684,
    "panda_link2": 0.646926,
    "panda_link3": 3.228604,
    "panda_link4": 3.587895,
    "panda_link5": 1.225946,
    "panda_link6": 1.666555,
    "panda_link7": 0.735522,
    "panda_hand": 0.73,
    "panda_leftfinger": 0.015,
    "panda_rightfinger": 0.015,
}


def rot(rpy):
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "assets/robots/panda/panda.urdf"
    root = ET.parse(path).getroot()
    for link in root.findall("link"):
        name = link.get("name")
        if name not in MASS_KG:
            continue
        parts = []  # (volume, centre, local inertia per unit mass diag, rotation)
        for c in link.findall("collision"):
            o = c.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            g = c.find("geometry")[0]
            if g.tag == "cylinder":
                r, h = float(g.get("radius")), float(g.get("length"))
                vol = math.pi * r * r * h
                d = [(3 * r * r + h * h) / 12, (3 * r * r + h * h) / 12, r * r / 2]
            elif g.tag == "box":
                sx, sy, sz = (float(v) for v in g.get("size").split())
                vol = sx * sy * sz
                d = [(sy * sy + sz * sz) / 12, (sx * sx + sz * sz) / 12, (sx * sx + sy * sy) / 12]
            elif g.tag == "sphere":
                r = float(g.get("radius"))
                vol = 4 / 3 * math.pi * r ** 3
                d = [2 * r * r / 5] * 3
            else:
                raise SystemExit(f"{path}: link {name}: no inertia for geometry {g.tag}")
            parts.append((vol, xyz, d, rot(rpy)))
        m = MASS_KG[name]
        vtot = sum(p[0] for p in parts)
        com = [sum(p[0] * p[1][i] for p in parts) / vtot for i in range(3)]
        inertia = [[0.0] * 3 for _ in range(3)]
        for vol, c, d, R in parts:
            mi = m * vol / vtot
            # R diag(d) R^T * mi, plus the parallel-axis term
            for i in range(3):
                for j in range(3):
                    inertia[i][j] += mi * sum(R[i][k] * d[k] * R[j][k] for k in range(3))
            r = [c[i] - com[i] for i in range(3)]
            rr = sum(x * x for x in r)
            for i in range(3):
                for j in range(3):
                    inertia[i][j] += mi * ((rr if i == j else 0.0) - r[i] * r[j])
        f = lambda x: f"{x:.6g}"
        print(f'  <!-- {name} -->')
        print(f'    <inertial><origin xyz="{f(com[0])} {f(com[1])} {f(com[2])}"/><mass value="{f(m)}"/>'
              f'<inertia ixx="{f(inertia[0][0])}" ixy="{f(inertia[0][1])}" ixz="{f(inertia[0][2])}" '
              f'iyy="{f(inertia[1][1])}" iyz="{f(inertia[1][2])}" izz="{f(inertia[2][2])}"/></inertial>')


if __name__ == "__main__":
    main()
