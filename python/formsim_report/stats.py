"""The sweep report's statistics for the cells report.json does not hold (a factor's levels split
by perception when the sweep has further factors), computed from runs.csv exactly as
src/batch/stats.h and aggregate.cc do: a Wilson 95 % interval of the success rate over all
runs; Student-t 95 % intervals of the mean ft2 and % in formation over the successful runs, and
of detection recall and bearing RMS over the runs that report them. report_test checks that
these agree with report.json's grid where both exist."""
import math

import numpy as np

Z_975 = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson(successes, n, z=Z_975):
    """(lo, hi) of the Wilson score interval; None for n = 0."""
    if n < 1:
        return None
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


def _t_cdf_from_zero(t, df):
    """P(0 <= T <= t) for Student's t, by Simpson's rule on its density."""
    x = np.linspace(0.0, t, 4001)
    log_c = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)
    pdf = np.exp(log_c - (df + 1) / 2 * np.log1p(x * x / df))
    h = x[1] - x[0]
    return h / 3 * (pdf[0] + pdf[-1] + 4 * pdf[1:-1:2].sum() + 2 * pdf[2:-1:2].sum())


def t_quantile_975(df):
    """The 97.5 % quantile of Student's t with df degrees of freedom, by bisection."""
    lo, hi = 0.0, 1.0
    while _t_cdf_from_zero(hi, df) < 0.475:
        hi *= 2
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _t_cdf_from_zero(mid, df) < 0.475 else (lo, mid)
    return 0.5 * (lo + hi)


def estimate(values):
    """{'n', 'mean', 'lo', 'hi'} as report.json writes them (lo, hi None for fewer than 2)."""
    v = [x for x in values if not math.isnan(x)]
    out = {"n": len(v), "mean": None, "lo": None, "hi": None}
    if not v:
        return out
    mean = sum(v) / len(v)
    out["mean"] = mean
    if len(v) >= 2:
        sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1))
        half = t_quantile_975(len(v) - 1) * sd / math.sqrt(len(v))
        out["lo"], out["hi"] = mean - half, mean + half
    return out


def cell(rows):
    """A report.json-style row of the given runs.csv rows (dicts of strings)."""
    def num(r, key):
        c = r.get(key, "")
        return float(c) if c not in ("", None) else math.nan

    ok = [r for r in rows if r.get("success") == "true"]
    ci = wilson(len(ok), len(rows))
    return {
        "runs": len(rows),
        "successes": len(ok),
        "success_rate": {"p": len(ok) / len(rows) if rows else None,
                         "lo": ci[0] if ci else None, "hi": ci[1] if ci else None},
        "ft2_m": estimate([num(r, "ft2_1_m") for r in ok]),
        "pct_in_formation_after_ft2": estimate([num(r, "pct_in_formation_after_ft2") for r in ok]),
        "detection_recall": estimate([num(r, "detection_recall") for r in rows]),
        "detection_precision": estimate([num(r, "detection_precision") for r in rows]),
        "bearing_error_rad_rms": estimate([num(r, "bearing_error_rad_rms") for r in rows]),
    }
