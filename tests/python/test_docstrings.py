"""Every public name of the module documents itself for help(): each function
and class has a docstring that names each of its arguments and shows an
example, and the examples run as written (doctest); each method and
property of a class has a docstring, a method's naming its arguments."""
import doctest
import inspect
import re

import pytest

import deconflict


def signature_line(doc, name):
    """pybind11's first docstring line, "name(arg: type, ...) -> type", or None."""
    first = doc.split("\n", 1)[0]
    return first if re.match(re.escape(name) + r"\(.*\)( -> .*)?$", first) else None


def text_of(obj, name):
    """The docstring help() shows, without the signature line that pybind11
    (or NamedTuple, when a class has no docstring) puts first."""
    doc = obj.__doc__ or ""
    if signature_line(doc, name):
        doc = doc.split("\n", 1)[1] if "\n" in doc else ""
    return inspect.cleandoc(doc).strip()


def top_level_split(text):
    """text split at the commas outside brackets."""
    parts, depth, current = [], 0, ""
    for c in text:
        depth += c in "([{"
        depth -= c in ")]}"
        if c == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += c
    return parts + [current] if current.strip() else parts


def argument_names(obj, name):
    """The arguments a caller names: from pybind11's signature line, else
    from Python's; self, * and the catch-alls aside."""
    line = signature_line(obj.__doc__ or "", name)
    if line is not None and not inspect.isfunction(obj):
        inside = line[len(name) + 1:line.rindex(")")]
        names = [part.split(":")[0].split("=")[0].strip() for part in top_level_split(inside)]
    else:
        names = [p.name for p in inspect.signature(obj).parameters.values()
                 if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    return [n for n in names if n not in ("self", "*", "/") and not n.startswith("*")]


def missing_arguments(text, names):
    return [n for n in names if not re.search(r"\b" + re.escape(n) + r"\b", text)]


def public():
    return [(name, getattr(deconflict, name)) for name in sorted(deconflict.__all__)]


def members(cls):
    """A class's own public methods and properties, each with its docstring's owner."""
    for name, attribute in sorted(vars(cls).items()):
        if name.startswith("_") or name in getattr(cls, "_fields", ()):
            continue  # a NamedTuple's fields: the class's docstring names them
        yield name, attribute if isinstance(attribute, property) else getattr(cls, name)


def test_all_lists_every_public_name():
    defined = {name for name, value in vars(deconflict).items()
               if not name.startswith("_") and getattr(value, "__module__", "").startswith("deconflict")}
    assert defined == set(deconflict.__all__)


@pytest.mark.parametrize("name, obj", public())
def test_each_function_and_class_says_its_arguments_with_an_example(name, obj, tmp_path, monkeypatch):
    text = text_of(obj, name)
    assert text, f"{name}: no docstring"
    named = text
    if not inspect.isclass(obj):
        names = argument_names(obj, name)
    elif hasattr(obj, "_fields"):
        names = list(obj._fields)
    elif signature_line(obj.__init__.__doc__ or "", "__init__"):  # a constructor bound from C++
        names = argument_names(obj.__init__, "__init__")
        named += "\n" + text_of(obj.__init__, "__init__")
    else:
        names = []
    assert not missing_arguments(named, names), f"{name}: the docstring does not name {missing_arguments(named, names)}"
    assert ">>> " in text, f"{name}: the docstring has no example"
    monkeypatch.chdir(tmp_path)  # examples may write files
    test = doctest.DocTestParser().get_doctest(text, {"deconflict": deconflict}, name, None, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0, f"{name}: its example does not run as written"


@pytest.mark.parametrize("name, cls", [(n, o) for n, o in public() if inspect.isclass(o)])
def test_each_method_and_property_has_a_docstring(name, cls):
    undocumented, unnamed = [], []
    for member, obj in members(cls):
        text = text_of(obj, member)
        if not text:
            undocumented.append(member)
        elif not isinstance(obj, property) and missing_arguments(text, argument_names(obj, member)):
            unnamed.append(member)
    assert not undocumented, f"{name}: no docstring for {undocumented}"
    assert not unnamed, f"{name}: docstrings that do not name their arguments: {unnamed}"
