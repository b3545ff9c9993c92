#!/usr/bin/python3
"""The statistics of deconflict_tools.comparison on small cases whose answers are
known in closed form: runtimes to targets, ERT, the ECDF, Friedman's
statistic, the Wilcoxon exact p-value and its Holm correction, the
rank-biserial effect size, Nemenyi's critical difference (Demsar 2006,
Table 5) and the groups of a critical-difference diagram. Run by ctest with
PYTHONPATH=scripts."""

import math
import os
import tempfile
import unittest

import numpy as np

from deconflict_tools import best_table, comparison as c
from deconflict_tools.files import InputError
from deconflict_tools.report import precision

INF = math.inf


class Targets(unittest.TestCase):
    def test_log_spaced_from_a_tenth_to_ten_thousandth(self):
        t = c.targets(7)
        self.assertAlmostEqual(t[0], 1e-1)
        self.assertAlmostEqual(t[-1], 1e-4)
        self.assertAlmostEqual(t[1] / t[0], 10 ** -0.5)

    def test_gap_is_relative_to_the_best_known(self):
        np.testing.assert_allclose(c.gaps([110.0, 100.0, 100.01], 100.0), [0.1, 0.0, 1e-4])
        self.assertEqual(c.gaps([100.0 * (1 + 3e-16)], 100.0)[0], 0.0)  # rounding, not a worse plan


class Runtimes(unittest.TestCase):
    def test_first_feasible_point_at_or_below_each_target(self):
        h = c.hits([1, 5, 20], [0.5, 0.05, 0.0005], [True, True, True], [0.1, 0.001, 1e-4])
        np.testing.assert_array_equal(h, [5, 20, INF])

    def test_an_infeasible_incumbent_reaches_nothing(self):
        h = c.hits([1, 5, 20], [0.5, 0.01, 0.05], [True, False, True], [0.1, 0.02])
        np.testing.assert_array_equal(h, [20, INF])

    def test_ert_sums_every_runs_evaluations_over_the_hits(self):
        runtimes = np.array([[10, INF], [30, INF], [INF, INF]])
        e = c.ert(runtimes, [100, 100, 100])
        self.assertEqual(e[0], (10 + 30 + 100) / 2)
        self.assertEqual(e[1], INF)

    def test_ecdf_counts_run_target_pairs(self):
        runtimes = np.array([[10, 50], [30, INF]])
        np.testing.assert_allclose(c.ecdf(runtimes, [1, 10, 40, 1000]), [0, 0.25, 0.5, 0.75])


class Bootstrap(unittest.TestCase):
    def test_interval_holds_the_median(self):
        m, lo, hi = c.median_ci(np.arange(1, 102, dtype=float))
        self.assertEqual(m, 51)
        self.assertLess(lo, 51)
        self.assertGreater(hi, 51)
        # The median of 101 uniform points has a standard error near 5.
        self.assertGreater(hi - lo, 8)
        self.assertLess(hi - lo, 40)

    def test_constant_values_have_no_spread(self):
        self.assertEqual(c.median_ci([2.0, 2.0, 2.0]), (2.0, 2.0, 2.0))


class RankTests(unittest.TestCase):
    # A always best, B second, C last, on 10 instances, with distinct
    # differences: every rank is known.
    scores = np.array([[i * 0.01, 1 + i * 0.1, 3 + i * 0.3] for i in range(1, 11)])
    labels = ["A", "B", "C"]

    def test_mean_ranks(self):
        np.testing.assert_allclose(c.mean_ranks(self.scores), [1, 2, 3])

    def test_infeasible_ranks_last(self):
        s = self.scores.copy()
        s[:, 0] = INF
        np.testing.assert_allclose(c.mean_ranks(s), [3, 1, 2])

    def test_friedman_statistic_in_closed_form(self):
        # 12 / (n k (k+1)) * sum R_j^2 - 3 n (k+1), R = 10, 20, 30.
        stat, p = c.friedman(self.scores)
        self.assertAlmostEqual(stat, 12 / (10 * 3 * 4) * (100 + 400 + 900) - 3 * 10 * 4)
        self.assertAlmostEqual(p, math.exp(-stat / 2))  # chi-square with 2 degrees of freedom

    def test_wilcoxon_exact_p_holm_and_effect(self):
        pairs = {(q["a"], q["b"]): q for q in c.pairwise(self.scores, self.labels)}
        ab = pairs[("A", "B")]
        self.assertAlmostEqual(ab["p"], 2 / 2 ** 10)  # all 10 signs agree: exact two-sided
        self.assertAlmostEqual(ab["p_holm"], 3 * 2 / 2 ** 10)  # three equal p-values, the smallest times 3
        self.assertEqual(ab["effect"], -1.0)
        self.assertTrue(all(q["significant"] for q in pairs.values()))

    def test_rank_biserial_of_mixed_signs(self):
        # |d| = 1, 2, 3, 4 with signs -, -, -, +: (4 - 6) / 10.
        self.assertAlmostEqual(c.rank_biserial([0, 0, 0, 4], [1, 2, 3, 0]), -0.2)

    def test_nemenyi_cd_matches_demsar(self):
        # q_0.05 = 2.343 for k = 3 (Demsar 2006, Table 5a).
        self.assertAlmostEqual(c.nemenyi_cd(3, 10), 2.343 * math.sqrt(3 * 4 / 60), places=3)

    def test_groups_join_what_does_not_differ(self):
        ranks = [1.0, 2.0, 2.2]
        pairs = [{"a": "A", "b": "B", "significant": True}, {"a": "A", "b": "C", "significant": True},
                 {"a": "B", "b": "C", "significant": False}]
        self.assertEqual(c.cliques(self.labels, ranks, pairs), [["B", "C"]])
        for q in pairs:
            q["significant"] = True
        self.assertEqual(c.cliques(self.labels, ranks, pairs), [])


class BestKnown(unittest.TestCase):
    """The report's best known per problem: the table's unless a run beats
    it by more than refresh-best's rounding tolerance."""

    class Run:
        def __init__(self, problem, cost):
            self.problem, self.cost, self.feasible = problem, cost, True
            self.t_cost, self.t_feasible = [], []

    def best_known(self, runs, table):
        p = precision.Precision.__new__(precision.Precision)
        p.runs, p.table_best = runs, table
        return p, p.best_known()

    def test_a_tie_within_rounding_is_the_tables(self):
        p, best = self.best_known([self.Run("a", 100.0 * (1 - 1e-12)), self.Run("b", 50.0)],
                                  {"a": 100.0, "b": 50.0})
        self.assertEqual((p.beaten, p.from_table), (0, 2))
        self.assertEqual(best, {"a": 100.0, "b": 50.0})

    def test_a_real_improvement_beats_the_table(self):
        p, best = self.best_known([self.Run("a", 99.0), self.Run("b", 51.0), self.Run("c", 7.0)],
                                  {"a": 100.0, "b": 50.0})
        self.assertEqual((p.beaten, p.from_table), (1, 1))
        self.assertEqual(best, {"a": 99.0, "b": 50.0, "c": 7.0})

    def test_a_study_folder_gives_its_cheapest_feasible_run_per_problem(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "runs.csv"), "w") as f:
                f.write("problem,cost,feasible\na,10.5,1\na,9.5,1\na,1.0,0\nb,3.0,1\nc,2.0,0\n")
            best, path = best_table.read_best({}, d)
        self.assertEqual(best, {"a": 9.5, "b": 3.0})  # an infeasible run's cost is no best known
        self.assertEqual(path, os.path.normpath(d))
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(InputError):
                best_table.read_best({}, d)


if __name__ == "__main__":
    unittest.main()
