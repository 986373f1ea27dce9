"""Every public function and class (the ``__all__`` of formulations, solvers, studies) is documented.

In the spirit of python-control's ``docstrings_test.py``: a public name fails when it has no
docstring, no doctest example, or a numpydoc ``Parameters`` section that does not list its
signature's parameters in order. ``*args`` / ``**kwargs`` may be documented (as ``*args``,
``**options``, ...) or left out. A class documents its constructor in ``Parameters`` or, for a
dataclass whose fields are its constructor, in ``Attributes``. The examples themselves run as
doctests (``--doctest-modules`` in pyproject.toml). numpydoc is not a dependency: the sections
are parsed here (a header line underlined by dashes; an entry is ``name : type`` or ``name``
at the section's indentation, ``a, b : type`` documenting two).
"""
from __future__ import annotations

import importlib
import inspect

import pytest

PACKAGES = ("formulations", "solvers", "studies")


def section(doc: str, title: str) -> list[str] | None:
    """Lines of numpydoc section ``title`` of a cleaned docstring, or None if it has none."""
    lines = doc.splitlines()
    for i in range(len(lines) - 1):
        under = lines[i + 1].strip()
        if lines[i].strip() == title and under and set(under) == {"-"}:
            body = []
            for j in range(i + 2, len(lines)):
                nxt = lines[j + 1].strip() if j + 1 < len(lines) else ""
                if lines[j].strip() and nxt and set(nxt) == {"-"} and len(nxt) == len(lines[j].strip()):
                    break       # the next section's header
                body.append(lines[j])
            return body
    return None


def entries(body: list[str]) -> list[str]:
    """Documented names of a Parameters-like section, in order (``a, b : int`` gives a and b)."""
    indents = [len(line) - len(line.lstrip()) for line in body if line.strip()]
    if not indents:
        return []
    base = min(indents)
    names = []
    for line in body:
        if line.strip() and len(line) - len(line.lstrip()) == base:
            head = line.split(" : ")[0].strip()
            names += [n.strip().lstrip("*") for n in head.split(",") if n.strip()]
    return names


def public_objects():
    for pkg in PACKAGES:
        mod = importlib.import_module(pkg)
        for name in mod.__all__:
            obj = getattr(mod, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                yield pytest.param(obj, id=f"{pkg}.{name}")


def signature_names(obj) -> tuple[list[str], set[str]]:
    """(named parameters in order, the *args / **kwargs names) of a function or constructor."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return [], set()
    var = {inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD}
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    return [p.name for p in params if p.kind not in var], {p.name for p in params if p.kind in var}


def problem(obj) -> str | None:
    """What is wrong with the documentation of ``obj``, or None."""
    doc = inspect.getdoc(obj) if inspect.isfunction(obj) else obj.__dict__.get("__doc__")
    if not (doc and doc.strip()):
        return f"{obj.__qualname__} has no docstring"
    doc = inspect.cleandoc(doc)
    examples = section(doc, "Examples")
    if not (examples and any(line.lstrip().startswith(">>>") for line in examples)):
        return f"{obj.__qualname__}: no Examples section with a doctest"
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return None     # an exception's constructor is Exception's (*args)
    named, var = signature_names(obj)
    params = section(doc, "Parameters")
    if params is None and inspect.isclass(obj):
        attrs = section(doc, "Attributes")
        if attrs is not None:       # a dataclass: the fields it lists that are constructor arguments
            documented = [n for n in entries(attrs) if n in named]
            return None if documented == named else \
                f"{obj.__qualname__}: Attributes {documented} != fields {named}"
    if not named:
        return None
    if params is None:
        return f"{obj.__qualname__}: no Parameters section for {named}"
    documented = [n for n in entries(params) if n not in var]
    return None if documented == named else f"{obj.__qualname__}: Parameters {documented} != signature {named}"


@pytest.mark.parametrize("obj", list(public_objects()))
def test_documented(obj):
    assert problem(obj) is None, problem(obj)


def _swapped(a, b):
    """Two parameters in the wrong order.

    Parameters
    ----------
    b : int
    a : int

    Examples
    --------
    >>> 1
    1
    """


def _undocumented_kwarg(a, *, flag=False, **kwargs):
    """One keyword left out; ``**kwargs`` may be.

    Parameters
    ----------
    a : int

    Examples
    --------
    >>> 1
    1
    """


def _no_example(a):
    """Parameters but no example.

    Parameters
    ----------
    a : int
    """


def test_checker_catches_mistakes():
    """The check fails where it must (and passes a well-documented function)."""
    assert "!= signature ['a', 'b']" in problem(_swapped)
    assert "!= signature ['a', 'flag']" in problem(_undocumented_kwarg)
    assert "no Examples" in problem(_no_example)
    assert problem(lambda: None) is not None          # no docstring
    assert problem(problem) is not None               # this helper has no Examples
    from formulations import evaluate_at
    assert problem(evaluate_at) is None


def test_section_parser():
    """The parser itself, on a docstring whose answer is known."""
    doc = inspect.cleandoc('''Summary.

    Parameters
    ----------
    a, b : int
        Two.
    c
        Untyped, with a colon: here.
    **kwargs
        Passed on.

    Returns
    -------
    int
    ''')
    assert entries(section(doc, "Parameters")) == ["a", "b", "c", "kwargs"]
    assert entries(section(doc, "Returns")) == ["int"]
    assert section(doc, "Examples") is None
