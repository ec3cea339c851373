"""Readers of the output contract's files: CSV columns as numpy arrays, JSON as dicts."""
import csv
import json
import math
import os

import numpy as np


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_csv(path):
    """A CSV as {column: numpy array}: numbers where every cell parses (empty cells NaN),
    strings otherwise. Missing file: None."""
    if not os.path.exists(path):
        return None
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] if i < len(r) else "" for r in body]
        columns[name] = _column(cells)
    return columns


def _column(cells):
    try:
        return np.array([float(c) if c != "" else math.nan for c in cells], dtype=float)
    except ValueError:
        return np.array(cells, dtype=object)


def read_rows(path):
    """A CSV as a list of dicts of strings (for runs.csv, whose cells mix types)."""
    if not os.path.exists(path):
        return []
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def number(cell):
    """A runs.csv cell as a float, NaN when empty."""
    return float(cell) if cell not in ("", None) else math.nan
