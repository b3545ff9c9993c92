"""Tables and figures of a `deconflict study run` folder.

usage: python3 -m deconflict_tools.report DIR [--targets 0.5,0.1,0.01] [--best TABLE|STUDY_DIR] [--no-plots]
                                            [--html] [--cli DECONFLICT]

First, the comparison on precision against each problem's best-known cost
(report/precision.py, comparison.py): per protocol, the
final relative gap with bootstrap confidence intervals, ERT and ECDFs to
log-spaced targets 1e-1 ... 1e-4, fixed-budget gaps, Friedman's test, mean
ranks, Holm-corrected Wilcoxon tests with effect sizes, a critical-difference
diagram, and per-family and per-UAV-count breakdowns. Then the tables below,
normalised within the study.

Reads DIR/runs.csv and DIR/traces.csv (docs/FORMATS.md), and when present
DIR/study.json (for its name and checkpoints) and DIR/solutions/ (for the
speed changes of Fig. 6), and writes DIR/report.md with its PNG figures (with
--html also DIR/report.html, the same as one page with interactive plots:
report/page.py), and DIR/ioh-precision/: the runs for IOHanalyzer in
relative precision to the best known costs, written by the program's own
exporter (`deconflict study ioh DIR --best TABLE`, study/report.hpp), so only
when --cli names the program (`deconflict study report` gives its own path);
without it stderr says the folder is not written.

Per optimizer configuration and UAV count the report gives:
  * the success rate: runs whose final solution is feasible and on time;
  * the median and IQR of the best cost at each checkpoint, with the median
    wall time at that point: the paper's Tables 1-4 layout (time against cost),
    one table per UAV count;
  * the median time to the first feasible solution and to 90 % of the
    normalised improvement;
  * the expected running time (ERT) to each normalised-cost target, in
    evaluations and seconds, and the area under the ECDF of runtimes.

Normalised cost (the paper's Eq. 3-4, taken across the whole study): for each
problem, a feasible cost c maps to (c - best) / (worst - best), where best and
worst are the lowest and highest feasible costs any run of any configuration
found on that problem; an infeasible incumbent, or none yet, counts as 1.
"90 % of the improvement" is normalised cost <= 0.1. A target tau is hit at
the first improvement whose normalised cost is <= tau.

ERT to a target = (evaluations, or seconds, summed over every run: up to the
hit for the runs that hit, the whole run for the others) / number of hits.
ECDF of runtimes: the fraction of (run, target) pairs hit within a budget of b
evaluations, over the ECDF targets; its area is taken over log10(b) from 1 to
the study's largest run and scaled to [0, 1] (1 = every target at once).

Checkpoints: study.json's "checkpoints" ("evaluations" and/or "time"); without
them, evaluations 1, 10, 20, 50, 100, ... up to the largest run. The best cost
at a checkpoint is that of the last improvement at or before it.

Figures: median cost with IQR bands against evaluations and time (Fig. 5),
median wall time against evaluations (Fig. 4), median normalised cost
against evaluations, and against iteration when traces.csv has an
`iteration` column, with the 90 % line (Fig. 7), ECDF of runtimes, heat maps
of two-parameter sweeps (configurations named like pso[phi_g=0.5,phi_p=0.1]),
and, from DIR/solutions/, the speed changes per UAV as box plots (Fig. 6).

Fig. 6 reads DIR/solutions/**/*.json: docs/FORMATS.md solution files with, besides
the standard fields, "problem" and "config" as in runs.csv (the solution
file's "optimizer" is used too). The nominal speeds come from the scenario:
DIR/scenarios/PROBLEM.json, or PROBLEM (or the file's "scenario") read as a
path; without it only the segment speeds are shown.

Bad input (missing file, missing column, bad value, a run listed twice):
one line on stderr, exit status 2, and nothing written.
"""
