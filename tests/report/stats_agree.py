#!/usr/bin/env python3
"""The report's own statistics (formsim_report/stats.py) against report.json's grid, cell by
cell: they must agree where both exist, or a figure would disagree with report.md.
    stats_agree.py PYTHON_DIR SWEEP_DIR"""
import json
import math
import os
import sys

sys.path.insert(0, sys.argv[1])
from formsim_report import data, stats  # noqa: E402

out = sys.argv[2]
with open(os.path.join(out, "report.json"), encoding="utf-8") as f:
    report = json.load(f)
runs = data.read_rows(os.path.join(out, "runs.csv"))
keys = [f["key"] for f in report["sweep"]["factors"]]
compared = 0
for table in report["tables"]:
    if table["factors"] != keys:
        continue  # the grid: every factor, so its cells are runs.csv's rows as they are
    for row in table["rows"]:
        mine = [r for r in runs if r["world"] == table["world"]
                and all(r[k] == v for k, v in row["levels"].items())]
        cell = stats.cell(mine)
        for metric in ("success_rate", "ft2_m", "pct_in_formation_after_ft2",
                       "detection_recall", "bearing_error_rad_rms"):
            for part in ("p", "mean", "lo", "hi"):
                want, got = row[metric].get(part), cell[metric].get(part)
                if want is None and got is None:
                    continue
                if want is None or got is None or not math.isclose(want, got, rel_tol=1e-6,
                                                                   abs_tol=1e-9):
                    sys.exit(f"FAIL: {row['levels']} {metric}.{part}: report.json {want}, "
                             f"stats.py {got}")
                compared += 1
if compared < 8:
    sys.exit(f"FAIL: only {compared} numbers compared")
print(f"stats agree: {compared} numbers")
