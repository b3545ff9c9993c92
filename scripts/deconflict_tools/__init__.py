"""deconflict's tools in Python: the study report, plots, checks, fuzzing,
sweeps and benchmarks around the `deconflict` program.

Each tool is a module run with python3 -m, the package on the path:

    PYTHONPATH=scripts /usr/bin/python3 -m deconflict_tools.report DIR

The modules the tools share: files (bad input, JSON, staged output),
markdown (tables and numbers), plots (matplotlib), study_files (a study
folder's runs.csv, traces.csv and study.json), best_table (a suite's
best-known table) and comparison (ERT, ECDF and the rank statistics).
"""
