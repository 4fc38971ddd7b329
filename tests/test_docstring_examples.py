"""Every ``Examples`` section in the package's docstrings runs and gives what it shows.

Only modules that have examples are collected, so each case tries something.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import bimnav

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _modules_with_examples() -> list[str]:
    names = []
    finder = doctest.DocTestFinder()
    # __main__ modules run the program when imported
    for m in pkgutil.walk_packages(bimnav.__path__, "bimnav."):
        if m.name.endswith("__main__"):
            continue
        module = importlib.import_module(m.name)
        if any(t.examples for t in finder.find(module)):
            names.append(m.name)
    return sorted(names)


MODULES = _modules_with_examples()


def test_the_package_has_examples():
    assert len(MODULES) >= 20


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=FLAGS, verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples in {name} failed"
