#!/usr/bin/env python3
"""Writes the low-poly visual mesh of the paper's 25 x 25 cm robot: paper-25cm.obj + .mtl.

Fredslund & Mataric ran their Stage experiments with robots of 25 x 25 cm (section 4.1) and
the same sensors as their Pioneers (camera, laser, sonar, radio). This robot keeps the
Pioneer's sensors, heights and limits (pioneer2dx.yaml) on that footprint, so that only the
geometry differs. Body frame B (metres): origin on the floor below the midpoint of the drive
axle, x forward, y left, z up. The figures match paper-25cm.yaml:

  chassis   red bevelled body, the collision box's footprint, x -0.155..0.095, |y| <= 0.125,
            z 0.05..0.19
  wheels    black 12-sided cylinders, radius 0.05, width 0.03, at y = +-0.095
  caster    rear ball (r 0.025 at [-0.12, 0, 0.025])
  laser     small grey box at the front of the top; its scan plane (laser_mount_m =
            [0.07, 0, 0.17]) lies inside the body so that it sees other robots' bodies
  post      the camera's column, top to the pan unit
  ptz_*     the panning head and lens; pan axis the vertical through [0.05, 0, 0.36], the optical
            centre is that point and the lens looks along +x
  mast      thin post at the chassis centre (x = -0.03), top to marker, carrying
  marker    the colour marker, as on the Pioneer: a 16-sided cylinder, r 0.05, z 0.38..0.50

It also writes paper-25cm-far.obj, the body parts as boxes (build_far), drawn for a robot a few
pixels tall in an image.

The geometry helpers are the Pioneer generator's (models/pioneer2dx/generate_mesh.py).
Run:  python3 models/paper-25cm/generate_mesh.py   (writes beside this script)
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # no __pycache__ in models/
sys.path.insert(0, os.path.join(HERE, "..", "pioneer2dx"))
import generate_mesh as g  # noqa: E402  (the Pioneer's helpers)

MATERIALS = {
    # The Pioneer's red: its hue lies outside the markers' (45..315 deg, model/marker_color.cc), so
    # that no blob detector takes a body for a marker (a blue body read as robot 3's marker).
    "body_red": ((0.70, 0.05, 0.04), (0.25, 0.25, 0.25), 32.0),
    "tyre_black": ((0.04, 0.04, 0.04), (0.08, 0.08, 0.08), 8.0),
    "caster_grey": ((0.25, 0.25, 0.25), (0.30, 0.30, 0.30), 32.0),
    "laser_grey": ((0.30, 0.32, 0.36), (0.15, 0.15, 0.15), 16.0),
    "camera_grey": ((0.62, 0.62, 0.60), (0.20, 0.20, 0.20), 24.0),
    "lens_black": ((0.03, 0.03, 0.03), (0.50, 0.50, 0.50), 64.0),
    "mast_grey": ((0.45, 0.45, 0.47), (0.30, 0.30, 0.30), 32.0),
    "marker_white": ((1.00, 1.00, 1.00), (0.02, 0.02, 0.02), 8.0),
}


def build():
    parts = []
    body = g.Part("chassis", "body_red")
    g.add_prism(body, g.bevelled_rect(-0.155, 0.095, -0.125, 0.125, 0.03), 0.05, 0.19)
    body.check_winding((-0.03, 0.0, 0.12))
    parts.append(body)

    for side, y in (("left", 0.095), ("right", -0.095)):
        wheel = g.Part(f"wheel_{side}", "tyre_black")
        g.add_cylinder(wheel, (0.0, y, 0.05), "y", 0.05, 0.03, 12)
        wheel.check_winding((0.0, y, 0.05))
        parts.append(wheel)

    caster = g.Part("caster", "caster_grey")
    g.add_sphere(caster, (-0.12, 0.0, 0.025), 0.025, 6, 3)
    caster.check_winding((-0.12, 0.0, 0.025))
    parts.append(caster)

    laser = g.Part("laser", "laser_grey")
    g.add_box(laser, (0.035, -0.04, 0.19), (0.095, 0.04, 0.25))
    laser.check_winding((0.065, 0.0, 0.22))
    parts.append(laser)

    post = g.Part("camera_post", "camera_grey")
    g.add_box(post, (0.04, -0.01, 0.25), (0.06, 0.01, 0.335))
    post.check_winding((0.05, 0.0, 0.29))
    parts.append(post)
    # The head stays below the marker (z < 0.38) however it pans.
    head = g.Part("ptz_head", "camera_grey")
    g.add_box(head, (0.02, -0.03, 0.335), (0.08, 0.03, 0.375))
    head.check_winding((0.05, 0.0, 0.355))
    parts.append(head)
    lens = g.Part("ptz_lens", "lens_black")
    g.add_cylinder(lens, (0.085, 0.0, 0.36), "x", 0.015, 0.02, 8)
    lens.check_winding((0.085, 0.0, 0.36))
    parts.append(lens)

    mast = g.Part("mast", "mast_grey")
    g.add_cylinder(mast, (-0.03, 0.0, 0.285), "z", 0.01, 0.19, 6, caps=False)
    mast.check_winding((-0.03, 0.0, 0.285))
    parts.append(mast)

    marker = g.Part("marker", "marker_white")
    g.add_cylinder(marker, (-0.03, 0.0, 0.44), "z", 0.05, 0.12, 16)
    marker.check_winding((-0.03, 0.0, 0.44))
    parts.append(marker)
    return parts


def build_far():
    """The far body (paper-25cm-far.obj, paper-25cm.yaml's far_visual): the body parts of build()
    as boxes and a prism, for robots a few pixels tall in an image, as the Pioneer's
    (build_far there). Faces a camera above the chassis never sees are left out (the chassis'
    underside, the wheels' tops inside it, the laser's bottom on it). The wheels and caster keep
    only what shows below the chassis (z < 0.05), their boxes' corners 2 cm outside the round
    parts; the caster stays (5 cm, over 1 px at the far distance)."""
    parts = []
    body = g.Part("chassis", "body_red")
    g.add_prism(body, g.bevelled_rect(-0.155, 0.095, -0.125, 0.125, 0.03), 0.05, 0.19,
                bottom=False)
    parts.append(body)
    for side, y in (("left", 0.095), ("right", -0.095)):
        wheel = g.Part(f"wheel_{side}", "tyre_black")
        g.add_box(wheel, (-0.05, y - 0.015, 0.0), (0.05, y + 0.015, 0.05), omit=("+z", "-z"))
        parts.append(wheel)
    caster = g.Part("caster", "caster_grey")
    g.add_box(caster, (-0.145, -0.025, 0.0), (-0.095, 0.025, 0.05), omit=("+z", "-z"))
    parts.append(caster)
    laser = g.Part("laser", "laser_grey")
    g.add_box(laser, (0.035, -0.04, 0.19), (0.095, 0.04, 0.25), omit=("-z",))
    parts.append(laser)
    post = g.Part("camera_post", "camera_grey")
    g.add_box(post, (0.04, -0.01, 0.25), (0.06, 0.01, 0.335), omit=("-z", "+z"))
    parts.append(post)
    mast = g.Part("mast", "mast_grey")
    g.add_box(mast, (-0.04, -0.01, 0.19), (-0.02, 0.01, 0.38), omit=("-z", "+z"))
    parts.append(mast)
    return parts


def main():
    parts = build()
    total = sum(len(p.tris) for p in parts)
    for p in parts:
        print(f"{p.name:14s} {len(p.tris):4d} triangles")
    print(f"{'total':14s} {total:4d} triangles")
    if total > 600:
        sys.exit(f"error: {total} triangles exceed the budget of 600")
    g.write(parts, os.path.join(HERE, "paper-25cm.obj"), os.path.join(HERE, "paper-25cm.mtl"),
            label="paper-25cm", materials=MATERIALS)
    far = build_far()
    print(f"{'far body':14s} {sum(len(p.tris) for p in far):4d} triangles")
    g.write(far, os.path.join(HERE, "paper-25cm-far.obj"), os.path.join(HERE, "paper-25cm.mtl"),
            label="paper-25cm far body", write_mtl=False)


if __name__ == "__main__":
    main()
