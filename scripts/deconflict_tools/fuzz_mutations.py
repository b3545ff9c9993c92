"""The fuzzer's mutations of an input file (fuzz.py says what is checked on
them): at the JSON level a number made extreme or nudged, a string made
hostile, a field dropped or misspelt, a list emptied, doubled or reversed,
a type changed, two UAVs' routes swapped; at the byte level a file cut
short, a NUL put in, a bit flipped. Every choice comes from the caller's
random.Random, so a seed gives the same cases.
"""
import copy
import json

EXTREME_NUMBERS = [0, -0.0, 1e-300, 1e-9, 0.5, -1, 1e9, 1e16, -1e16, 1e300, -1e300, 1.7e308, -1.7e308,
                   2 ** 31, 2 ** 53 + 1, 2 ** 63, -(2 ** 63), 1e6, -1e6, 1e7 + 1]
HOSTILE_STRINGS = ["", "a\nb", "x\ry", "\u0000", "\u001b[31mred", "..", "../x", "a/b", "é", "x" * 300, "pso", "none"]
HOSTILE_VALUES = [None, True, [], {}, "1", [1, 2, 3], {"x": 1}]


def paths_of(node, prefix=()):
    """Every (path, value) in a JSON tree, the root included."""
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths_of(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from paths_of(v, prefix + (i,))


def set_at(root, path, value):
    if not path:
        return value
    node = root
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return root


def mutate_json(doc, rng):
    doc = copy.deepcopy(doc)
    nodes = list(paths_of(doc))
    path, value = rng.choice(nodes)
    kind = rng.random()
    if isinstance(value, (int, float)) and not isinstance(value, bool) and kind < 0.6:
        choice = rng.random()
        if choice < 0.4:  # gentle: most such files stay valid and reach the solver
            new = value + rng.uniform(-0.2, 0.2) * max(1.0, abs(value))
        elif choice < 0.7:
            new = rng.choice(EXTREME_NUMBERS)
        elif choice < 0.9:
            new = value * rng.choice([-1, 10, 1e3, 1e6, 1e-6, 1 + 1e-12])
        else:
            new = value + rng.choice([-1e-9, 1e-9, -1, 1])
        return set_at(doc, path, new)
    if isinstance(value, str) and kind < 0.6:
        return set_at(doc, path, rng.choice(HOSTILE_STRINGS))
    if isinstance(value, dict) and value and kind < 0.5:
        key = rng.choice(list(value))
        action = rng.random()
        if action < 0.4:
            del value[key]
        elif action < 0.8:
            value[key[:-1] + "x" if len(key) > 1 else key + "x"] = value[key]  # a misspelling beside or instead
            if rng.random() < 0.5:
                del value[key]
        else:
            value["x-note"] = "annotations are allowed"
        return doc
    if isinstance(value, list) and kind < 0.5:
        action = rng.random()
        if action < 0.3 and value:
            del value[rng.randrange(len(value))]
        elif action < 0.6 and value:
            value.insert(rng.randrange(len(value) + 1), copy.deepcopy(rng.choice(value)))
        elif action < 0.8:
            value.clear()
        else:
            value.reverse()
        return doc
    return set_at(doc, path, rng.choice(HOSTILE_VALUES + EXTREME_NUMBERS[:4]))


def mutate_bytes(text, rng):
    data = bytearray(text.encode())
    action = rng.random()
    if not data:
        return b"{"
    if action < 0.4:
        return bytes(data[: rng.randrange(len(data))])
    if action < 0.7:
        at = rng.randrange(len(data))
        return bytes(data[:at] + b"\x00" + data[at:])
    at = rng.randrange(len(data))
    data[at] ^= 1 << rng.randrange(8)
    return bytes(data)


def swap_routes(doc, rng):
    """Two UAVs trade routes, or one takes another's reversed: new conflicts."""
    uavs = doc.get("uavs") if isinstance(doc, dict) else None
    if not isinstance(uavs, list) or len(uavs) < 2 or not all(isinstance(u, dict) and "waypoints" in u for u in uavs):
        return doc
    a, b = rng.sample(range(len(uavs)), 2)
    if rng.random() < 0.5:
        uavs[a]["waypoints"], uavs[b]["waypoints"] = uavs[b]["waypoints"], uavs[a]["waypoints"]
    else:
        uavs[a]["waypoints"] = list(reversed(copy.deepcopy(uavs[b]["waypoints"])))
    return doc


def mutant(doc, rng):
    """Bytes of a mutated copy of doc: one to three JSON mutations, sometimes
    a byte-level one on top, sometimes NaN/Infinity (which JSON lacks)."""
    if rng.random() < 0.2:
        doc = swap_routes(copy.deepcopy(doc), rng)
    for _ in range(rng.choice([0, 1, 1, 2, 3])):
        doc = mutate_json(doc, rng)
    text = json.dumps(doc, allow_nan=True, indent=1)
    if rng.random() < 0.1:
        return mutate_bytes(text, rng)
    return text.encode()
