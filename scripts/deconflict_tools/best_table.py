"""A suite's best-known table (bench/suite/SUITE-best.json, written only by
`deconflict suite refresh-best`): where it is, its entries, their costs, and
when a cost counts as beating one, as refresh-best decides it. A study
folder can stand in for a table: its cheapest feasible run per problem.
"""
import math
import os

from deconflict_tools import files, study_files
from deconflict_tools.files import InputError

DEFAULT_SUITE = "deconflict-v1"

# The relative tolerance of `deconflict suite refresh-best` (study/best_known.cpp):
# a cost read back from runs.csv and one recomputed from its solution file
# differ by rounding only.
REFRESH_TOLERANCE = 1e-9


def path_of(suite=DEFAULT_SUITE):
    """The suite's table in this source tree (it may not exist)."""
    return str(files.SOURCE_DIR / "bench" / "suite" / f"{suite}-best.json")


def load(path):
    """The table as JSON, checked to hold "instances"."""
    table = files.read_json(path)
    if not isinstance(table, dict) or not isinstance(table.get("instances"), dict):
        raise InputError(f"{path}: not a best-known table (needs \"instances\")")
    return table


def costs(path):
    """The cost of every entry that has one, by instance name."""
    best = {}
    for name, e in load(path)["instances"].items():
        if isinstance(e, dict) and "cost" in e:
            best[name] = files.number(e["cost"], f"{path}: {name}.cost")
    return best


def beats(cost, table_cost):
    """Whether `cost` improves on the table's, as refresh-best decides it."""
    return cost < table_cost - REFRESH_TOLERANCE * max(1.0, abs(table_cost))


def ties(cost, table_cost):
    """Whether `cost` is the table's but for refresh-best's rounding."""
    return abs(cost - table_cost) <= REFRESH_TOLERANCE * abs(table_cost)


def best_of_study(folder):
    """The cheapest feasible final cost per problem in a study folder's
    runs.csv: best-known costs from a longer study of the same problems."""
    path = os.path.join(folder, "runs.csv")
    if not os.path.exists(path):
        raise InputError(f"{folder}: not a study folder (no runs.csv)")
    best = {}
    for row in study_files.rows(path):
        try:
            cost, feasible = float(row["cost"]), row["feasible"] == "1"
        except (KeyError, ValueError):
            raise InputError(f"{path}: not a runs.csv (needs cost and feasible)") from None
        if feasible and math.isfinite(cost):
            best[row["problem"]] = min(best.get(row["problem"], math.inf), cost)
    return best


def suite_of(study):
    """The suite a study.json's problems come from, or None."""
    for entry in study.get("problems", []) if isinstance(study.get("problems"), list) else []:
        if isinstance(entry, dict) and isinstance(entry.get("suite"), str):
            return entry["suite"]
    return None


def read_best(study, path):
    """Best-known costs by instance name from the table or study folder at
    path, or from the table of the study's suite; {} and None when there is
    none. Returns the costs and the normalised path they came from."""
    if path is None:
        suite = suite_of(study)
        if suite is None:
            return {}, None
        path = path_of(suite)
        if not os.path.exists(path):
            return {}, None
    if os.path.isdir(path):
        return best_of_study(path), os.path.normpath(path)
    return costs(path), os.path.normpath(path)
