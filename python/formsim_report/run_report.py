"""The report of one run directory."""
import os

from . import page, run_figures


def _fmt(v, digits=2):
    return "—" if v is None else f"{v:.{digits}f}"


def _spin(spin):
    if not spin:
        return "—"
    return f"{_fmt(spin['duration_s'], 1)} (robot {spin['id']}, from {_fmt(spin['t_s'], 1)})"


def summary_table(s):
    ft2 = ", ".join(_fmt(v) for v in s.get("ft2_m", [])) or "—"
    det, odet = s.get("detection", {}), s.get("oracle_detection", {})
    rows = [
        ("outcome", "success" if s.get("success") else f"failed: {s.get('failure_reason', '')}"),
        ("perception driving", s.get("perception", "")),
        ("robots", s.get("n_robots", "")),
        ("simulated / wall, s", f"{_fmt(s.get('sim_seconds'), 1)} / "
                                f"{_fmt(s.get('wall_seconds'), 1)}"),
        ("conductor travel, m", _fmt(s.get("conductor_travel_m"))),
        ("ft2 per phase, m", ft2),
        ("% in formation after ft2", _fmt(s.get("pct_in_formation_after_ft2"), 1)),
        ("times lost / longest out, s", f"{s.get('times_lost', 0)} / "
                                        f"{_fmt(s.get('longest_out_spell_s'), 1)}"),
        ("longest spin on the spot, s (robot, from t)", _spin(s.get("longest_spin"))),
        ("vision: precision, recall, bearing RMS (rad)",
         f"{_fmt(det.get('precision'), 3)}, {_fmt(det.get('recall'), 3)}, "
         f"{_fmt(det.get('bearing_error_rad_rms'), 4)}"),
        ("oracle: precision, recall, bearing RMS (rad)",
         f"{_fmt(odet.get('precision'), 3)}, {_fmt(odet.get('recall'), 3)}, "
         f"{_fmt(odet.get('bearing_error_rad_rms'), 4)}"),
    ]
    return page.table(None, rows)


def events_table(s):
    events = s.get("events", [])
    if not events:
        return "<p>No events.</p>"
    rows = [(e["action"], _fmt(e["t_s"], 1), _fmt(e["conductor_travel_m"])) for e in events]
    return page.table(("event", "t, s", "conductor travel, m"), rows, numeric=(1, 2))


def write(path, quiet=False, backlink=None):
    """Writes path/report.html and path/figures/; returns the number of figures."""
    run = run_figures.Run(path)
    figs = run_figures.figures(run, os.path.join(path, "figures"), path)
    s = run.summary
    sections = [("Summary", summary_table(s)), ("Events", events_table(s))]
    if backlink:
        sections.insert(0, ("Up", f'<p><a href="{page.esc(backlink)}">the whole report</a></p>'))
    if run.world is None:
        sections.append(("Note", "<p>No world.json in this directory (a run made before formsim "
                                 "wrote it): obstacles are not drawn.</p>"))
    sections.append(("Figures", "\n".join(page.figure(f) for f in figs)))
    title = f"formsim run: {s.get('world', '')}, seed {s.get('seed', '')}"
    page.write(os.path.join(path, "report.html"),
               page.render(title, os.path.abspath(path) if not backlink else "", sections, figs))
    return len(figs)
