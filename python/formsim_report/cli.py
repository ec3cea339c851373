"""formsim report DIR [--quiet]: tells a run, battery or sweep directory apart and writes
DIR/report.html and DIR/figures/. Exit status: 0 written, 2 DIR is none of the three (or does
not exist), 1 any other failure."""
import json
import logging
import os
import sys
import time
import warnings

EXIT_BAD_INPUT = 2
EXIT_FAILURE = 1


def kind_of(path):
    """'run', 'battery', 'sweep' or None, from the output contract's files."""
    if os.path.isfile(os.path.join(path, "summary.json")):
        return "run"
    report = os.path.join(path, "report.json")
    if os.path.isfile(report) and os.path.isdir(os.path.join(path, "runs")):
        with open(report, encoding="utf-8") as f:
            j = json.load(f)
        if "battery" in j:
            return "battery"
        if "sweep" in j:
            return "sweep"
    return None


def main(argv):
    args = [a for a in argv if not a.startswith("-")]
    quiet = "--quiet" in argv or "-q" in argv
    if len(args) != 1:
        print("usage: formsim report DIR [--quiet]", file=sys.stderr)
        return EXIT_BAD_INPUT
    path = args[0]
    try:
        kind = kind_of(path)
    except (OSError, ValueError) as e:
        print(f"formsim report: error: {path}: {e}", file=sys.stderr)
        return EXIT_FAILURE
    if kind is None:
        print(f"formsim report: error: {path} is not a formsim output directory: a run holds "
              "summary.json, a battery or sweep runs/ and report.json", file=sys.stderr)
        return EXIT_BAD_INPUT
    if quiet:  # nothing but errors: no font-cache notice, no numerical warnings
        logging.getLogger("matplotlib").setLevel(logging.ERROR)
        warnings.simplefilter("ignore")
    try:
        from . import style
    except ImportError as e:
        print(f"formsim report: error: {e}: the report needs python3-matplotlib and "
              "python3-numpy (./scripts/setup installs them)", file=sys.stderr)
        return EXIT_FAILURE
    style.setup()
    t0 = time.monotonic()
    try:
        n = _write(kind, path, quiet)
    except (OSError, ValueError, KeyError) as e:
        print(f"formsim report: error: {path}: {type(e).__name__}: {e}", file=sys.stderr)
        return EXIT_FAILURE
    if not quiet:
        print(f"formsim report: {os.path.join(path, 'report.html')} ({kind}, {n} figures in "
              f"{time.monotonic() - t0:.1f} s)", file=sys.stderr)
    return 0


def _write(kind, path, quiet):
    if kind == "run":
        from . import run_report
        return run_report.write(path, quiet)
    if kind == "battery":
        from . import battery_report
        return battery_report.write(path, quiet)
    from . import sweep_report
    return sweep_report.write(path, quiet)
