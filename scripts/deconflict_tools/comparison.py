"""The statistics of a comparison of optimizers, as COCO/BBOB and IOHprofiler
draw them, on precision relative to each instance's best-known cost.

Precision of a cost c on an instance with best-known cost f*:
    gap = (c - f*) / |f*|    (>= 0 when f* is the best known).
A target tau is reached at the first evaluation whose incumbent is feasible
with gap <= tau. Targets are log-spaced from 1e-1 to 1e-4, so no run's cost
(the late one-at-a-time seed's, say) ever sets a scale.

  * runtimes to each target and ERT (Hansen et al., COCO): the evaluations
    (or seconds) summed over all runs, up to the hit or to the run's end,
    divided by the number of hits;
  * runtime ECDF over every (run, target) pair: the fraction reached within
    a budget b, drawn against log10 b;
  * fixed-budget gap: median and its 95 % bootstrap confidence interval
    (scipy.stats.bootstrap, percentile method);
  * over instances (each a block; a configuration's score on it is the
    median of its runs' gaps): Friedman's test, mean ranks, pairwise
    Wilcoxon signed-rank tests Holm-corrected (statsmodels), the
    matched-pairs rank-biserial correlation as effect size, and the
    Nemenyi critical difference for the diagram (Demsar 2006).

Everything here takes plain arrays, so that it can be tested on cases with
a known answer (tests/test_comparison.py).
"""

import math
import warnings

import numpy as np
from scipy import stats

INF = math.inf
ROUNDING = 1e-12  # relative gaps below this are rounding, not worse plans


def targets(count=7):
    """Log-spaced precision targets from 1e-1 down to 1e-4."""
    return np.logspace(-1.0, -4.0, count)


def gaps(costs, best):
    """Relative gaps of costs (an array) to best; infinite where a cost is."""
    costs = np.asarray(costs, dtype=float)
    scale = abs(best) if best != 0 else 1.0
    g = np.maximum(costs - best, 0.0) / scale
    # The same plan read back from a file may cost a few ulps more: that is the best known.
    return np.where(g < ROUNDING, 0.0, g)


def hits(evaluations, gap_trace, feasible, target_list):
    """For one run's trace (improvements in order: evaluations, gap,
    feasible), the evaluations at which each target is first reached (inf
    when never). The incumbent's gap never grows, so the first feasible point
    at or below a target is where it is reached."""
    evaluations = np.asarray(evaluations, dtype=float)
    g = np.where(np.asarray(feasible, dtype=bool), np.asarray(gap_trace, dtype=float), INF)
    g = np.minimum.accumulate(g) if g.size else g
    out = np.full(len(target_list), INF)
    if g.size:
        i = np.searchsorted(-g, -np.asarray(target_list, dtype=float), side="left")  # -g ascends
        reached = i < g.size
        out[reached] = evaluations[i[reached]]
    return out


def ert(runtimes, lengths):
    """ERT per target from a (runs x targets) array of runtimes (inf: not
    reached) and each run's length: (sum of min(runtime, length)) / hits;
    inf for a target no run reached."""
    runtimes = np.asarray(runtimes, dtype=float)
    lengths = np.asarray(lengths, dtype=float)[:, None]
    reached = np.isfinite(runtimes)
    spent = np.where(reached, runtimes, lengths).sum(axis=0)
    n = reached.sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n > 0, spent / np.maximum(n, 1), INF)


def ecdf(runtimes, budgets):
    """Fraction of (run, target) pairs reached within each budget."""
    flat = np.sort(np.asarray(runtimes, dtype=float).ravel())
    if flat.size == 0:
        return np.zeros(len(budgets))
    return np.searchsorted(flat, np.asarray(budgets, dtype=float), side="right") / flat.size


def median_ci(values, confidence=0.95, resamples=1000, seed=1):
    """(median, low, high): the median and its bootstrap percentile interval.
    Infinite values (no feasible solution) sort above every finite one."""
    v = np.asarray(values, dtype=float)
    med = float(np.median(v))
    if v.size < 2 or np.all(v == v[0]):
        return med, med, med
    with np.errstate(invalid="ignore"):  # inf - inf inside the resampling's statistics
        r = stats.bootstrap((v,), np.median, confidence_level=confidence, n_resamples=resamples,
                            method="percentile", random_state=np.random.default_rng(seed), vectorized=True)
    return med, float(r.confidence_interval.low), float(r.confidence_interval.high)


def finite_scores(scores):
    """Scores (instances x configurations) with infinities replaced by a
    value above every finite one, so that rank tests can compare them."""
    s = np.asarray(scores, dtype=float).copy()
    finite = s[np.isfinite(s)]
    top = (float(finite.max()) if finite.size else 0.0) * 10.0 + 1.0
    s[~np.isfinite(s)] = top
    return s


def mean_ranks(scores):
    """Mean rank of each configuration over instances (1 = best, ties
    averaged)."""
    s = finite_scores(scores)
    return stats.rankdata(s, axis=1).mean(axis=0)


def friedman(scores):
    """(statistic, p) of Friedman's test over instances (rows); None with
    fewer than 3 configurations or 2 instances."""
    s = finite_scores(scores)
    if s.shape[1] < 3 or s.shape[0] < 2:
        return None
    if np.all(s == s[:, :1]):  # every instance a tie: nothing to test
        return 0.0, 1.0
    r = stats.friedmanchisquare(*[s[:, j] for j in range(s.shape[1])])
    return float(r.statistic), float(r.pvalue)


