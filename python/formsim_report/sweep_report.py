"""The report of a sweep directory: each factor's curves with 95 % bands, and heatmaps of
two-factor grids. The numbers are report.json's (the same as report.md's): Wilson intervals for
the success rate, Student-t intervals for the means."""
import math
import os

import matplotlib.pyplot as plt
import numpy as np

from . import data, failed_runs, page, stats, style

# (report.json row key, axis label, scale, y range): every metric gets its own panel; the range
# clips intervals that reach past what the metric can be (a t-interval of a % above 100).
METRICS = (
    ("success_rate", "success rate", 1.0, (-0.02, 1.02)),
    ("ft2_m", "ft2, m", 1.0, (0, None)),
    ("pct_in_formation_after_ft2", "% in formation after ft2", 1.0, (0, 102)),
    ("detection_recall", "detection recall (vision)", 1.0, (0, 1.02)),
    ("bearing_error_rad_rms", "bearing RMS (vision), deg", 180.0 / math.pi, (0, None)),
)


def _triple(row, key):
    """(mean, lo, hi) of a row's metric, NaN where null."""
    m = row.get(key) or {}
    mean = m.get("p") if key == "success_rate" else m.get("mean")
    return tuple(np.nan if v is None else float(v) for v in (mean, m.get("lo"), m.get("hi")))


def _positions(levels):
    """x positions and tick labels: the levels themselves when all are numbers."""
    try:
        return [float(v) for v in levels], None
    except ValueError:
        return list(range(len(levels))), levels


def _curve(ax, levels, rows, key, scale, label, colour):
    x, ticks = _positions(levels)
    t = np.array([_triple(r, key) for r in rows], dtype=float) * scale
    if not np.isfinite(t[:, 0]).any():
        return False
    ax.plot(x, t[:, 0], marker="o", color=colour, label=label)
    ax.fill_between(x, t[:, 1], t[:, 2], color=colour, alpha=0.2, linewidth=0)
    if ticks:
        ax.set_xticks(x, ticks)
    return True


def factor_figure(world, key, lines, figdir, relto, index):
    """lines: [(label, levels, rows)], one curve per line in every metric's panel."""
    fig, axes = plt.subplots(1, len(METRICS), figsize=(15, 3.3))
    colours = plt.get_cmap("tab10")
    for ax, (metric, label, scale, ylim) in zip(axes, METRICS):
        drew = False
        for i, (name, levels, rows) in enumerate(lines):
            drew |= _curve(ax, levels, rows, metric, scale, name, colours(i))
        if not drew:
            ax.text(0.5, 0.5, "no data", ha="center", va="center", transform=ax.transAxes)
        ax.set_title(label)
        ax.set_xlabel(key)
        ax.set_ylim(*ylim)
    if len(lines) > 1:
        axes[0].legend(loc="best")
    fig.suptitle(f"{world}: {key} (95 % intervals as bands)")
    fig.tight_layout()
    split = (" Vision-driven and oracle-driven runs as separate lines." if len(lines) > 1
             else "")
    return style.save(fig, figdir, f"factor-{index}",
                      f"{world}, factor {key}: success rate with its Wilson 95 % interval; mean "
                      "ft2, % in formation after ft2 (successful runs), detection recall and "
                      f"bearing RMS with Student-t 95 % intervals, over the other factors.{split}",
                      relto)


