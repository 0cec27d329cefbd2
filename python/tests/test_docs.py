"""The docstrings' examples run, and help() has something to say about every method."""

from __future__ import annotations

import doctest

import etact


def test_docstring_examples_run():
    result = doctest.testmod(etact, raise_on_error=False)
    assert result.attempted >= 4 and result.failed == 0


def test_every_public_method_is_documented():
    names = [n for n in dir(etact.Design) if not n.startswith("_")]
    assert {"from_file", "from_dict", "with_overrides", "to_dict", "summary", "simulate",
            "profile", "cycles", "max_frequency"} <= set(names)
    for n in names:
        assert getattr(etact.Design, n).__doc__, n
    assert etact.sweep.__doc__ and "DataFrame" in etact.sweep.__doc__
    assert etact.fit.__doc__ and "DataFrame" in etact.fit.__doc__
