#!/usr/bin/env python3
"""formsim report DIR: report.html and figures/ of a formsim run, battery or sweep directory."""
import sys

from formsim_report.cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
