"""What every figure of the tools shares: matplotlib on its headless
backend, the colours of a set of curves, and file names made from labels."""


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def ecdf_axes(ax):
    """The axes of an ECDF of runtimes: log evaluations against the fraction
    of (run, target) pairs reached."""
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("fraction of (run, target) pairs")
    ax.grid(alpha=0.3, which="both")


def colours(n):
    """n distinguishable colours: tab10, then tab20, then a continuous map."""
    import matplotlib
    if n <= 10:
        cmap = matplotlib.colormaps["tab10"]
        return [cmap(i) for i in range(n)]
    if n <= 20:
        cmap = matplotlib.colormaps["tab20"]
        return [cmap(i) for i in range(n)]
    cmap = matplotlib.colormaps["viridis"]
    return [cmap(i / (n - 1)) for i in range(n)]


def slug(text):
    """A file-name-safe version of a configuration label."""
    out = "".join(c if c.isalnum() or c in "-_.=" else "_" for c in text)
    return out.strip("_") or "config"
