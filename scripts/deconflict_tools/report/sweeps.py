"""Parameter sweeps among a study's configurations: labels like
pso[phi_g=0.5,phi_p=0.1] are parsed into their parameters, and each
optimizer with two or more varying parameters becomes a sweep over its
first two (rows and columns), one panel per combination of the others.
"""


def parse_config(label):
    """('pso', {'phi_g': '0.5', ...}) from 'pso[phi_g=0.5,phi_p=0.1]', or None."""
    if not label.endswith("]") or "[" not in label:
        return None
    name, _, inner = label[:-1].partition("[")
    params = {}
    for part in inner.split(","):
        k, eq, v = part.partition("=")
        if not eq:
            return None
        params[k.strip()] = v.strip()
    return name.strip(), params


def sort_key(v):
    """Numbers in their order, before any other value."""
    try:
        return (0, float(v), "")
    except ValueError:
        return (1, 0.0, v)


def sweeps_of(labels):
    """For each optimizer with at least two varying parameters: (name, x, y,
    rest, {label: params}) where x and y are the first two varying parameters
    and rest the others (one heat-map panel per combination of their values)."""
    by_name = {}
    for lab in labels:
        parsed = parse_config(lab)
        if parsed:
            by_name.setdefault(parsed[0], {})[lab] = parsed[1]
    out = []
    for name, configs in by_name.items():
        keys = []
        for params in configs.values():
            keys += [k for k in params if k not in keys]
        varying = [k for k in keys if len({p.get(k) for p in configs.values()}) > 1]
        if len(varying) >= 2:
            out.append((name, varying[0], varying[1], varying[2:], configs))
    return out


def sweep_panels(x, y, rest, configs):
    """[(fixed values of the other varying parameters, {label: params})]."""
    panels = {}
    for lab, p in configs.items():
        if x in p and y in p:
            fixed = tuple((k, p.get(k, "")) for k in rest)
            panels.setdefault(fixed, {})[lab] = p
    return [(fixed, panels[fixed]) for fixed in sorted(panels, key=lambda f: [sort_key(v) for _, v in f])]
