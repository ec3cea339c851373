"""The figures of one run directory: the overhead trajectories in the style of the paper's
Figures 4, 5 and 7, formation keeping along conductor travel, per-robot link errors, and
vision's and the oracle's bearing errors."""
import math
import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import patches, transforms

from . import data, style


class Run:
    """The output files of one run directory."""

    def __init__(self, path):
        self.path = path
        self.summary = data.read_json(os.path.join(path, "summary.json"))
        world = os.path.join(path, "world.json")
        self.world = data.read_json(world) if os.path.exists(world) else None
        self.trajectory = data.read_csv(os.path.join(path, "trajectory.csv"))
        self.formation = data.read_csv(os.path.join(path, "formation.csv"))
        self.links = data.read_csv(os.path.join(path, "links.csv"))
        self.perception = data.read_csv(os.path.join(path, "perception.csv"))

    def robot_ids(self):
        return sorted({int(i) for i in self.trajectory["id"]}) if self.trajectory else []


def robot_colour(ids, rid):
    return plt.get_cmap("tab10")(ids.index(rid) % 10)


def formed_moments(run):
    """(t, conductor travel, phase) where each formation phase formed (its ft2)."""
    f = run.formation
    out = []
    if not f or len(f["t"]) == 0:
        return out
    for phase, ft2 in enumerate(run.summary.get("ft2_m", []), start=1):
        if ft2 is None:
            continue
        hit = np.nonzero((f["conductor_travel_m"] >= ft2 - 1e-6) & (f["in_formation"] > 0))[0]
        if len(hit):
            out.append((float(f["t"][hit[0]]), float(ft2), phase))
    return out


def _poses_at(traj, t):
    """{id: (x, y, yaw, friend, conductor)} at the last row at or before t."""
    poses = {}
    rows = np.nonzero((traj["t"] <= t + 1e-9) & (traj["alive"] > 0))[0]
    for i in rows:
        poses[int(traj["id"][i])] = (traj["x"][i], traj["y"][i], traj["yaw"][i],
                                     int(traj["friend"][i]), traj["role"][i] == "conductor")
    return poses


def _draw_obstacles(ax, world):
    for o in world.get("obstacles", []) if world else []:
        at = transforms.Affine2D().rotate(o["yaw_rad"]).translate(o["x_m"], o["y_m"])
        if o["shape"] == "box":
            sx, sy = o["size_m"][0], o["size_m"][1]
            p = patches.Rectangle((-sx / 2, -sy / 2), sx, sy)
        elif o["shape"] == "cylinder":
            p = patches.Circle((0, 0), o["radius_m"])
        elif "min_m" in o:
            (x0, y0), (x1, y1) = o["min_m"], o["max_m"]
            p = patches.Rectangle((x0, y0), x1 - x0, y1 - y0)
        else:
            continue
        p.set(facecolor="0.55", edgecolor="0.25", linewidth=0.6, zorder=2,
              transform=at + ax.transData)
        ax.add_patch(p)


def _draw_robot(ax, world, pose, colour, strong):
    x, y, yaw = pose[0], pose[1], pose[2]
    robot = (world or {}).get("robot", {})
    cx, cy = robot.get("chassis_center_B_m", [-0.04, 0.0])
    hx, hy = robot.get("chassis_half_size_m", [0.22, 0.19])
    at = transforms.Affine2D().rotate(yaw).translate(x, y) + ax.transData
    body = patches.Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, transform=at, zorder=4,
                             facecolor=colour if strong else "none", edgecolor=colour,
                             alpha=0.9 if strong else 0.6, linewidth=0.8)
    ax.add_patch(body)
    # heading: an arrow from the body centre to its front
    ax.add_patch(patches.FancyArrow(0.0, 0.0, hx + 0.05, 0.0, width=0.02, head_width=0.09,
                                    head_length=0.07, length_includes_head=True, transform=at,
                                    color="black" if strong else colour, zorder=5, linewidth=0))