def heatmap_figure(world, spec_factors, table, figdir, relto, index):
    k0, k1 = table["factors"]
    lv0 = next(f["levels"] for f in spec_factors if f["key"] == k0)
    lv1 = next(f["levels"] for f in spec_factors if f["key"] == k1)
    fig, axes = plt.subplots(1, 2, figsize=(11, 0.45 * len(lv0) + 2.2))
    for ax, (metric, label, lim) in zip(axes, (("success_rate", "success rate", 1.0),
                                               ("pct_in_formation_after_ft2",
                                                "% in formation after ft2", 100.0))):
        grid = np.full((len(lv0), len(lv1)), np.nan)
        for r in table["rows"]:
            i, j = lv0.index(r["levels"][k0]), lv1.index(r["levels"][k1])
            grid[i, j] = _triple(r, metric)[0]
        im = ax.imshow(grid, cmap="viridis", vmin=0, vmax=lim, aspect="auto", origin="lower")
        for (i, j), v in np.ndenumerate(grid):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2f}" if lim == 1.0 else f"{v:.0f}", ha="center",
                        va="center", color="white" if v < 0.6 * lim else "black", fontsize=8)
        ax.set_xticks(range(len(lv1)), lv1)
        ax.set_yticks(range(len(lv0)), lv0)
        ax.set_xlabel(k1)
        ax.set_ylabel(k0)
        ax.grid(False)
        ax.set_title(label)
        fig.colorbar(im, ax=ax, shrink=0.85)
    fig.suptitle(f"{world}: {k0} × {k1}")
    fig.tight_layout()
    return style.save(fig, figdir, f"heatmap-{index}",
                      f"{world}: success rate and mean % in formation after ft2 over the grid of "
                      f"{k0} and {k1}.", relto)


def _sorted_rows(levels, key, rows):
    by = {r["levels"][key]: r for r in rows}
    return [by[lv] for lv in levels if lv in by], [lv for lv in levels if lv in by]


def factor_lines(key, levels, tables, world, runs):
    """The lines of one factor's figure: when perception is another factor, one line per
    perception path (cells from runs.csv, stats.py); else the factor's own table (marginal over
    the other factors) from report.json."""
    keys = {t_key for t in tables for t_key in t["factors"]}
    if key != "perception" and "perception" in keys:
        lines = []
        for p in ("vision", "oracle"):
            mine = [r for r in runs if r["world"] == world and r.get("perception") == p]
            rows = [(lv, [r for r in mine if r.get(key) == lv]) for lv in levels]
            rows = [(lv, stats.cell(rs)) for lv, rs in rows if rs]
            if rows:
                lines.append((p, [lv for lv, _ in rows], [c for _, c in rows]))
        if lines:
            return lines
    single = [t for t in tables if t["world"] == world and t["factors"] == [key]]
    if not single:
        return []
    rs, lv = _sorted_rows(levels, key, single[0]["rows"])
    return [("all runs", lv, rs)]


def write(out, quiet=False):
    report = data.read_json(os.path.join(out, "report.json"))
    sweep = report.get("sweep", {})
    spec_factors = sweep.get("factors", [])
    tables = report.get("tables", [])
    runs = data.read_rows(os.path.join(out, "runs.csv"))
    worlds = sorted({t["world"] for t in tables}, key=[t["world"] for t in tables].index)
    figdir = os.path.join(out, "figures")
    figs, sections = [], []
    for world in worlds:
        for f in spec_factors:
            lines = factor_lines(f["key"], f["levels"], tables, world, runs)
            if lines:
                fig = factor_figure(world, f["key"], lines, figdir, out, len(figs) + 1)
                figs.append(fig)
                sections.append((f"{world}: {f['key']}", page.figure(fig)))
        for t in tables:
            if t["world"] == world and len(t["factors"]) == 2 and len(spec_factors) == 2:
                fig = heatmap_figure(world, spec_factors, t, figdir, out, len(figs) + 1)
                figs.append(fig)
                sections.append((f"{world}: grid", page.figure(fig)))
    sections.append(("Failed runs", failed_runs.section(out, quiet)))
    factors = "; ".join(f"{f['key']} ∈ {{{', '.join(map(str, f['levels']))}}}"
                        for f in spec_factors)
    subtitle = (f"spec {sweep.get('spec', '')}; seeds {sweep.get('seeds', '')}; factors: "
                f"{factors}; fixed: {', '.join(sweep.get('set', [])) or 'none'}. "
                "Tables: report.md; rows: runs.csv.")
    page.write(os.path.join(out, "report.html"),
               page.render(f"formsim sweep: {sweep.get('name', '')}", subtitle, sections, figs))
    return len(figs)
