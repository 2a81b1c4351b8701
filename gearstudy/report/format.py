"""Number and label formatting for the report: Unicode minus, ``× 10ⁿ``, "—" for anything missing.

Pure functions of their arguments (no pandas I/O, no templates): what a number looks like on the
page is decided here once.
"""
from __future__ import annotations

import math
import re

import pandas as pd
from markupsafe import Markup

DASH = "—"
NBSP = "\u00a0"  # inside numbers ("2.54 × 10⁵") and between number and unit

from gearstudy.core.vocabulary import REGIME_ABBR, REGIME_LABELS, REGIMES  # noqa: F401  (re-exported)

HOLDS_LABELS = {"yes": "holds", "no": "does not hold", "partly": "holds partly", "n/a": "not decidable"}
HOLDS_CLASS = {"yes": "yes", "no": "no", "partly": "partly", "n/a": "na"}

# how a swept / tabulated parameter is shown: (label html, unit, scale from SI, significant digits)
AXES = {
    "backlash_m": (Markup("backlash <var>b</var>"), "µm", 1e6, 3),
    "cm": (Markup("mesh damping <var>c</var><sub>m</sub>"), "N·s/m", 1.0, 3),
    "damping_scale": (Markup("damping scale (<var>c</var><sub>t1</sub>, <var>c</var><sub>t2</sub>, "
                             "<var>c</var><sub>m</sub> × factor)"), "", 1.0, 3),
    "speed_rpm": (Markup("input speed <var>n</var><sub>1</sub>"), "rpm", 1.0, 4),
    "Omega": (Markup("frequency ratio <var>Ω</var>"), "", 1.0, 3),
    "km_var": (Markup("stiffness variation <var>k</var><sub>var</sub>"), "", 1.0, 3),
}
AXIS_TEXT = {"backlash_m": "b", "cm": "cm", "damping_scale": "damping scale", "speed_rpm": "n1", "Omega": "Ω",
             "km_var": "km_var"}

SYMBOL_HTML = {
    "z1": "<var>z</var><sub>1</sub>", "z2": "<var>z</var><sub>2</sub>", "m": "<var>m</var>",
    "I1": "<var>I</var><sub>1</sub>", "I2": "<var>I</var><sub>2</sub>",
    "rb1": "<var>r</var><sub>b1</sub>", "rb2": "<var>r</var><sub>b2</sub>",
    "kt1": "<var>k</var><sub>t1</sub>", "kt2": "<var>k</var><sub>t2</sub>",
    "ct1": "<var>c</var><sub>t1</sub>", "ct2": "<var>c</var><sub>t2</sub>",
    "cm": "<var>c</var><sub>m</sub>", "km": "<var>k</var><sub>m</sub>",
    "em": "<var>e</var><sub>m</sub>", "er": "<var>e</var><sub>r</sub>",
    "T1": "<var>T</var><sub>1</sub>", "T2": "<var>T</var><sub>2</sub>", "phi": "<var>φ</var>",
    "backlash_m": "<var>b</var>", "speed_rpm": "<var>n</var><sub>1</sub>",
    "contact_ratio": "<var>ε</var>", "km_var": "<var>k</var><sub>var</sub>",
}

_SUPERSCRIPT = str.maketrans("0123456789-+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺")


