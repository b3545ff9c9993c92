#!/usr/bin/python3
"""docs/ARCHITECTURE.md's dependency table against the code: for each folder
of C++ sources, the folders named in its "uses" column (remarks in
parentheses and outside libraries aside) are the ones it builds on, as its
sources' #include "FOLDER/..." lines show. Every listed folder sits above it
in the table (dependencies point inward) and is included directly, and every
folder it includes is listed or used by one listed. Usage:
test_architecture.py SOURCE_DIR"""

import os
import re
import sys
import unittest

SOURCE = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/', re.M)


def table_rows(markdown):
    """[(folder, [used folders or outside libraries])] of the table whose header is | folder | holds | uses |."""
    rows, in_table = [], False
    for line in markdown.splitlines():
        if line.startswith("| folder | holds | uses |"):
            in_table = True
            continue
        if in_table and not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        folder = re.fullmatch(r"`([a-z_]+)/`", cells[0]) if in_table and len(cells) == 3 else None
        if folder:
            uses = re.sub(r"\([^)]*\)", "", cells[2])
            rows.append((folder.group(1), [u.strip() for u in re.split(r"[,;]", uses) if u.strip()]))
    return rows


def included_folders(folder):
    """The other folders whose headers the C++ sources under `folder` include."""
    found = set()
    for parent, _, files in os.walk(os.path.join(SOURCE, folder)):
        for name in files:
            if name.endswith((".cpp", ".hpp")):
                with open(os.path.join(parent, name), encoding="utf-8") as f:
                    found.update(INCLUDE.findall(f.read()))
    found.discard(folder)
    return found


def closure(folder, uses):
    """`folder`'s listed folders and, through the table, theirs."""
    seen, todo = set(), list(uses.get(folder, []))
    while todo:
        f = todo.pop()
        if f not in seen:
            seen.add(f)
            todo.extend(uses.get(f, []))
    return seen


def problems(rows, includes):
    """What the table says wrongly, one line each; `includes` maps a folder to the folders it includes."""
    order = [folder for folder, _ in rows]
    uses = {folder: [u for u in used if u in order] for folder, used in rows}
    wrong = []
    for folder, _ in rows:
        above = order[: order.index(folder)]
        for used in uses[folder]:
            if used not in above:
                wrong.append(f"{folder}/ uses {used}/, which is not above it")
            if used not in includes[folder]:
                wrong.append(f"{folder}/ lists {used}/ but includes none of its headers")
        for used in sorted(includes[folder] - closure(folder, uses)):
            wrong.append(f"{folder}/ includes {used}/ headers but neither lists it nor uses a folder that does")
    return wrong


class DependencyTable(unittest.TestCase):
    def setUp(self):
        with open(os.path.join(SOURCE, "docs", "ARCHITECTURE.md"), encoding="utf-8") as f:
            self.rows = [(folder, used) for folder, used in table_rows(f.read())
                         if any(n.endswith((".cpp", ".hpp")) for _, _, files in os.walk(os.path.join(SOURCE, folder))
                                for n in files)]
        self.includes = {folder: included_folders(folder) for folder, _ in self.rows}

    def test_the_table_covers_every_library_folder(self):
        folders = [folder for folder, _ in self.rows]
        for folder in ("core", "geo", "detectors", "generators", "problems", "seeders", "optimizers", "solver",
                       "study", "cli", "apps", "python"):
            self.assertIn(folder, folders)

    def test_each_row_says_what_its_sources_include(self):
        self.assertEqual(problems(self.rows, self.includes), [])

    def test_the_check_sees_a_wrong_row(self):
        includes = {"core": set(), "detectors": {"core"}, "seeders": {"core", "detectors"}}
        right = [("core", ["Eigen"]), ("detectors", ["core", "TBB"]), ("seeders", ["detectors"])]
        self.assertEqual(problems(right, includes), [])
        self.assertEqual(problems([right[0], right[1], ("seeders", ["core"])], includes),
                         ["seeders/ includes detectors/ headers but neither lists it nor uses a folder that does"])
        self.assertEqual(problems([right[0], right[1], ("seeders", ["detectors", "core"])],
                                  dict(includes, seeders={"detectors"})),
                         ["seeders/ lists core/ but includes none of its headers"])
        self.assertEqual(problems([right[0], ("detectors", ["core", "seeders"]), right[2]], includes),
                         ["detectors/ uses seeders/, which is not above it",
                          "detectors/ lists seeders/ but includes none of its headers"])


if __name__ == "__main__":
    unittest.main()
