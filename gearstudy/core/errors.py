"""The one error for bad input (CLI exit status 2): a key, its value and what is allowed.

A ``ValueError`` subclass, so callers that catch ``ValueError`` keep working; anything else that
escapes (a ``KeyError`` from a missing config section, say) is a bug and shows its traceback.
"""
from __future__ import annotations


class InputError(ValueError):
    """Bad input: the message names the key and the allowed range, in one line.

    Raised for every bad number or name of a config, a train file, a geometry block, a ``--set``
    override or a solver option (through :func:`gearstudy.core.checks.check_number` for numbers). The
    CLI prints the message and exits with status 2, without a traceback: the message is the whole report.

    A ``ValueError`` subclass, so callers that catch ``ValueError`` keep working; anything else that
    escapes (a ``KeyError`` from a missing config section, say) is a bug and shows its traceback.

    Examples
    --------
    >>> from gearstudy import GearPair, InputError
    >>> GearPair(km=-1.0)                  # doctest: +SKIP
    Traceback (most recent call last):
    InputError: parameter 'km' = -1.0 is out of range: allowed > 0 N/m
    """
