#!/usr/bin/env python3
"""Writes the low-poly visual mesh of the Pioneer 2-DX: pioneer2dx.obj + pioneer2dx.mtl.

Body frame B (metres): origin on the floor below the midpoint of the drive axle, x forward,
y left, z up. The figures match pioneer2dx.yaml (collision box, wheels, caster, sensor mounts):

  chassis   red octagonal body between the wheels, z 0.06..0.20 (6 cm ground clearance)
  deck      red bevelled top plate over body and wheels, 0.44 x 0.38, top at z = 0.22
  wheels    black 12-sided cylinders, radius 0.0825, width 0.047, at y = +-0.165
  caster    rear ball (r 0.03 at [-0.20, 0, 0.03]) and its fork
  laser     SICK LMS200, blue-grey box at the front of the deck. The real unit is 0.185 m tall;
            here it is 0.10 m so that the PTZ camera on top of it has its optical centre at
            camera_mount_m = [0.13, 0, 0.36] (the yaml's figure wins over the datasheet).
  camera    fixed grey base of the Sony EVI-D30 on the laser (a body part)
  ptz_*     the panning head and its lens; the pan axis is the vertical through [0.13, 0, 0.36],
            the optical centre is that point and the lens looks along +x
  mast      thin grey post at the robot's centre (x = -0.04), deck to marker, carrying
  marker    the colour marker: a 16-sided vertical cylinder, r 0.05, z 0.38..0.50, above every
            robot's camera height so that it is seen from all sides; its white Kd is replaced by
            the robot's id colour in the renderer

Parts whose names start with "ptz" pan with the camera, parts starting with "marker" get the id
colour. Boxes have flat normals, cylinder sides smooth ones. Triangles are wound
counter-clockwise seen from outside (the renderer culls back faces). Standard library only.
Run:  python3 models/pioneer2dx/generate_mesh.py   (writes beside this script)
"""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# name: (Kd, Ks, Ns)
MATERIALS = {
    "pioneer_red": ((0.70, 0.05, 0.04), (0.25, 0.25, 0.25), 32.0),
    "tyre_black": ((0.04, 0.04, 0.04), (0.08, 0.08, 0.08), 8.0),
    "caster_grey": ((0.25, 0.25, 0.25), (0.30, 0.30, 0.30), 32.0),
    "sick_bluegrey": ((0.30, 0.32, 0.36), (0.15, 0.15, 0.15), 16.0),
    "sick_window": ((0.02, 0.02, 0.03), (0.40, 0.40, 0.40), 64.0),
    "camera_grey": ((0.62, 0.62, 0.60), (0.20, 0.20, 0.20), 24.0),
    "lens_black": ((0.03, 0.03, 0.03), (0.50, 0.50, 0.50), 64.0),
    "mast_grey": ((0.45, 0.45, 0.47), (0.30, 0.30, 0.30), 32.0),
    "marker_white": ((1.00, 1.00, 1.00), (0.02, 0.02, 0.02), 8.0),
}


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def unit(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n)


class Part:
    """One named OBJ object: vertices carry their own normal; triangles index them."""

    def __init__(self, name, material):
        self.name = name
        self.material = material
        self.verts = []  # (position, normal)
        self.tris = []

    def vertex(self, p, n):
        self.verts.append((tuple(p), unit(n)))
        return len(self.verts) - 1

    def flat_polygon(self, pts):
        """A planar convex polygon, counter-clockwise seen from its outside; flat normal."""
        n = unit(cross(sub(pts[1], pts[0]), sub(pts[2], pts[0])))
        idx = [self.vertex(p, n) for p in pts]
        for i in range(1, len(idx) - 1):
            self.tris.append((idx[0], idx[i], idx[i + 1]))

    def check_winding(self, inside):
        """Every triangle must face away from a point inside the (convex) part."""
        for a, b, c in self.tris:
            pa, pb, pc = self.verts[a][0], self.verts[b][0], self.verts[c][0]
            n = cross(sub(pb, pa), sub(pc, pa))
            if dot(n, sub(pa, inside)) <= 0.0:
                raise RuntimeError(f"{self.name}: triangle wound inward")


