"""The one error for bad input (CLI exit status 2): a key, its value and what is allowed.

A ``ValueError`` subclass, so callers that catch ``ValueError`` keep working; anything else that
escapes (a ``KeyError`` from a missing config section, say) is a bug and shows its traceback.
"""
from __future__ import annotations


class InputError(ValueError):
    """Bad input: the message names the key and the allowed range, in one line."""
