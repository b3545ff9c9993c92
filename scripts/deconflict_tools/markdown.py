"""Markdown as the tools write it: tables (whole, or a header and then rows
for a table printed as its rows come in) and the numbers in their cells,
where – stands for a value that is not there (not reached, no solution).
"""
import math

DASH = "–"


def row(cells):
    return "| " + " | ".join(str(c) for c in cells) + " |"


def rule(columns, spaced=False):
    """The line under the header: |---|---| or, spaced, | --- | --- |."""
    return row(["---"] * columns) if spaced else "|" + "---|" * columns


def header(columns, spaced=False):
    return [row(columns), rule(len(columns), spaced)]


def table(columns, rows, spaced=False):
    """The lines of a table, without a blank line after it."""
    return header(columns, spaced) + [row(r) for r in rows]


def fmt(x, digits=3):
    if x is None or not math.isfinite(x):
        return DASH
    return f"{x:.{digits}f}"


def fmt_sig(x, sig=4):
    """x with sig significant digits, no exponent."""
    if x is None or not math.isfinite(x):
        return DASH
    if x == 0:
        return "0"
    decimals = sig - 1 - math.floor(math.log10(abs(x)))
    return f"{x:.{min(max(decimals, 0), 9)}f}"


def fmt_ms(seconds, sig=4):
    """A time in milliseconds with sig significant digits, no exponent."""
    return fmt_sig(None if seconds is None else 1e3 * seconds, sig)


def fmt_g(x):
    if x is None or not math.isfinite(x):
        return DASH
    if abs(x) >= 1e5 or (x != 0 and abs(x) < 1e-3):
        return f"{x:.3g}"
    return f"{x:.4g}"


def fmt_pct(k, n):
    return f"{100.0 * k / n:.1f} %" if n else DASH


def fmt_gap(x):
    """A relative gap: inf without a feasible solution, else 3 digits."""
    if not math.isfinite(x):
        return "inf"
    if x == 0:
        return "0"
    return f"{x:.2e}"


def fmt_evals(x):
    if not math.isfinite(x):
        return DASH
    return f"{x:.0f}" if x < 1e6 else f"{x:.2e}"


def plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")