def overhead(run, figdir, relto):
    traj = run.trajectory
    ids = run.robot_ids()
    xs, ys = traj["x"], traj["y"]
    width = float(np.ptp(xs)) + 2.0
    height = float(np.ptp(ys)) + 2.0
    fig_w = 10.0
    fig_h = min(7.0, max(3.0, fig_w * height / max(width, 1e-6) + 1.0))
    fig, ax = plt.subplots(figsize=(fig_w, fig_h))
    _draw_obstacles(ax, run.world)
    t_end = float(traj["t"].max())
    step = max(2.0, round(t_end / 10.0))
    snapshots = list(np.arange(0.0, t_end + 1e-9, step))
    formed = formed_moments(run)
    events = {round(e["t_s"], 3) for e in run.summary.get("events", [])}
    moments = sorted({round(t, 3) for t, _, _ in formed} | events | {round(t_end, 3)})
    for rid in ids:
        sel = traj["id"] == rid
        alive = traj["alive"][sel] > 0
        x = np.where(alive, traj["x"][sel], np.nan)
        y = np.where(alive, traj["y"][sel], np.nan)
        c = robot_colour(ids, rid)
        ax.plot(x, y, color=c, linewidth=1.0, label=f"robot {rid}", zorder=3)
    for t in snapshots:
        for rid, pose in _poses_at(traj, t).items():
            _draw_robot(ax, run.world, pose, robot_colour(ids, rid), strong=False)
    for t in moments:  # friend links and filled robots at the chosen moments
        poses = _poses_at(traj, t)
        for rid, pose in poses.items():
            _draw_robot(ax, run.world, pose, robot_colour(ids, rid), strong=True)
            if pose[3] in poses:
                fx, fy = poses[pose[3]][0], poses[pose[3]][1]
                ax.plot([pose[0], fx], [pose[1], fy], color="0.2", linestyle="--",
                        linewidth=0.8, zorder=6)
    _mark_conductor_moments(ax, run, traj, formed)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlim(float(xs.min()) - 1.0, float(xs.max()) + 1.0)
    ax.set_ylim(float(ys.min()) - 1.0, float(ys.max()) + 1.0)
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_title(f"{run.summary['world']}, seed {run.summary['seed']}: paths, robots every "
                 f"{step:g} s; friend links (dashed) where a phase formed, at events, at the end")
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return style.save(fig, figdir, "trajectories",
                      "Overhead view (as the paper's Figures 4, 5 and 7): each robot's path, its "
                      f"body and heading every {step:g} s, obstacles in grey; filled robots and "
                      "dashed friend links where each formation phase formed (star), at each "
                      "event (triangle, at the conductor) and at the end.", relto)


def _conductor_xy(traj, t):
    rows = np.nonzero((traj["t"] <= t + 1e-9) & (traj["role"] == "conductor"))[0]
    if not len(rows):
        return None
    return traj["x"][rows[-1]], traj["y"][rows[-1]]


def _mark_conductor_moments(ax, run, traj, formed):
    for t, ft2, phase in formed:
        xy = _conductor_xy(traj, t)
        if xy:
            ax.plot(*xy, marker="*", markersize=14, color="gold", markeredgecolor="black",
                    zorder=7)
            ax.annotate(f"phase {phase} formed, ft2 {ft2:.1f} m", xy, xytext=(6, 8),
                        textcoords="offset points", fontsize=8, zorder=8)
    for e in run.summary.get("events", []):
        xy = _conductor_xy(traj, e["t_s"])
        if xy:
            ax.plot(*xy, marker="v", markersize=9, color="crimson", zorder=7)
            ax.annotate(e["action"], xy, xytext=(6, -12), textcoords="offset points",
                        fontsize=8, color="crimson", zorder=8)


def _finite(v):
    return np.where(np.isfinite(v), v, np.nan)


