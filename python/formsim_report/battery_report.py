"""The report of a battery directory: formsim beside the paper's Tables 1-5."""
import os

import matplotlib.pyplot as plt
import numpy as np

from . import data, failed_runs, page, style

TABLE_TITLES = {
    1: "Table 1: stability, N = 4",
    2: "Table 2: stability, N = 6",
    3: "Table 3: robustness (robots drop out), N = 6",
    4: "Table 4: formation switches, N = 4",
    5: "Table 5: obstacles, N = 4",
}
FORMSIM = "tab:blue"
PAPER = "0.15"


def _stat(s, key):
    v = (s or {}).get(key)
    return np.nan if v is None else float(v)


def _paper_vs_formsim(ax, worlds, formsim_of, paper_of, ylabel):
    """One panel: per world formsim's mean +- std beside the paper's value +- std."""
    x = np.arange(len(worlds))
    fm = np.array([formsim_of(w) for w in worlds], dtype=float)
    pm = np.array([paper_of(w) for w in worlds], dtype=float)
    if np.isfinite(fm[:, 0]).any():
        ax.errorbar(x - 0.1, fm[:, 0], yerr=np.nan_to_num(fm[:, 1]), fmt="o", color=FORMSIM,
                    capsize=3, label="formsim (mean ± std)")
    if np.isfinite(pm[:, 0]).any():
        ax.errorbar(x + 0.1, pm[:, 0], yerr=np.nan_to_num(pm[:, 1]), fmt="s", color=PAPER,
                    mfc="white", capsize=3, label="paper (mean ± std)")
    ax.set_xticks(x, [w["paper"]["row"] if w.get("paper") else w["world"] for w in worlds],
                  rotation=20, ha="right")
    ax.set_xlim(-0.6, len(worlds) - 0.4)
    tops = np.concatenate([fm[:, 0] + np.nan_to_num(fm[:, 1]), pm[:, 0] + np.nan_to_num(pm[:, 1])])
    top = np.nanmax(tops) if np.isfinite(tops).any() else 1.0
    ax.set_ylim(0, 1.15 * top if top > 0 else 1.0)
    ax.set_ylabel(ylabel)
    ax.legend(loc="best")


def _ft2(phase):
    def formsim(w):
        ft2 = w.get("ft2_m", [])
        s = ft2[phase] if phase < len(ft2) else None
        return _stat(s, "mean"), _stat(s, "std")

    def paper(w):
        p = w.get("paper") or {}
        key = "ft2" if phase == 0 else "ft2_2"
        return _stat(p, key + "_m"), _stat(p, key + "_std")

    return formsim, paper


def _pct_formsim(w):
    s = w.get("pct_in_formation_after_ft2")
    return _stat(s, "mean"), _stat(s, "std")


def _pct_paper(w):
    p = w.get("paper") or {}
    return _stat(p, "pct"), _stat(p, "pct_std")


def table_figure(name, title, worlds, figdir, relto):
    two_phases = any(len(w.get("ft2_m", [])) > 1 or (w.get("paper") or {}).get("ft2_2_m")
                     is not None for w in worlds)
    panels = 3 if two_phases else 2
    width = max(6.0, 1.3 * len(worlds) + 2.5) * (1.4 if panels == 3 else 1.0)
    fig, axes = plt.subplots(1, panels, figsize=(min(width, 14.0), 3.8))
    f, p = _ft2(0)
    _paper_vs_formsim(axes[0], worlds, f, p, "ft2, m (phase 1)")
    if two_phases:
        f, p = _ft2(1)
        _paper_vs_formsim(axes[1], worlds, f, p, "ft2, m (phase 2)")
    _paper_vs_formsim(axes[-1], worlds, _pct_formsim, _pct_paper, "% in formation after ft2")
    axes[-1].set_ylim(0, 105)
    counts = ", ".join(f"{w['successes']}/{w['runs']}" for w in worlds)
    fig.suptitle(f"{title}: formsim beside the paper (successful runs {counts})")
    fig.tight_layout()
    return style.save(fig, figdir, name,
                      f"{title}. formsim's mean ± standard deviation over its successful runs "
                      "(circles) beside the paper's (squares); ft2 is the conductor's travel "
                      "until the formation first holds.", relto)


def success_figure(worlds, figdir, relto):
    names = [w["world"] for w in worlds]
    ok = np.array([w["successes"] for w in worlds])
    bad = np.array([w["runs"] - w["successes"] for w in worlds])
    fig, ax = plt.subplots(figsize=(8, 0.32 * len(worlds) + 1.2))
    y = np.arange(len(worlds))[::-1]
    ax.barh(y, ok, color="tab:green", label="success")
    ax.barh(y, bad, left=ok, color="tab:red", label="failed")
    ax.set_yticks(y, names)
    ax.set_xlabel("runs")
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.grid(axis="y", visible=False)
    ax.set_title("Successful and failed runs per world")
    return style.save(fig, figdir, "success", "Runs per world: successful (every formation "
                      "phase formed, no error) and failed.", relto)


def _mean_std(s):
    mean, std = _stat(s, "mean"), _stat(s, "std")
    if not np.isfinite(mean):
        return "—"
    return f"{mean:.2f}" + (f" ({std:.2f})" if np.isfinite(std) else "")


def world_rows(worlds):
    rows = []
    for w in worlds:
        ft2 = "; ".join(_mean_std(s) for s in w.get("ft2_m", [])) or "—"
        pct = w.get("pct_in_formation_after_ft2") or {}
        paper = w.get("paper") or {}
        rows.append((w["world"], paper.get("row", "—"), f"{w['successes']}/{w['runs']}", ft2,
                     "—" if pct.get("mean") is None else f"{pct['mean']:.1f}",
                     "—" if paper.get("ft2_m") is None else f"{paper['ft2_m']:.1f}",
                     "—" if paper.get("pct") is None else f"{paper['pct']:.1f}"))
    return page.table(("world", "paper row", "successes", "ft2 per phase, m: mean (std)",
                       "% in formation", "paper ft2, m", "paper %"), rows, numeric=(2, 4, 5, 6))


def write(out, quiet=False):
    report = data.read_json(os.path.join(out, "report.json"))
    worlds = report.get("worlds", [])
    figdir = os.path.join(out, "figures")
    figs, sections = [], []
    for n, title in TABLE_TITLES.items():
        ws = [w for w in worlds if (w.get("paper") or {}).get("table") == n]
        if ws:
            fig = table_figure(f"paper-table-{n}", title, ws, figdir, out)
            figs.append(fig)
            sections.append((title, page.figure(fig)))
    others = [w for w in worlds if not w.get("paper")]
    if others:
        fig = table_figure("other-worlds", "Other worlds", others, figdir, out)
        figs.append(fig)
        sections.append(("Other worlds", page.figure(fig)))
    if worlds:
        fig = success_figure(worlds, figdir, out)
        figs.append(fig)
        sections.insert(0, ("Success counts", page.figure(fig)))
    sections.insert(0, ("Worlds", world_rows(worlds)))
    sections.append(("Failed runs", failed_runs.section(out, quiet)))
    b = report.get("battery", {})
    subtitle = (f"{b.get('worlds', len(worlds))} worlds × {b.get('seeds', '?')} seeds; "
                f"fixed overrides: {', '.join(b.get('sets', [])) or 'none'}. Tables: report.md; "
                "rows: runs.csv.")
    page.write(os.path.join(out, "report.html"),
               page.render("formsim battery", subtitle, sections, figs))
    return len(figs)
