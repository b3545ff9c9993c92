"""`pip install .` the way README's "From Python" tells a Python user on
Debian 12 to run it, into a fresh virtual environment that sees Debian's
NumPy:

    python3 -m venv --system-site-packages VENV
    VENV/bin/pip install --no-build-isolation SOURCE

with DECONFLICT_BUILD_DIR=BUILD, so that setup.py takes the package from the
test suite's build instead of building the library again. Then, from a
folder outside the source tree and without PYTHONPATH, `import deconflict`
must come from VENV, solve a scenario with the default pipeline and load
the pagmo module its CMA-ES stage needs from the package's own modules/.

Usage: pip_install.py SOURCE BUILD WORK (WORK: a scratch folder, emptied first)
"""
import os
import shutil
import subprocess
import sys

CHECK = """
import os, sys
import deconflict
venv = sys.argv[1]
assert deconflict.__file__.startswith(venv + os.sep), deconflict.__file__
result = deconflict.solve(deconflict.Scenario.generate("random", uavs=5, seed=1), budget={"evaluations": 1500})
assert result.feasible, result
assert [s["name"] for s in result.summary["stages"]] == ["lns", "pagmo:cmaes"], result.summary["stages"]
with open("/proc/self/maps") as maps:
    pagmo = {line.split()[-1] for line in maps if line.rstrip().endswith("/deconflict_pagmo.so")}
assert pagmo == {os.path.join(os.path.dirname(deconflict.__file__), "modules", "deconflict_pagmo.so")}, pagmo
print("imported", deconflict.__file__, "and solved:", result.cost)
"""


def run(command, **options):
    print("+", " ".join(command), flush=True)
    subprocess.run(command, check=True, **options)


def main():
    source, build, work = (os.path.abspath(a) for a in sys.argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    venv = os.path.join(work, "venv")
    # What a user's shell would not have: the test suite's own settings.
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DECONFLICT_MODULE_DIR")}
    run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], env=env)
    pip = [os.path.join(venv, "bin", "pip"), "install", "--no-build-isolation", "--no-index", "--no-cache-dir",
           "--quiet", source]
    run(pip, env={**env, "DECONFLICT_BUILD_DIR": build}, cwd=source)
    run([os.path.join(venv, "bin", "python"), "-c", CHECK, venv], env=env, cwd=work)


if __name__ == "__main__":
    main()