def finite(x) -> bool:
    """Whether ``x`` is a finite number (not None, str or bool).

    Parameters
    ----------
    x : object
        Anything.

    Returns
    -------
    bool
        True for a finite number.
    """
    try:
        return x is not None and not isinstance(x, (str, bool)) and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def fmt_num(x, sig: int = 3, unit: str | None = None, scale: float = 1.0, sci_low: float = 1e-3,
            sci_high: float = 1e5, sign: bool = False, exact: bool = False) -> str:
    """A number as report text.

    Format a number with ``sig`` significant digits (Unicode minus, ``× 10ⁿ`` outside
    [sci_low, sci_high)); "—" for None/NaN/inf. ``scale`` multiplies first (e.g. 1e6 for µm);
    ``exact`` strips trailing zeros (parameter values); ``sign`` forces a leading "+".

    Parameters
    ----------
    x : float
        The number (SI).
    sig : int
        Significant digits.
    unit : str, optional
        Appended after a no-break space.
    scale : float
        Multiplies ``x`` first (1e6: m → µm).
    sci_low, sci_high : float
        Outside [sci_low, sci_high) the number is written as m × 10ⁿ.
    sign : bool
        A leading "+" for positive numbers.
    exact : bool
        Trailing zeros stripped.

    Returns
    -------
    str
        The text ("—" for a missing number).
    """
    if not finite(x):
        return DASH
    v = float(x) * scale
    if v == 0.0:
        s = "0"
    else:
        e = math.floor(math.log10(abs(v)))
        if abs(v) >= sci_high or abs(v) < sci_low:
            mant = round(v / 10.0**e, sig - 1)
            if abs(mant) >= 10.0:
                mant, e = mant / 10.0, e + 1
            ms = f"{mant:.{max(sig - 1, 0)}f}"
            if exact and "." in ms:
                ms = ms.rstrip("0").rstrip(".")
            s = f"{ms}{NBSP}×{NBSP}10{str(e).translate(_SUPERSCRIPT)}"
        else:
            decimals = max(sig - 1 - e, 0)
            s = f"{round(v, decimals):.{decimals}f}"
            if exact and "." in s:
                s = s.rstrip("0").rstrip(".")
    if s.startswith("-"):
        s = "−" + s[1:]
    elif sign and v > 0:
        s = "+" + s
    if s in ("−0", "+0"):
        s = "0"
    return f"{s}{NBSP}{unit}" if unit else s


def fmt_pm(value, error, unit: str | None = None, max_sig: int = 6) -> tuple[str, str]:
    """A value and its error as text, to the same decimal place.

    (value, error) strings: the error to 2 significant digits and the value to the same decimal
    place, as long as that needs at most ``max_sig`` digits of the value; otherwise (or when the
    error is missing/zero) each is formatted on its own.

    Parameters
    ----------
    value, error : float
        The value and its (standard) error.
    unit : str, optional
        Appended to the value.
    max_sig : int
        Most significant digits of the value.

    Returns
    -------
    tuple of str
        (value text, error text).
    """
    if not finite(value):
        return DASH, fmt_num(error, 2)
    v, err = float(value), float(error) if finite(error) else math.nan
    if not (err > 0) or not (1e-6 <= err < 1e5) or abs(v) >= 1e6:
        return fmt_num(v, 3, unit), fmt_num(error, 2)
    decimals = max(1 - math.floor(math.log10(err)), 0)
    if v != 0 and decimals + 1 + math.floor(math.log10(abs(v))) > max_sig:
        return fmt_num(v, max_sig, unit), fmt_num(err, 2)
    vs = f"{round(v, decimals):.{decimals}f}"
    vs = vs[1:] if re.fullmatch(r"-0\.?0*", vs) else vs.replace("-", "−")
    return (f"{vs}{NBSP}{unit}" if unit else vs), f"{round(err, decimals):.{decimals}f}"


def fmt_pct(x, sig: int = 2) -> str:
    """A fraction as a percentage ("—" if missing).

    Parameters
    ----------
    x : float
        The fraction (0.5 → "50 %").
    sig : int
        Significant digits.

    Returns
    -------
    str
        The text.
    """
    return DASH if not finite(x) else fmt_num(100.0 * float(x), sig=sig, sci_low=1e-2) + " %"


def fmt_int(x) -> str:
    """A number rounded to an integer ("—" if missing).

    Parameters
    ----------
    x : float
        The number.

    Returns
    -------
    str
        The text.
    """
    return str(int(round(float(x)))) if finite(x) else DASH


def fmt_count(x) -> str:
    """Impacts per period: whole numbers as integers, otherwise 3 significant digits.

    Parameters
    ----------
    x : float
        The count.

    Returns
    -------
    str
        The text ("—" if missing).
    """
    if not finite(x):
        return DASH
    v = float(x)
    return str(int(round(v))) if abs(v - round(v)) < 1e-9 else fmt_num(v, 3)


def fmt_duration(seconds) -> str:
    """A duration: seconds below a minute, else "m min ss s" or "h h mm min".

    Parameters
    ----------
    seconds : float
        The duration (s).

    Returns
    -------
    str
        The text ("—" if missing).
    """
    if not finite(seconds):
        return DASH
    s = float(seconds)
    if s < 60:
        return fmt_num(s, 3, "s")
    m, sec = divmod(int(round(s)), 60)
    h, m = divmod(m, 60)
    if h:
        return f"{h} h {m:02d} min"
    return f"{m} min {sec:02d} s"


