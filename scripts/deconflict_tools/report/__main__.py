"""python3 -m deconflict_tools.report DIR: the study report (the package's
docstring says what it holds). Reads DIR, builds every section, then writes
the report, its figures and the IOH export together, or nothing at all.
"""
import argparse
import os
import sys
import time

from deconflict_tools import files
from deconflict_tools.files import InputError
from deconflict_tools.report import __doc__ as REPORT_DOC, ioh, page

PROGRAM = "deconflict_tools.report"

try:
    import statsmodels.stats.multitest  # noqa: F401  (comparison.pairwise's Holm correction)
    from deconflict_tools import study_files
    from deconflict_tools.report import figures, precision, study, within
except ImportError as missing:
    sys.exit(files.fail(PROGRAM, "the report needs numpy, scipy, statsmodels and matplotlib (Debian: python3-numpy "
                        f"python3-scipy python3-statsmodels python3-matplotlib): {missing}"))


class Report:
    """The report's text, its figures (name, matplotlib figure), the
    curves of the interactive page and the best-known cost per problem."""

    def __init__(self, data, targets, draw, best):
        self.study = data
        lines = within.header(data)
        section = precision.Precision(data.runs, data.study, data.checkpoints, best, draw)
        more, self.figures = section.build()
        lines += more
        self.best = section.best
        tables = within.WithinStudy(data, targets)
        lines += tables.tables()
        self.curves = {}
        if draw:
            drawn = figures.Figures(data, tables)
            lines += drawn.draw()
            self.figures += drawn.figures
            self.curves = drawn.curves
        self.text = "\n".join(lines) + "\n"


def read_study(folder):
    runs, torn_runs = study_files.read_runs(folder)
    orphans, torn_traces = study_files.read_traces(folder, runs)
    torn = [name for name, t in (("runs.csv", torn_runs), ("traces.csv", torn_traces)) if t]
    return study.Study(folder, study_files.read_study_file(folder), list(runs.values()), orphans, torn)


def write(folder, report, with_html, cli):
    """Every output staged, then renamed into place together; the IOH
    export only with the deconflict program (cli)."""
    out = files.StagedOutput(folder)
    staged = None
    try:
        for name, fig in report.figures:
            out.save_figure(fig, name)
        out.write_text("report.md", report.text)
        if with_html:
            images = {}
            for tmp, final in out.staged:
                if final.endswith(".png"):
                    with open(tmp, "rb") as f:
                        images[os.path.basename(final)] = f.read()
            out.write_text("report.html", page.page(f"Study report: {report.study.name}", report.text, images,
                                                    report.curves))
        if cli is not None:
            staged = ioh.stage(cli, folder, report.best)
        out.commit()
        if staged is not None:
            ioh.commit(folder, staged)
            staged = None
    finally:
        out.discard()
        ioh.discard(staged)


def parse_args(argv):
    ap = argparse.ArgumentParser(prog=PROGRAM, description=REPORT_DOC.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--targets", default="0.5,0.1,0.01", help="normalised-cost targets of the ERT table")
    ap.add_argument("--best", help="best-known costs: a table (default: the study's suite's, bench/suite/SUITE-best.json) "
                    "or a study folder whose cheapest feasible run per problem is taken")
    ap.add_argument("--no-plots", action="store_true", help="tables only")
    ap.add_argument("--timing", action="store_true", help="print the time taken on stderr")
    ap.add_argument("--html", action="store_true",
                    help="also write DIR/report.html: the report as one page with interactive plots")
    ap.add_argument("--cli", help="the deconflict program, whose `study ioh` writes DIR/ioh-precision "
                    "(`deconflict study report` gives its own path)")
    return ap.parse_args(argv)


def main(argv):
    a = parse_args(argv)
    started = time.monotonic()
    try:
        targets = [files.number(t, "--targets") for t in a.targets.split(",")]
        if not os.path.isdir(a.dir):
            raise InputError(f"{a.dir}: not a folder")
        data = read_study(a.dir)
        if a.html and a.no_plots:
            raise InputError("--html draws the figures: it cannot go with --no-plots")
        if a.html and not os.path.isfile(os.path.join(page.DYGRAPHS, "dygraph.min.js")):
            raise InputError(f"--html needs {page.DYGRAPHS}/dygraph.min.js (apt-get install libjs-dygraphs)")
        cli = ioh.check_cli(a.cli)
        report = Report(data, targets, not a.no_plots, a.best)
        write(a.dir, report, a.html, cli)
    except InputError as e:
        return files.fail(PROGRAM, str(e))
    except OSError as e:
        return files.fail(PROGRAM, f"{a.dir}: cannot write: {e.strerror}")
    print(os.path.join(a.dir, "report.md"))
    if a.html:
        print(os.path.join(a.dir, "report.html"))
    if cli is None:
        print(f"{PROGRAM}: without --cli (the deconflict program) {ioh.FOLDER}/ is not written", file=sys.stderr)
    if a.timing:
        print(f"{PROGRAM}: {len(data.runs)} runs in {time.monotonic() - started:.2f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
