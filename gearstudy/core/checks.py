"""The one checker of a number against its allowed range, and the one way to say the range.

Every bad number in gearstudy (a config key, a train-file entry, a geometry value, an option) is
refused by :func:`check_number` with one :class:`~gearstudy.core.errors.InputError` naming the key,
the value and :func:`range_text` of what is allowed.

Imports only :mod:`gearstudy.core.errors`.
"""
from __future__ import annotations

import math

from gearstudy.core.errors import InputError


def range_text(lower: float, inclusive: bool = True, upper: float = math.inf, upper_inclusive: bool = True,
               unit: str = "-") -> str:
    """The allowed range of a number, as error messages state it.

    Parameters
    ----------
    lower : float
        The lower bound (``-inf``: none).
    inclusive : bool
        Whether the lower bound itself is allowed.
    upper : float
        The upper bound (``inf``: none).
    upper_inclusive : bool
        Whether the upper bound itself is allowed.
    unit : str
        Appended after the range unless ``"-"`` (dimensionless).

    Returns
    -------
    str
        ``">= 0 N/m"``, ``"> 1 and < 2"``, ``"<= 5"`` or ``"any finite number"``.
    """
    low = "" if lower == -math.inf else f"{'>=' if inclusive else '>'} {lower:g}"
    high = "" if upper == math.inf else f"{'<=' if upper_inclusive else '<'} {upper:g}"
    text = " and ".join(t for t in (low, high) if t) or "any finite number"
    return text if unit == "-" else f"{text} {unit}"


def check_number(where: str, value, lower: float = -math.inf, inclusive: bool = True, upper: float = math.inf,
                 upper_inclusive: bool = True, unit: str = "-", integer: bool = False, why: str = "",
                 show=repr) -> float:
    """``value`` as a float (an int if ``integer``), or an InputError naming ``where`` and the range.

    The one range check of the package: every config key, train-file entry, geometry value and
    option goes through it, so every refusal reads alike.

    Parameters
    ----------
    where : str
        The key as the user wrote it (``"train file t.yaml: meshes[0].km"``).
    value : object
        The value to check: a real number (not a bool), finite, within the bounds.
    lower : float
        The lower bound (``-inf``: none).
    inclusive : bool
        Whether ``lower`` itself is allowed.
    upper : float
        The upper bound (``inf``: none).
    upper_inclusive : bool
        Whether ``upper`` itself is allowed.
    unit : str
        The unit the message names (``"-"``: dimensionless); the range as :func:`range_text` writes it.
    integer : bool
        The value must be a whole number (returned as ``int``).
    why : str
        Why the bound is there, appended to the out-of-range message in parentheses.
    show : callable
        How the out-of-range message writes the value (``repr``: exactly as given).

    Returns
    -------
    float or int
        ``float(value)``, or ``int(value)`` with ``integer``.

    Raises
    ------
    InputError
        Not a number (a bool counts as none), not finite, not whole where it must be, or out of range.
    """
    allowed = range_text(lower, inclusive, upper, upper_inclusive, unit)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where} must be a number ({allowed}), got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{where} must be finite ({allowed}), got {value!r}")
    if integer and value != int(value):
        raise InputError(f"{where} must be a whole number ({allowed}), got {value!r}")
    if value < lower or (value == lower and not inclusive) or value > upper or (value == upper and not upper_inclusive):
        raise InputError(f"{where} = {show(value)} is out of range: allowed {allowed}" + (f" ({why})" if why else ""))
    return int(value) if integer else float(value)


def as_number(value):
    """``'1e5'`` and ``'1.0e5'`` (strings to YAML 1.1) as numbers; anything else as it is.

    YAML 1.1 reads a float only with a dot *and* a signed exponent (``1.0e+5``), so a train file's
    ``km: 6e6`` arrives as a string; this turns it back into the number it means, before the range check.

    Parameters
    ----------
    value : object
        A value read from YAML.

    Returns
    -------
    int, float or object
        An ``int`` for a string of digits (an optional sign), a ``float`` for any other string
        ``float()`` reads, else ``value`` unchanged (a string that is no number stays a string, so
        the range check names it).
    """
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            return value
        return int(number) if number.is_integer() and value.strip().lstrip("+-").isdigit() else number
    return value
