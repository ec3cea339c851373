"""The HTML report and figures of formsim's output directories (run, battery, sweep).

Reads only the files of the output contract (docs/architecture.md) and draws with matplotlib.
"""