def formation_keeping(run, figdir, relto):
    f = run.formation
    travel = f["conductor_travel_m"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    ax = axes[0]
    inf = f["in_formation"] > 0
    ax.fill_between(travel, 0, 100, where=inf, step="post", color="tab:green", alpha=0.25,
                    linewidth=0, label="in formation (Definition 1)")
    ft2 = run.summary.get("ft2_m") or [None]
    if ft2[0] is not None:
        after = travel >= ft2[0]
        cum = np.cumsum(np.where(after, inf, 0)) / np.maximum(np.cumsum(after), 1) * 100
        ax.plot(travel, np.where(after, cum, np.nan), color="tab:green",
                label="% in formation after ft2")
    ax.set_ylim(0, 105)
    ax.set_ylabel("%")
    eval_ = (run.world or {}).get("evaluation", {})
    d = (run.world or {}).get("formation", {}).get("d_desired_m")
    pairs = [("dispersion_margin_m", "dispersion"), ("shape_distance_margin_m", "shape distance")]
    _margins(axes[1], travel, f, pairs, 1.0, "margin, m (symlog)", 0.1)
    angles = [("shape_angle_margin_rad", "shape angle"), ("orientation_margin_rad", "orientation")]
    _margins(axes[2], travel, f, angles, 180 / math.pi, "margin, deg (symlog)", 10.0)
    for a in axes:
        _phase_lines(a, run)
    axes[0].legend(loc="lower right")
    axes[2].set_xlabel("conductor travel, m")
    tol = ""
    if d and eval_:
        tol = (f" (tolerances: eps_d1 {eval_['eps_d1_frac'] * d:.3f} m, eps_a "
               f"{math.degrees(eval_['eps_a_rad']):.1f} deg)")
    axes[0].set_title("Formation keeping along conductor travel" + tol)
    return style.save(fig, figdir, "formation",
                      "Top: where Definition 1 holds (shaded) and the running % in formation "
                      "after ft2. Below: each criterion's margin (tolerance minus worst value; "
                      "above 0 passes; gaps where it cannot be judged). Vertical lines: ft2 per "
                      "phase (green), events (red).", relto)


def _margins(ax, travel, f, columns, scale, ylabel, linthresh):
    """Margins on a symmetric log scale: linear within +-linthresh (about the tolerance), where
    passing and failing are told apart, logarithmic beyond (far from formed)."""
    for col, label in columns:
        ax.plot(travel, _finite(f[col]) * scale, linewidth=0.9, label=label)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_yscale("symlog", linthresh=linthresh)
    ax.set_ylabel(ylabel)
    ax.legend(loc="lower right")


def _phase_lines(ax, run):
    for ft2 in run.summary.get("ft2_m", []):
        if ft2 is not None:
            ax.axvline(ft2, color="tab:green", linestyle=":", linewidth=1)
    for e in run.summary.get("events", []):
        ax.axvline(e["conductor_travel_m"], color="crimson", linestyle="--", linewidth=0.8)


def link_errors(run, figdir, relto):
    lk = run.links
    ids = run.robot_ids()
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True)
    for rid in sorted({int(i) for i in lk["id"]}):
        sel = lk["id"] == rid
        c = robot_colour(ids, rid)
        axes[0].plot(lk["t"][sel], lk["distance_error_m"][sel], color=c, linewidth=0.9,
                     label=f"robot {rid}")
        axes[1].plot(lk["t"][sel], np.degrees(lk["bearing_error_rad"][sel]), color=c,
                     linewidth=0.9)
    eval_ = (run.world or {}).get("evaluation", {})
    d = (run.world or {}).get("formation", {}).get("d_desired_m")
    if eval_ and d:
        for sign in (-1, 1):
            axes[0].axhline(sign * eval_["eps_d1_frac"] * d, color="0.4", linestyle=":")
            axes[1].axhline(sign * math.degrees(eval_["eps_a_rad"]), color="0.4", linestyle=":")
    axes[0].set_ylabel("distance error, m")
    axes[1].set_ylabel("bearing error, deg")
    axes[1].set_xlabel("time, s")
    axes[0].legend(loc="upper right", ncol=min(len(ids), 6))
    axes[0].set_title("Each follower against its friend in the true chain: distance minus d, "
                      "bearing minus camangle")
    return style.save(fig, figdir, "link-errors",
                      "Per-robot distance and bearing error to its friend over time "
                      "(links.csv); dotted: Definition 1's tolerances eps_d1 and eps_a.", relto)


def perception_errors(run, figdir, relto):
    p = run.perception
    ids = run.robot_ids()
    fig, axes = plt.subplots(2, 1, figsize=(10, 5.5), sharex=True, sharey=True)
    for ax, col, name in ((axes[0], "bearing_error_rad", "vision (pixels)"),
                          (axes[1], "oracle_bearing_error_rad", "oracle (geometric)")):
        for rid in sorted({int(i) for i in p["id"]}):
            sel = p["id"] == rid
            ax.plot(p["t"][sel], np.degrees(p[col][sel]), color=robot_colour(ids, rid),
                    linewidth=0.8, label=f"robot {rid}")
        ax.set_ylabel(f"{name}\nbearing error, deg")
    axes[0].legend(loc="upper right", ncol=min(len(ids), 6))
    axes[1].set_xlabel("time, s")
    det = run.summary.get("detection", {})
    odet = run.summary.get("oracle_detection", {})
    axes[0].set_title("Bearing to the friend's marker, reported minus true: vision "
                      f"(recall {_fmt(det.get('recall'))}), oracle "
                      f"(recall {_fmt(odet.get('recall'))})")
    return style.save(fig, figdir, "bearing-errors",
                      "Vision's and the oracle's bearing error to the friend over time "
                      "(perception.csv); gaps where that path did not report the friend.", relto)


def _fmt(v, digits=3):
    return "-" if v is None else f"{v:.{digits}f}"


def figures(run, figdir, relto):
    """Every figure the run's files allow, in report order."""
    out = []
    if run.trajectory and len(run.trajectory.get("t", [])):
        out.append(overhead(run, figdir, relto))
    if run.formation and len(run.formation.get("t", [])):
        out.append(formation_keeping(run, figdir, relto))
    if run.links and len(run.links.get("t", [])):
        out.append(link_errors(run, figdir, relto))
    if run.perception and len(run.perception.get("t", [])):
        out.append(perception_errors(run, figdir, relto))
    return out