def rank_biserial(x, y):
    """Matched-pairs rank-biserial correlation of x - y (Kerby 2014): (sum
    of the ranks of positive differences - that of negative ones) / total,
    zero differences dropped; -1 when x is always lower (better)."""
    d = np.asarray(x, dtype=float) - np.asarray(y, dtype=float)
    d = d[d != 0]
    if d.size == 0:
        return 0.0
    ranks = stats.rankdata(np.abs(d))
    return float((ranks[d > 0].sum() - ranks[d < 0].sum()) / ranks.sum())


def pairwise(scores, labels, alpha=0.05):
    """Every pair of configurations: Wilcoxon signed-rank test over
    instances, Holm-corrected, with the rank-biserial effect size and the
    median difference. Returns dicts a, b, p, p_holm, significant, effect,
    median_diff."""
    from statsmodels.stats.multitest import multipletests

    s = finite_scores(scores)
    pairs = []
    for i in range(len(labels)):
        for j in range(i + 1, len(labels)):
            d = s[:, i] - s[:, j]
            if np.all(d == 0):
                p = 1.0
            else:
                with warnings.catch_warnings():  # ties and zeros: scipy falls back to the normal approximation
                    warnings.simplefilter("ignore", UserWarning)
                    p = float(stats.wilcoxon(s[:, i], s[:, j], zero_method="wilcox").pvalue)
            pairs.append({"a": labels[i], "b": labels[j], "p": p, "effect": rank_biserial(s[:, i], s[:, j]),
                          "median_diff": float(np.median(d))})
    if pairs:
        reject, corrected, _, _ = multipletests([q["p"] for q in pairs], alpha=alpha, method="holm")
        for q, rj, pc in zip(pairs, reject, corrected):
            q["p_holm"], q["significant"] = float(pc), bool(rj)
    return pairs


def nemenyi_cd(k, n, alpha=0.05):
    """Nemenyi's critical difference of mean ranks for k configurations on
    n instances: q_alpha * sqrt(k (k + 1) / (6 n)), q from the studentized
    range distribution divided by sqrt 2."""
    if k < 2 or n < 1:
        return INF
    q = stats.studentized_range.ppf(1.0 - alpha, k, np.inf) / math.sqrt(2.0)
    return float(q * math.sqrt(k * (k + 1) / (6.0 * n)))


def cliques(labels, ranks, pairs):
    """Maximal runs of configurations, in mean-rank order, no two of which
    differ significantly (Holm-corrected Wilcoxon): the bars of a
    critical-difference diagram. Single configurations are left out."""
    order = sorted(range(len(labels)), key=lambda i: ranks[i])
    differ = {(q["a"], q["b"]) for q in pairs if q["significant"]}
    differ |= {(b, a) for a, b in differ}
    out = []
    for start in range(len(order)):
        end = start
        while end + 1 < len(order) and all((labels[order[m]], labels[order[end + 1]]) not in differ
                                           for m in range(start, end + 1)):
            end += 1
        if end > start and not any(s <= start and end <= e for s, e in out):
            out.append((start, end))
    return [[labels[order[m]] for m in range(s, e + 1)] for s, e in out]


def draw_cd(ax, labels, ranks, groups, cd=None):
    """A critical-difference diagram on ax: the mean-rank axis (best, 1, on
    the left), each configuration's name at its rank, a thick bar joining
    each group that does not differ significantly, and Nemenyi's CD as a
    scale bar."""
    k = len(labels)
    order = sorted(range(k), key=lambda i: ranks[i])
    half = (k + 1) // 2
    ax.set_xlim(0.5, k + 0.5)
    ax.set_ylim(-(half * 0.5 + 0.6), 1.7)
    ax.axis("off")
    ax.plot([1, k], [0, 0], color="black", lw=1)
    step = max(1, k // 10)  # tick labels that never run into each other
    for t in range(1, k + 1):
        ax.plot([t, t], [0, 0.12], color="black", lw=1)
        if (t - 1) % step == 0 or t == k:
            ax.text(t, 0.25, str(t), ha="center", va="bottom", fontsize=9)
    for n, i in enumerate(order):
        left = n < half
        depth = -(n + 1) if left else -(k - n)
        x_text = 0.55 if left else k + 0.45
        ax.plot([ranks[i], ranks[i]], [0, depth * 0.5 - 0.3], color="0.3", lw=0.8)
        ax.plot([ranks[i], x_text], [depth * 0.5 - 0.3] * 2, color="0.3", lw=0.8)
        ax.text(x_text, depth * 0.5 - 0.3, f"{labels[i]} ({ranks[i]:.2f})", ha="left" if not left else "right",
                va="center", fontsize=8)
    rank_of = dict(zip(labels, ranks))
    for g, members in enumerate(groups):
        lo, hi = min(rank_of[m] for m in members), max(rank_of[m] for m in members)
        y = -0.18 - 0.12 * g
        ax.plot([lo - 0.03, hi + 0.03], [y, y], color="black", lw=3, solid_capstyle="butt")
    if cd is not None and math.isfinite(cd) and cd < k:
        ax.plot([1, 1 + cd], [1.3, 1.3], color="black", lw=1.5)
        ax.text(1 + cd / 2, 1.38, f"Nemenyi CD = {cd:.2f}", ha="center", va="bottom", fontsize=8)
