"""matplotlib set up for reproducible figures, and the one function that saves a figure.

Same inputs give the same bytes: the SVG ids are salted with a constant, dates are left out of
the SVG, PDF and PNG metadata, and text is drawn as paths (no font files needed to view it).
"""
import base64
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FORMATS = ("svg", "png", "pdf")
METADATA = {
    "svg": {"Date": None, "Creator": "formsim report (matplotlib)"},
    "png": {"Software": "formsim report (matplotlib)"},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": "formsim report (matplotlib)",
            "Producer": "matplotlib"},
}


def setup():
    """Global settings: deterministic output and one look for every figure."""
    os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
    plt.rcParams.update({
        "svg.hashsalt": "formsim",
        "svg.fonttype": "path",
        "pdf.compression": 6,
        "figure.dpi": 100,
        "savefig.dpi": 110,
        "font.size": 9,
        "axes.titlesize": 10,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "legend.fontsize": 8,
        "legend.frameon": False,
        "path.simplify": True,
    })


class Figure:
    """A saved figure: its name, caption and the files written for it."""

    def __init__(self, name, caption, svg_bytes, files):
        self.name = name
        self.caption = caption
        self.svg_bytes = svg_bytes
        self.files = files  # paths relative to the report's directory

    def data_uri(self):
        return "data:image/svg+xml;base64," + base64.b64encode(self.svg_bytes).decode("ascii")


def save(fig, figdir, name, caption, relto):
    """Writes figdir/name.{svg,png,pdf}, closes the figure and returns its Figure."""
    os.makedirs(figdir, exist_ok=True)
    files = []
    for fmt in FORMATS:
        path = os.path.join(figdir, f"{name}.{fmt}")
        tmp = path + ".tmp"
        fig.savefig(tmp, format=fmt, metadata=METADATA[fmt], bbox_inches="tight")
        os.replace(tmp, path)
        files.append(os.path.relpath(path, relto))
    plt.close(fig)
    with open(os.path.join(figdir, f"{name}.svg"), "rb") as f:
        svg = f.read()
    return Figure(name, caption, svg, files)
