"""The Python snippet of the README ("From Python") runs as written: the
section's ```python blocks in order, in one namespace, in a scratch folder.
(Those of docs/ADDING_AN_OPTIMIZER.md are parts of examples/python/, run as
tests themselves, and tests/test_adding_an_optimizer.cpp finds them there.)"""
import os
import re

import pytest

import deconflict

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def snippets(path, heading):
    text = open(os.path.join(ROOT, path), encoding="utf-8").read()
    start = text.index("\n" + heading + "\n")
    level = heading.split()[0]
    following = re.search(r"\n#{1,%d} " % len(level), text[start + len(heading) + 2:])
    section = text[start:start + len(heading) + 2 + following.start()] if following else text[start:]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert blocks, f"{path}: no python snippet under {heading}"
    return blocks


@pytest.mark.parametrize("path, heading", [("README.md", "## From Python")])
def test_the_snippets_run(path, heading, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = {c["name"] for c in deconflict.optimizer_catalog()}
    namespace = {"__name__": "__snippet__"}
    try:
        for block in snippets(path, heading):
            exec(compile(block, f"{path} ({heading})", "exec"), namespace)
    finally:
        for name in {c["name"] for c in deconflict.optimizer_catalog()} - before:
            deconflict.unregister_optimizer(name)