def fmt_axis(col: str, v, unit: bool = True) -> str:
    """A grid/sweep coordinate (b in µm, cm in N·s/m, n1 in rpm), trailing zeros stripped.

    Parameters
    ----------
    col : str
        The column (a key of AXES: its unit, scale and digits).
    v : float
        The value (SI).
    unit : bool
        Append the unit.

    Returns
    -------
    str
        The text.
    """
    _, u, scale, sig = AXES.get(col, ("", "", 1.0, 3))
    return fmt_num(v, sig, (u or None) if unit else None, scale, exact=True)


def fmt_range(col: str, values) -> str:
    """The range of a coordinate's values, "lo–hi unit" (one value: that value).

    Parameters
    ----------
    col : str
        The column (:func:`fmt_axis`).
    values : iterable of float
        The values (non-finite ones left out).

    Returns
    -------
    str
        The text ("—" if there is no finite value).
    """
    vals = [float(v) for v in values if finite(v)]
    if not vals:
        return DASH
    lo, hi = min(vals), max(vals)
    if lo == hi:
        return fmt_axis(col, lo)
    return f"{fmt_axis(col, lo, unit=False)}–{fmt_axis(col, hi)}"


def as_text(x) -> str:
    """A label from a table cell; '—' for missing.

    Parameters
    ----------
    x : object
        The cell (None, NaN, "", "nan", "none" and "null" are missing).

    Returns
    -------
    str
        The stripped text.
    """
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    s = str(x).strip()
    return s if s and s.lower() not in ("nan", "none", "null") else DASH


def regime_label(r) -> str:
    """The regime's label (REGIME_LABELS), or the cell as text.

    Parameters
    ----------
    r : str
        A regime.

    Returns
    -------
    str
        The label.
    """
    return REGIME_LABELS.get(r, as_text(r))


def ok_mask(df: pd.DataFrame) -> pd.Series:
    """The rows whose ``status`` is "ok".

    Parameters
    ----------
    df : pandas.DataFrame
        A table with a ``status`` column.

    Returns
    -------
    pandas.Series
        Boolean, per row.
    """
    return df["status"].astype(str).eq("ok")


def rel_diff(a, b):
    """|a − b| / max(|a|, |b|) (0 if both are 0; NaN if either is missing).

    Parameters
    ----------
    a, b : float
        The two numbers.

    Returns
    -------
    float
        The relative difference.
    """
    if not (finite(a) and finite(b)):
        return math.nan
    a, b = float(a), float(b)
    den = max(abs(a), abs(b))
    return 0.0 if den == 0.0 else abs(a - b) / den


def ordinal(k: int) -> str:
    """1st, 2nd, 3rd, 4th, …, 11th, 12th, 13th, 21st.

    Parameters
    ----------
    k : int
        The number.

    Returns
    -------
    str
        The ordinal.
    """
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def intervals(df: pd.DataFrame, x: str, label_fn, unit_col: str | None = None, max_runs: int = 12) -> str:
    """Runs of equal labels along a sorted column, as text.

    '300–750 rpm: no impact; 900 rpm: single-sided impact; …' over the sorted column x
    (formatted with the units of ``unit_col``, default x).

    Parameters
    ----------
    df : pandas.DataFrame
        The rows.
    x : str
        The column sorted by and shown as ranges.
    label_fn : callable
        Row (a namedtuple) → its label; consecutive rows with one label are one run.
    unit_col : str, optional
        The column whose units format the ranges (:func:`fmt_range`).
    max_runs : int
        Runs shown; the rest are counted.

    Returns
    -------
    str
        The runs joined by "; ".
    """
    d = df.sort_values(x)
    runs = []
    for v, lab in zip(d[x], (label_fn(r) for r in d.itertuples(index=False))):
        if runs and runs[-1][2] == lab:
            runs[-1][1] = v
        else:
            runs.append([v, v, lab])
    parts = [f"{fmt_range(unit_col or x, [a, b])}: {lab}" for a, b, lab in runs]
    if len(parts) > max_runs:
        parts = parts[:max_runs] + [f"… {len(parts) - max_runs} further changes (see the figure)"]
    return "; ".join(parts)
