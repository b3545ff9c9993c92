#!/usr/bin/python3
"""The page of `deconflict view` in a real browser (headless Chromium).

usage: test_view_browser.py DECONFLICT OUT_DIR [--update-reference]

Writes the view of tests/data/view/ (a 5-UAV scenario: its nominal plan, with
one conflict, beside a conflict-free solution), loads it from a file URL and
checks that the page reports no script error, that the animation advances
(the clock moves and the drawn pixels change between two instants), that
the overlaid layout draws something else again, and that the 3D view at a
fixed instant matches tests/data/view/reference.png within a tolerance
(--update-reference rewrites it). The time from navigation to the first
frame drawn after the clock moved is printed (a benchmark figure, not a
check: the machine's load decides it). Exit 0 when all hold, 1 otherwise, 77 (skipped)
when /usr/bin/chromium is not installed.
"""
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
from deconflict_tools import browser

DATA = os.path.join(HERE, "data", "view")
REFERENCE = os.path.join(DATA, "reference.png")
# A screenshot matches the reference when its pixels differ by at most this
# much on average (of 255) and at most this fraction differ clearly: room
# for rasterisation differences, none for a box drawn elsewhere or not at all.
MEAN_TOLERANCE = 3.0
FRACTION_TOLERANCE = 0.01

check = browser.Checks()


def write_view(deconflict, out):
    page = os.path.join(out, "view.html")
    subprocess.run([deconflict, "view", os.path.join(DATA, "scenario.json"), os.path.join(DATA, "solution.json"),
                    "--nominal", "--out", page, "--label", "nominal", "--label", "solved"],
                   check=True, stdout=subprocess.DEVNULL)
    return page


def main(argv):
    if browser.skip_without_chromium():
        return browser.SKIPPED
    deconflict, out = argv[0], argv[1]
    update = "--update-reference" in argv
    os.makedirs(out, exist_ok=True)
    page = write_view(deconflict, out)
    with browser.Browser(width=1200, height=800) as b:
        b.warm_up()
        b.open("file://" + os.path.abspath(page))
        marks = b.wait_for("window.viewer && window.viewer.marks.played && window.viewer.marks")
        b.wait_for("viewer.marks.plots")
        print(f"opened and played {marks['played'] / 1000:.2f} s after navigation (the page's own marks, ms: "
              f"{', '.join(f'{k} {v:.0f}' for k, v in marks.items())})")
        check(b.evaluate("viewer.plans") == 2 and b.evaluate("viewer.uavs") == 5, "the page holds 2 plans of 5 UAVs")
        check(b.evaluate("viewer.playing()"), "the animation starts playing")
        first = b.evaluate("[viewer.time(), viewer.frameSignature()]")
        time.sleep(0.6)
        second = b.evaluate("[viewer.time(), viewer.frameSignature()]")
        check(second[0] > first[0], f"the clock advances while playing ({first[0]:.3f} s, then {second[0]:.3f} s)")
        check(second[1] != first[1], "the drawn frame changes between two instants")
        b.evaluate("viewer.pause(), viewer.seek(4.4)")
        still = b.evaluate("[viewer.time(), viewer.frameSignature()]")
        time.sleep(0.3)
        check(b.evaluate("[viewer.time(), viewer.frameSignature()]") == still, "paused, nothing moves")
        # Inside the nominal plan's conflict: its two UAVs are drawn red.
        rect = b.evaluate("(() => { const r = document.getElementById('views').getBoundingClientRect();"
                          " return [r.x, r.y, r.width, r.height]; })()")
        shot = b.screenshot(clip=rect)
        if update:
            with open(REFERENCE, "wb") as f:
                f.write(shot)
            print(f"wrote {REFERENCE}")
        else:
            mean, fraction = browser.compare_images(browser.decode_png(shot), browser.decode_png(open(REFERENCE, "rb").read()))
            check(mean <= MEAN_TOLERANCE and fraction <= FRACTION_TOLERANCE,
                  f"the 3D view at t = 4.4 s matches the reference (mean difference {mean:.2f} of 255, "
                  f"{100 * fraction:.2f} % of pixels clearly different)")
            if check.failures:
                with open(os.path.join(out, "view-actual.png"), "wb") as f:
                    f.write(shot)
        b.evaluate("(() => { const s = document.getElementById('layout'); s.value = 'overlay';"
                   " s.dispatchEvent(new Event('change')); })()")
        check(b.evaluate("viewer.frameSignature()") != still[1], "the overlaid layout draws the plans differently")
        errors = b.errors + (b.evaluate("window.viewerErrors") or [])
        check(not errors, "no script error" + (f": {errors}" if errors else ""))
    return check.status()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
