"""What every figure of the tools shares: matplotlib on its headless
backend, the colours of a set of curves, and file names made from labels."""


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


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
