"""The failed runs of a battery or sweep directory, each with its own run report."""
import os
import sys

from . import data, page, run_report

MAX_RUN_REPORTS = 60  # beyond these a failed run is listed without a report of its own


def find(out):
    """(relative run dir, reason) of every failed run under out/runs, sorted by path."""
    failed = []
    for root, dirs, files in os.walk(os.path.join(out, "runs")):
        dirs.sort()
        rel = os.path.relpath(root, out)
        if "failure.txt" in files:
            with open(os.path.join(root, "failure.txt"), encoding="utf-8", errors="replace") as f:
                failed.append((rel, f.read().strip().splitlines()[0:1] or ["failed"]))
        elif "summary.json" in files:
            s = data.read_json(os.path.join(root, "summary.json"))
            if not s.get("success"):
                failed.append((rel, [s.get("failure_reason") or "failed"]))
    return sorted((rel, reason[0]) for rel, reason in failed)


def section(out, quiet):
    """The markup listing the failed runs, after writing their run reports."""
    failed = find(out)
    if not failed:
        return "<p>No run failed.</p>"
    rows = []
    for i, (rel, reason) in enumerate(failed):
        run_dir = os.path.join(out, rel)
        has_outputs = os.path.exists(os.path.join(run_dir, "summary.json")) and os.path.exists(
            os.path.join(run_dir, "trajectory.csv"))
        if has_outputs and i < MAX_RUN_REPORTS and _run_report(run_dir, out, quiet):
            target = page.link(os.path.join(rel, "report.html"), "run report")
        elif os.path.exists(os.path.join(run_dir, "failure.txt")):
            target = page.link(os.path.join(rel, "failure.txt"), "failure.txt")
        else:
            target = "—"
        rows.append((rel, reason, target))
    return page.table(("run", "reason", "report"), rows)


def _run_report(run_dir, out, quiet):
    """Writes a failed run's own report; False (and a message) when its files do not allow one,
    so that one odd run does not cost the whole report."""
    try:
        run_report.write(run_dir, quiet, backlink=os.path.relpath(
            os.path.join(out, "report.html"), run_dir))
        return True
    except (OSError, ValueError, KeyError, IndexError) as e:
        print(f"formsim report: warning: {run_dir}: no run report: {type(e).__name__}: {e}",
              file=sys.stderr)
        return False
