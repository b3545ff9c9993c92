#!/usr/bin/python3
"""The in-tree path of docs/ADDING_AN_OPTIMIZER.md, carried out as written:
every code block after a line "<!-- in-tree step -->" runs, in order, at the
root of a copy of the source tree (```sh blocks with sh -e, ```diff blocks
with patch -p1, as the guide says). The files the steps change or add are
then built, before the installed library, into a program with the
registry-wide tests (tests/test_optimizers.cpp) and the README check
(tests/test_readme.cpp) of the copy, and the registry-wide tests of every
optimizer the steps added and the README check must pass. Exit 77 (skipped)
when a program the steps need is missing.

Usage: in_tree_guide.py BUILD SOURCE WORK [LAUNCHER]"""

import filecmp
import os
import re
import shutil
import subprocess
import sys

MARKER = "<!-- in-tree step -->"
RUNNERS = {"sh": ["sh", "-e", "-c"], "diff": ["patch", "-p1"]}
LIBRARY_FOLDERS = ("core", "geo", "detectors", "generators", "problems", "seeders", "optimizers", "solver", "study")


def fail(message):
    sys.exit(f"in_tree_guide: {message}")


def steps(guide):
    """[(kind, code)] of the blocks following the marker, in order."""
    found = []
    for m in re.finditer(re.escape(MARKER) + r"\n```(\w+)\n(.*?)\n```\n", guide, re.S):
        if m.group(1) not in RUNNERS:
            fail(f"a step is a ```{m.group(1)} block; this test runs only {', '.join(RUNNERS)}")
        found.append((m.group(1), m.group(2) + "\n"))
    if guide.count(MARKER) != len(found):
        fail(f"{guide.count(MARKER)} step markers but {len(found)} blocks right after one")
    return found


def copy_tree(source, tree):
    """The source tree without version control and build trees."""
    def ignored(folder, names):
        return [n for n in names if n in (".git", "__pycache__") or
                os.path.exists(os.path.join(folder, n, "CMakeCache.txt"))]
    shutil.copytree(source, tree, ignore=ignored, symlinks=True)


def run_step(kind, code, tree):
    if kind == "sh":
        done = subprocess.run(RUNNERS[kind] + [code], cwd=tree, capture_output=True, text=True)
    else:
        done = subprocess.run(RUNNERS[kind], cwd=tree, input=code, capture_output=True, text=True)
    if done.returncode != 0:
        fail(f"the step\n{code}failed ({done.returncode}):\n{done.stdout}{done.stderr}")


def changed_sources(source, tree):
    """The library .cpp files the steps changed or added, relative to the tree."""
    changed = []
    for folder in LIBRARY_FOLDERS:
        for parent, _, names in os.walk(os.path.join(tree, folder)):
            for name in names:
                path = os.path.relpath(os.path.join(parent, name), tree)
                original = os.path.join(source, path)
                same = os.path.exists(original) and filecmp.cmp(original, os.path.join(tree, path), shallow=False)
                if name.endswith(".cpp") and not same:
                    changed.append(path)
    return sorted(changed)


def run(what, command, **kw):
    done = subprocess.run(command, capture_output=True, text=True, **kw)
    if done.returncode != 0:
        fail(f"{what} failed ({done.returncode}):\n{done.stdout}{done.stderr}")
    return done.stdout


PROJECT = """cmake_minimum_required(VERSION 3.20)
project(in_tree_guide LANGUAGES CXX)
find_package(deconflict REQUIRED)
find_package(GTest REQUIRED)
add_executable(guide_tests {sources})
target_include_directories(guide_tests BEFORE PRIVATE {tree})
target_link_libraries(guide_tests PRIVATE deconflict::deconflict GTest::gtest_main)
target_compile_definitions(guide_tests PRIVATE DECONFLICT_SOURCE_DIR="{tree}")
"""


def build_tests(build, tree, sources, work, launcher):
    prefix, project = os.path.join(work, "prefix"), os.path.join(work, "project")
    run("cmake --install", ["cmake", "--install", build, "--prefix", prefix])
    os.makedirs(project)
    with open(os.path.join(project, "CMakeLists.txt"), "w", encoding="utf-8") as f:
        f.write(PROJECT.format(sources=" ".join(os.path.join(tree, s) for s in sources), tree=tree))
    configure = ["cmake", "-S", project, "-B", project + "/build", "-DCMAKE_PREFIX_PATH=" + prefix,
                 "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF", "-DCMAKE_BUILD_TYPE=Release"]
    if launcher:
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=" + launcher)
    run("configuring the tests of the copy", configure)
    run("building the tests of the copy", ["cmake", "--build", project + "/build", "-j2"])
    return os.path.join(project, "build", "guide_tests")


def registry_params(program):
    """The optimizers the registry-wide tests of `program` are instantiated for."""
    listing = run(f"{program} --gtest_list_tests", [program, "--gtest_list_tests",
                                                    "--gtest_filter=Registry/EveryOptimizer.*"])
    return {m.group(1) for m in re.finditer(r"^  \S+/(\S+)\s+# GetParam\(\) = ", listing, re.M)}


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    build, source, work = (os.path.abspath(a) for a in sys.argv[1:4])
    launcher = sys.argv[4] if len(sys.argv) > 4 else ""
    for program in ("sh", "patch"):
        if not shutil.which(program):
            print(f"SKIPPED: the guide's steps need `{program}`, which is not installed")
            sys.exit(77)
    with open(os.path.join(source, "docs", "ADDING_AN_OPTIMIZER.md"), encoding="utf-8") as f:
        found = steps(f.read())
    if len(found) < 2:
        fail("the guide's in-tree section has fewer than two marked steps")
    shutil.rmtree(work, ignore_errors=True)
    tree = os.path.join(work, "tree")
    copy_tree(source, tree)
    for kind, code in found:
        run_step(kind, code, tree)
    sources = changed_sources(source, tree)
    print("the steps changed or added:", ", ".join(sources) or "no library source")
    program = build_tests(build, tree, sources + ["tests/test_optimizers.cpp", "tests/test_readme.cpp"], work,
                          launcher)
    added = registry_params(program) - registry_params(os.path.join(build, "tests", "test_optimizers"))
    if not added:
        fail("after the steps the registry holds no optimizer it did not hold before")
    print("optimizers added:", ", ".join(sorted(added)))
    tests = ":".join(f"Registry/EveryOptimizer.*/{p}" for p in sorted(added)) + ":Readme.*"
    done = subprocess.run([program, "--gtest_filter=" + tests], capture_output=True, text=True)
    print(done.stdout[-3000:], done.stderr[-2000:])
    if done.returncode != 0:
        fail("the registry-wide tests or the README check fail on the result of the steps")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