def add_box(part, lo, hi, omit=()):
    """Axis-aligned box; `omit` names faces ("+z", "-z", ...) that are never seen."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    faces = {
        "+x": [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
        "-x": [(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)],
        "+y": [(x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1)],
        "-y": [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
        "+z": [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
        "-z": [(x0, y1, z0), (x1, y1, z0), (x1, y0, z0), (x0, y0, z0)],
    }
    for name, f in faces.items():
        if name not in omit:
            part.flat_polygon(f)


def add_prism(part, outline_xy, z0, z1, bottom=True):
    """Vertical prism over a convex outline given counter-clockwise seen from above; flat sides."""
    n = len(outline_xy)
    for i in range(n):
        ax, ay = outline_xy[i]
        bx, by = outline_xy[(i + 1) % n]
        part.flat_polygon([(ax, ay, z0), (bx, by, z0), (bx, by, z1), (ax, ay, z1)])
    part.flat_polygon([(x, y, z1) for x, y in outline_xy])
    if bottom:
        part.flat_polygon([(x, y, z0) for x, y in reversed(outline_xy)])


def bevelled_rect(x0, x1, y0, y1, bevel):
    """Octagonal outline: a rectangle with its corners cut at 45 degrees, counter-clockwise."""
    b = bevel
    return [
        (x1 - b, y0), (x1, y0 + b), (x1, y1 - b), (x1 - b, y1),
        (x0 + b, y1), (x0, y1 - b), (x0, y0 + b), (x0 + b, y0),
    ]


def add_cylinder(part, centre, axis, radius, length, sides, phase=0.0, caps=True):
    """Cylinder with smooth side normals and flat caps. axis: 'x', 'y' or 'z'."""
    # Orthonormal (u, v, w) with w along the axis and u x v = w (right-handed).
    frames = {
        "x": ((0, 1, 0), (0, 0, 1), (1, 0, 0)),
        "y": ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
        "z": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    }
    u, v, w = frames[axis]

    def at(angle, t):
        c, s = math.cos(angle) * radius, math.sin(angle) * radius
        return tuple(centre[k] + c * u[k] + s * v[k] + t * w[k] for k in range(3))

    def radial(angle):
        c, s = math.cos(angle), math.sin(angle)
        return tuple(c * u[k] + s * v[k] for k in range(3))

    h = length / 2.0
    angles = [phase + 2.0 * math.pi * i / sides for i in range(sides)]
    bottom = [part.vertex(at(a, -h), radial(a)) for a in angles]
    top = [part.vertex(at(a, h), radial(a)) for a in angles]
    for i in range(sides):
        j = (i + 1) % sides
        part.tris.append((bottom[i], bottom[j], top[j]))
        part.tris.append((bottom[i], top[j], top[i]))
    if caps:
        part.flat_polygon([at(a, h) for a in angles])
        part.flat_polygon([at(a, -h) for a in reversed(angles)])


def add_sphere(part, centre, radius, slices, stacks):
    """UV sphere with smooth normals."""

    def point(i, j):
        theta = math.pi * j / stacks  # 0 at the top
        phi = 2.0 * math.pi * i / slices
        n = (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta))
        return tuple(centre[k] + radius * n[k] for k in range(3)), n

    rows = []
    for j in range(stacks + 1):
        if j in (0, stacks):
            p, n = point(0, j)
            rows.append([part.vertex(p, n)] * slices)
        else:
            rows.append([part.vertex(*point(i, j)) for i in range(slices)])
    for j in range(stacks):
        for i in range(slices):
            k = (i + 1) % slices
            a, b, c, d = rows[j][i], rows[j][k], rows[j + 1][k], rows[j + 1][i]
            if j != 0:
                part.tris.append((a, d, b))
            if j != stacks - 1:
                part.tris.append((b, d, c))


def build():
    parts = []

    # Chassis between the wheels (inner tyre faces at |y| = 0.165 - 0.0235 = 0.1415).
    chassis = Part("chassis", "pioneer_red")
    add_prism(chassis, bevelled_rect(-0.25, 0.17, -0.135, 0.135, 0.05), 0.06, 0.20)
    chassis.check_winding((-0.04, 0.0, 0.13))
    parts.append(chassis)

    # Top plate: the collision box's footprint, 44 x 38 cm, x -0.26..0.18, top at 22 cm.
    deck = Part("deck", "pioneer_red")
    add_prism(deck, bevelled_rect(-0.26, 0.18, -0.19, 0.19, 0.07), 0.20, 0.22)
    deck.check_winding((-0.04, 0.0, 0.21))
    parts.append(deck)

    for side, y in (("left", 0.165), ("right", -0.165)):
        wheel = Part(f"wheel_{side}", "tyre_black")
        add_cylinder(wheel, (0.0, y, 0.0825), "y", 0.0825, 0.047, 12)
        wheel.check_winding((0.0, y, 0.0825))
        parts.append(wheel)

    caster = Part("caster", "caster_grey")
    add_sphere(caster, (-0.20, 0.0, 0.03), 0.03, 6, 3)
    caster.check_winding((-0.20, 0.0, 0.03))
    parts.append(caster)
    fork = Part("caster_fork", "caster_grey")
    add_box(fork, (-0.215, -0.02, 0.045), (-0.185, 0.02, 0.06))
    fork.check_winding((-0.20, 0.0, 0.05))
    parts.append(fork)

    laser = Part("laser", "sick_bluegrey")
    add_box(laser, (0.045, -0.078, 0.22), (0.200, 0.078, 0.32))
    laser.check_winding((0.12, 0.0, 0.27))
    parts.append(laser)
    # The scan window: a dark quad 1 mm in front of the laser's face.
    window = Part("laser_window", "sick_window")
    window.flat_polygon([(0.201, -0.06, 0.24), (0.201, 0.06, 0.24), (0.201, 0.06, 0.28),
                         (0.201, -0.06, 0.28)])
    window.check_winding((0.19, 0.0, 0.26))
    parts.append(window)

    # EVI-D30: the base is fixed, the head (pan axis through x = 0.13, y = 0) turns.
    base = Part("camera_base", "camera_grey")
    add_box(base, (0.08, -0.06, 0.32), (0.18, 0.06, 0.33))
    base.check_winding((0.13, 0.0, 0.325))
    parts.append(base)
    head = Part("ptz_head", "camera_grey")
    add_box(head, (0.085, -0.055, 0.33), (0.175, 0.055, 0.39))
    head.check_winding((0.13, 0.0, 0.36))
    parts.append(head)
    lens = Part("ptz_lens", "lens_black")
    add_cylinder(lens, (0.1875, 0.0, 0.36), "x", 0.022, 0.025, 8)
    lens.check_winding((0.1875, 0.0, 0.36))
    parts.append(lens)

    # Its ends are hidden inside the deck and the marker: no caps.
    mast = Part("mast", "mast_grey")
    add_cylinder(mast, (-0.04, 0.0, 0.30), "z", 0.01, 0.16, 6, caps=False)
    mast.check_winding((-0.04, 0.0, 0.30))
    parts.append(mast)

    marker = Part("marker", "marker_white")
    add_cylinder(marker, (-0.04, 0.0, 0.44), "z", 0.05, 0.12, 16)
    marker.check_winding((-0.04, 0.0, 0.44))
    parts.append(marker)
    return parts


def build_far():
    """The far body (pioneer2dx-far.obj, pioneer2dx.yaml's far_visual): the body parts of build()
    as boxes and prisms, for robots a few pixels tall in an image. Every vertex lies within
    the full body's radius and height (the loader checks); faces that a camera above the deck
    never sees (undersides resting on a part below, the chassis top under the deck) are left
    out; the caster and its fork, under 1 px there, are left out."""
    parts = []
    chassis = Part("chassis", "pioneer_red")
    add_box(chassis, (-0.25, -0.135, 0.06), (0.17, 0.135, 0.20), omit=("+z",))
    parts.append(chassis)
    deck = Part("deck", "pioneer_red")
    add_prism(deck, bevelled_rect(-0.26, 0.18, -0.19, 0.19, 0.07), 0.20, 0.22, bottom=False)
    parts.append(deck)
    for side, y in (("left", 0.165), ("right", -0.165)):
        wheel = Part(f"wheel_{side}", "tyre_black")
        add_box(wheel, (-0.0825, y - 0.0235, 0.0), (0.0825, y + 0.0235, 0.165))
        parts.append(wheel)
    laser = Part("laser", "sick_bluegrey")
    add_box(laser, (0.045, -0.078, 0.22), (0.200, 0.078, 0.32), omit=("-z",))
    parts.append(laser)
    window = Part("laser_window", "sick_window")
    window.flat_polygon([(0.201, -0.06, 0.24), (0.201, 0.06, 0.24), (0.201, 0.06, 0.28),
                         (0.201, -0.06, 0.28)])
    parts.append(window)
    base = Part("camera_base", "camera_grey")
    add_box(base, (0.08, -0.06, 0.32), (0.18, 0.06, 0.33), omit=("-z",))
    parts.append(base)
    mast = Part("mast", "mast_grey")
    add_box(mast, (-0.05, -0.01, 0.22), (-0.03, 0.01, 0.38), omit=("-z", "+z"))
    parts.append(mast)
    return parts


def fmt(x):
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write(parts, obj_path, mtl_path, label="Pioneer 2-DX", materials=None, write_mtl=True):
    """The OBJ and its MTL; `label` names the model in their headers (other models' generators
    call this with their own label and materials)."""
    mtl_name = os.path.basename(mtl_path)
    with open(mtl_path if write_mtl else os.devnull, "w", newline="\n") as f:
        f.write(f"# {label} materials, written by generate_mesh.py (linear RGB)\n")
        for name, (kd, ks, ns) in (materials or MATERIALS).items():
            f.write(f"\nnewmtl {name}\n")
            f.write("Ka 0 0 0\n")
            f.write("Kd " + " ".join(fmt(c) for c in kd) + "\n")
            f.write("Ks " + " ".join(fmt(c) for c in ks) + "\n")
            f.write(f"Ns {fmt(ns)}\n")
            f.write("d 1\nillum 2\n")

    with open(obj_path, "w", newline="\n") as f:
        f.write(f"# {label} low-poly visual mesh, written by generate_mesh.py; do not edit.\n")
        f.write("# Body frame: x forward, y left, z up, metres, origin on the floor under the\n")
        f.write("# drive-axle midpoint. Parts ptz* pan with the camera; marker* get the id colour.\n")
        f.write(f"mtllib {mtl_name}\n")
        base = 1
        for p in parts:
            f.write(f"\no {p.name}\ng {p.name}\nusemtl {p.material}\n")
            for pos, _ in p.verts:
                f.write("v " + " ".join(fmt(c) for c in pos) + "\n")
            for _, n in p.verts:
                f.write("vn " + " ".join(fmt(c) for c in n) + "\n")
            for tri in p.tris:
                f.write("f " + " ".join(f"{base + i}//{base + i}" for i in tri) + "\n")
            base += len(p.verts)


def main():
    parts = build()
    total = 0
    for p in parts:
        print(f"{p.name:14s} {len(p.tris):4d} triangles")
        total += len(p.tris)
    print(f"{'total':14s} {total:4d} triangles")
    if total > 600:
        sys.exit(f"error: {total} triangles exceed the budget of 600")
    write(parts, os.path.join(HERE, "pioneer2dx.obj"), os.path.join(HERE, "pioneer2dx.mtl"))
    far = build_far()
    print(f"{'far body':14s} {sum(len(p.tris) for p in far):4d} triangles")
    write(far, os.path.join(HERE, "pioneer2dx-far.obj"), os.path.join(HERE, "pioneer2dx.mtl"),
          label="Pioneer 2-DX far body", write_mtl=False)


if __name__ == "__main__":
    main()
