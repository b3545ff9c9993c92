#!/usr/bin/python3
"""`deconflict study report DIR --html` in a real browser (headless Chromium).

usage: test_report_browser.py DECONFLICT OUT_DIR

Runs examples/studies/smoke.json, writes its report with --html, loads
report.html from a file URL and checks that the page reports no script
error, that it holds interactive plots for the recorded figures and PNG data
for the others (and fetches nothing), that switching a configuration off
hides its curve in every plot, and that the log-axis switch changes the
axis. Exit 0 when all hold, 1 otherwise, 77 (skipped) without Chromium.
"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
from deconflict_tools import browser

check = browser.Checks()


def main(argv):
    if browser.skip_without_chromium():
        return browser.SKIPPED
    deconflict, out = argv[0], argv[1]
    study = os.path.join(out, "smoke")
    shutil.rmtree(study, ignore_errors=True)
    os.makedirs(out, exist_ok=True)
    subprocess.run([deconflict, "study", "run", os.path.join(HERE, "..", "examples", "studies", "smoke.json"),
                    "--out", study, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([deconflict, "study", "report", study, "--html"], check=True, stdout=subprocess.DEVNULL)
    page = os.path.join(study, "report.html")
    text = open(page).read()
    check("<script src" not in text and "<link" not in text and "src=\"data:image/png;base64," in text,
          "one file: scripts inlined, the other figures as PNG data")
    with browser.Browser(width=1200, height=900) as b:
        b.open("file://" + os.path.abspath(page))
        plots = b.wait_for("window.reportReady", 20)
        check(plots >= 4, f"{plots} interactive plots")
        # Switching the first configuration off hides its series in every plot, and only it.
        label = b.evaluate("""(() => {
            const box = document.querySelector('#configs input');
            box.checked = false; box.dispatchEvent(new Event('change'));
            return box.parentNode.textContent.replace(/^ ■ /, '');
        })()""")
        states = b.evaluate("""window.reportGraphs.map(function (g) {
            return g.seriesLabels.map(function (l, k) { return [l, g.visibility()[k]]; }); })""")
        pairs = [p for graph in states for p in graph]
        check(any(l == label for l, _ in pairs) and all(shown == (l != label) for l, shown in pairs),
              f"switching '{label}' off hides its curves, and only those, in {len(states)} plots")
        ticks_before = b.evaluate("document.querySelector('div.figure').innerText")
        b.evaluate("(() => { const x = document.querySelector('div.figure .logx');"
                   " x.checked = !x.checked; x.dispatchEvent(new Event('change')); })()")
        check(b.evaluate("document.querySelector('div.figure').innerText") != ticks_before,
              "the log-x switch redraws the axis")
        check(not b.errors, "no script error" + (f": {b.errors}" if b.errors else ""))
    return check.status()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
