"""Problem.evaluate from Python against the C++ benchmark of the same batch
(bench/bench_problem.cpp: 64 vectors of a 5-UAV problem), in turns in one
run, serial and on TBB; prints the time per evaluation of each and their
ratio (median over the repetitions).

    PYTHONPATH=scripts:build/python /usr/bin/python3 -m deconflict_tools.bench_python build
        [--repetitions 7] [--seconds 0.5]

The module `deconflict` comes from the path (build/python for a build tree).
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

from deconflict_tools import files


def golden_batch(lower, upper, rows):
    """bench/bench_problem.cpp's batch, bit for bit."""
    dim = len(lower)
    return [[lower[d] + math.fmod((k * dim + d + 1) * 0.6180339887498949, 1.0) * (upper[d] - lower[d])
             for d in range(dim)] for k in range(rows)]


def cpp_time(build, parallel, seconds):
    """Microseconds per batch and the batch's cost sum, from Google Benchmark."""
    out = subprocess.run([os.path.join(build, "bench", "deconflict_bench"),
                          f"--benchmark_filter=BM_ProblemEvaluateBatch64/parallel:{parallel}/",
                          f"--benchmark_min_time={seconds}", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    run = json.loads(out)["benchmarks"][0]
    assert run["time_unit"] == "us"
    return run["real_time"], run["cost_sum"]


def python_time(problem, X, parallel, seconds):
    """Microseconds per batch of problem.evaluate(X), over about `seconds`."""
    calls, start = 0, time.perf_counter()
    while True:
        problem.evaluate(X, parallel=parallel)
        calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return elapsed / calls * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--repetitions", type=int, default=7)
    ap.add_argument("--seconds", type=float, default=0.5)
    args = ap.parse_args()
    import numpy as np
    try:
        import deconflict
    except ImportError as e:
        sys.exit(files.fail("deconflict_tools.bench_python", f"{e} (put the build's python folder on PYTHONPATH)"))

    problem = deconflict.Problem(deconflict.Scenario.generate("random", uavs=5, seed=1))
    lower, upper = problem.bounds
    X = np.array(golden_batch(list(lower), list(upper), 64))
    rows = len(X)
    print(f"batch of {rows} vectors of dimension {problem.dimension}; {args.repetitions} repetitions of "
          f"{args.seconds} s each side; µs per evaluation")
    for parallel in (0, 1):
        py_sum = sum(float(c) for c in problem.evaluate(X, parallel=bool(parallel)).cost)
        ratios = []
        for r in range(args.repetitions):
            cpp_us, cpp_sum = cpp_time(args.build, parallel, args.seconds)
            if not math.isclose(cpp_sum, py_sum, rel_tol=1e-12):
                sys.exit(f"the batches differ: cost sum {cpp_sum} in C++, {py_sum} in Python")
            py_us = python_time(problem, X, bool(parallel), args.seconds)
            ratios.append(py_us / cpp_us)
            print(f"  {'tbb' if parallel else 'serial'} round {r + 1}: C++ {cpp_us / rows:.3f}  "
                  f"Python {py_us / rows:.3f}  ratio {py_us / cpp_us:.3f}")
        print(f"{'tbb' if parallel else 'serial'}: Python / C++ per evaluation, median {statistics.median(ratios):.3f} "
              f"(min {min(ratios):.3f}, max {max(ratios):.3f})")


if __name__ == "__main__":
    main()
