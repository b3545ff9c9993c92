"""Frame rate of `deconflict view` pages in headless Chromium.

usage: python3 -m deconflict_tools.view_bench BUILD_DIR OUT_DIR [--uavs N] [--seconds S] [--repetitions R]

Writes two pages into OUT_DIR: the nominal plan of a `random` scenario of N
UAVs (default 1,000) on local missions (`--set route_length=20`, seed 1),
and the 5-UAV view of the browser test (tests/data/view/: nominal plan
beside a solution). Opens each in one headless Chromium (1280 x 800,
SwiftShader WebGL), lets it play 1 s, then has the page count its own
requestAnimationFrame callbacks for S seconds (default 5). The pages
alternate R times (default 3), so a change in the machine's speed hits
both; the 5-UAV page shows what the browser manages on this machine at all.
Prints one line per measurement and the file sizes.
"""
import argparse
import os
import subprocess
import sys

from deconflict_tools import browser, files

PROGRAM = "deconflict_tools.view_bench"
DATA = str(files.SOURCE_DIR / "tests" / "data" / "view")


def main(argv):
    ap = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.splitlines()[0])
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--uavs", type=int, default=1000)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--repetitions", type=int, default=3)
    a = ap.parse_args(argv)
    if not browser.available():
        return files.fail(PROGRAM, f"needs {browser.CHROMIUM} (Debian package chromium)")
    deconflict = os.path.join(a.build, "apps", "deconflict")
    os.makedirs(a.out, exist_ok=True)
    scenarios = os.path.join(a.out, "scenarios")
    subprocess.run([deconflict, "generate", "random", "--uavs", str(a.uavs), "--set", "route_length=20", "--seed", "1",
                    "--out", scenarios], check=True, stdout=subprocess.DEVNULL)
    large = os.path.join(a.out, f"view-{a.uavs}.html")
    small = os.path.join(a.out, "view-5.html")
    scenario = os.path.join(scenarios, f"random-{a.uavs}u-s1-000.json")
    subprocess.run([deconflict, "view", scenario, "--out", large], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([deconflict, "view", os.path.join(DATA, "scenario.json"), os.path.join(DATA, "solution.json"),
                    "--nominal", "--out", small], check=True, stdout=subprocess.DEVNULL)
    for page in (large, small):
        print(f"{os.path.basename(page)}: {os.path.getsize(page) / 1e6:.2f} MB")
    with browser.Browser(width=1280, height=800, timeout=120) as b:
        b.warm_up()
        for _ in range(a.repetitions):
            for page in (large, small):
                b.open("file://" + os.path.abspath(page))
                marks = b.wait_for("window.viewer && window.viewer.marks.played && window.viewer.marks", 60)
                b.wait_for("viewer.marks.plots", 60)
                b.evaluate("viewer.measureFps(1)")
                r = b.evaluate(f"viewer.measureFps({a.seconds})", timeout=a.seconds + 60)
                print(f"{os.path.basename(page)}: {r['fps']:.1f} frames/s over {r['seconds']:.1f} s, the page's own "
                      f"work {r['work_ms_per_frame']:.2f} ms a frame; opened and played "
                      f"{marks['played'] / 1000:.2f} s after navigation", flush=True)
        if b.errors:
            print(f"script errors: {b.errors}")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
