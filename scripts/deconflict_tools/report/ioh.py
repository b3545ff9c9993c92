"""DIR/ioh-precision for IOHanalyzer: the study's runs in relative precision
to the best-known costs the report measured them against. The export is the
program's own (`deconflict study ioh DIR --best TABLE`, study/report.hpp), the
one IOH writer of the project: this module hands it those costs as a
best-known table and stages its folder, to be moved in with the report.
"""
import json
import os
import shutil
import subprocess
import tempfile

from deconflict_tools.files import InputError

FOLDER = "ioh-precision"


def check_cli(given):
    """The deconflict program named by --cli (None: not given)."""
    if given is not None and not (os.path.isfile(given) and os.access(given, os.X_OK)):
        raise InputError(f"--cli {given}: not an executable")
    return given


def stage(cli, folder, best):
    """Writes the export of DIR's runs relative to `best` (f* by problem)
    into a hidden folder beside DIR/ioh-precision and returns it."""
    staged = os.path.join(folder, f".{FOLDER}.tmp")
    shutil.rmtree(staged, ignore_errors=True)
    with tempfile.NamedTemporaryFile("w", suffix=".json", prefix="deconflict-best-") as table:
        json.dump({"instances": {name: {"cost": cost} for name, cost in best.items()}}, table)
        table.flush()
        done = subprocess.run([cli, "study", "ioh", folder, "--best", table.name, "--out", staged],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        discard(staged)
        why = done.stderr.strip().splitlines()
        raise InputError(f"{cli} study ioh: " + (why[-1] if why else f"exit status {done.returncode}"))
    return staged


def commit(folder, staged):
    final = os.path.join(folder, FOLDER)
    shutil.rmtree(final, ignore_errors=True)
    os.replace(staged, final)


def discard(staged):
    """Removes a staged export that was not committed (None: nothing)."""
    if staged is not None:
        shutil.rmtree(staged, ignore_errors=True)
