"""Frequency spectra, phase portraits and stroboscopic (Poincaré) samples of the DTE.

Pure array/DataFrame functions: nothing here runs the solver.

Conventions: the dynamic transmission error ``dte_m`` (δ, metres) is
sampled uniformly with step ``dt_s``; spectra are returned as tidy tables with the columns
``freq_hz``, ``order`` (= freq_hz / mesh_hz) and ``amp_m``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from gearstudy.gearbox.train import mesh_group_label

__all__ = ["amplitude_spectrum", "harmonic_amplitudes", "harmonic_ratio", "contact_fraction", "frequency_groups",
           "cross_excitation"]


def _as_series(name: str, values, min_len: int = 2) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.size < min_len:
        raise ValueError(f"{name} must have at least {min_len} samples, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite values")
    return arr


def _positive(name: str, value) -> float:
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def _window(window, n: int) -> np.ndarray:
    """Periodic (DFT-even) window of length n."""
    if window is None:
        window = "rectangular"
    if isinstance(window, str):
        name = window.lower()
        if name in ("rectangular", "rect", "boxcar", "none"):
            return np.ones(n)
        if name in ("hann", "hanning"):
            # periodic Hann: exact coherent gain 1/2, a line on a DFT bin is read without scalloping
            return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)
        from scipy.signal import get_window  # other named windows, also periodic

        try:
            return np.asarray(get_window(name, n, fftbins=True), dtype=float)
        except ValueError as exc:
            raise ValueError(f"window: unknown window {window!r} ({exc})") from None
    w = np.asarray(window, dtype=float)
    if w.shape != (n,):
        raise ValueError(f"window: array window must have shape ({n},), got {w.shape}")
    if not np.all(np.isfinite(w)) or w.sum() <= 0.0:
        raise ValueError("window: array window must be finite with a positive sum")
    return w


def amplitude_spectrum(dte_m, dt_s: float, mesh_hz: float, window="hann") -> pd.DataFrame:
    """One-sided amplitude spectrum of a uniformly sampled DTE series.

    Parameters
    ----------
    dte_m : 1-D array
        δ(t) in metres, uniformly sampled.
    dt_s : float
        Sample step in seconds (> 0).
    mesh_hz : float
        Mesh frequency in Hz (> 0); only used for the ``order`` column.
    window : str or array, default ``"hann"``
        ``"hann"`` (periodic Hann), ``"rectangular"`` (also ``"boxcar"``/``None``), any other name
        understood by :func:`scipy.signal.get_window` (periodic form), or an array of length N.

    Returns
    -------
    pandas.DataFrame
        Columns ``freq_hz`` (k / (N dt), k = 0 … N//2), ``order`` (freq_hz / mesh_hz) and
        ``amp_m`` (metres, >= 0).

    Raises
    ------
    ValueError
        ``dte_m`` not one-dimensional, shorter than 2 samples or not finite; ``dt_s`` or
        ``mesh_hz`` not a finite number > 0; an unknown window name, or an array window of the
        wrong shape, not finite or with a sum ≤ 0.

    Notes
    -----
    * The mean is removed *before* windowing so that a large DC level (δ has a mean of tens of
      µm) does not leak into the first lines through the window's side lobes. The DC line
      (``freq_hz == 0``) is then set to ``abs(mean(dte_m))``: the spectrum keeps the mean as its
      own line, and the remaining lines describe the fluctuation only.
    * Amplitudes are corrected for the window's coherent gain, ``amp_k = 2 |X_k| / sum(w)`` for
      0 < k < N/2 (and ``|X_k| / sum(w)`` at the Nyquist line for even N). A sinusoid
      ``A sin(2π f t)`` sampled over an integer number of its periods (so f falls on a line)
      therefore reads ``A`` at its line, exactly for the rectangular and periodic-Hann windows.
      Off-bin tones are attenuated by the window's scalloping loss (≤ 36 % rectangular,
      ≤ 15 % Hann) and leak into neighbouring lines; the solver's output spans an integer number
      of mesh periods, so mesh harmonics fall on lines.
    """
    x = _as_series("dte_m", dte_m)
    dt = _positive("dt_s", dt_s)
    fm = _positive("mesh_hz", mesh_hz)
    n = x.size
    w = _window(window, n)
    mean = float(np.mean(x))
    spec = np.fft.rfft((x - mean) * w)
    amp = np.abs(spec) * (2.0 / w.sum())
    if n % 2 == 0:
        amp[-1] *= 0.5  # the Nyquist line has no negative-frequency twin
    amp[0] = abs(mean)
    freq = np.fft.rfftfreq(n, d=dt)
    return pd.DataFrame({"freq_hz": freq, "order": freq / fm, "amp_m": amp})


def harmonic_amplitudes(spectrum: pd.DataFrame, orders=(1, 2, 3, 4, 5, 6)) -> pd.DataFrame:
    """Amplitude at the spectral line nearest to each requested mesh order.

    Parameters
    ----------
    spectrum : pandas.DataFrame
        Columns ``freq_hz``, ``order``, ``amp_m`` (:func:`amplitude_spectrum`).
    orders : sequence of float
        The mesh orders read (1: the mesh frequency).

    Returns
    -------
    pandas.DataFrame
        DataFrame(order, freq_hz, amp_m) with one row per requested order (``order`` is the
        requested value, ``freq_hz`` the frequency of the line actually read (Hz), ``amp_m`` its
        amplitude (m)).

    Raises
    ------
    ValueError
        A column of ``spectrum`` is missing.
    """
    for col in ("freq_hz", "order", "amp_m"):
        if col not in spectrum.columns:
            raise ValueError(f"spectrum: missing column {col!r}")
    o = spectrum["order"].to_numpy(dtype=float)
    rows = []
    for req in orders:
        i = int(np.argmin(np.abs(o - float(req))))
        rows.append(
            {
                "order": float(req),
                "freq_hz": float(spectrum["freq_hz"].iloc[i]),
                "amp_m": float(spectrum["amp_m"].iloc[i]),
            }
        )
    return pd.DataFrame(rows, columns=["order", "freq_hz", "amp_m"])


def harmonic_ratio(dte_m, dt_s: float, mesh_hz: float, window="hann") -> float:
    """√(Σ A_k², k = 2..6) / A_1 of the δ spectrum: how far from a sinusoid the response is.

    A_k is the amplitude at the line nearest the k-th mesh harmonic (:func:`harmonic_amplitudes`
    of :func:`amplitude_spectrum`).

    Parameters
    ----------
    dte_m : array_like of float
        δ(t) in metres, uniformly sampled.
    dt_s : float
        Sample step (s, > 0).
    mesh_hz : float
        Mesh frequency (Hz, > 0).
    window : str or array
        As for :func:`amplitude_spectrum`.

    Returns
    -------
    float
        The ratio (–); NaN when A_1 = 0.

    Raises
    ------
    ValueError
        Bad input to :func:`amplitude_spectrum`.
    """
    amps = harmonic_amplitudes(amplitude_spectrum(dte_m, dt_s, mesh_hz, window=window),
                               orders=(1, 2, 3, 4, 5, 6))["amp_m"].to_numpy()
    return float(np.sqrt(np.sum(amps[1:] ** 2)) / amps[0]) if amps[0] > 0 else math.nan


def contact_fraction(dte_m, backlash_m: float) -> float:
    """Fraction of the (uniformly sampled) steady window with the teeth in contact, |δ| > b.

    The crossing instants are interpolated linearly between samples. The window spans whole
    periods (its end is its start), so the last sample closes the loop to the first.

    Parameters
    ----------
    dte_m : array_like of float
        δ over the steady window (m), uniformly sampled.
    backlash_m : float
        Backlash b (m), half-width of the dead zone.

    Returns
    -------
    float
        Fraction of time in contact, in [0, 1]; NaN for an empty series.
    """
    d = np.abs(np.asarray(dte_m, dtype=float)) - backlash_m
    if len(d) < 2:
        return float(np.mean(d > 0)) if len(d) else math.nan
    a, c = d, np.roll(d, -1)
    inside = np.where((a > 0) & (c > 0), 1.0, 0.0)
    mixed = (a > 0) != (c > 0)
    # the positive part of a linear segment through a and c
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(a > 0, a / (a - c), c / (c - a))
    inside = np.where(mixed, frac, inside)
    return float(np.mean(inside))


def frequency_groups(names, mesh_hz, rel_tol: float = 1e-9) -> list[tuple[float, list[str]]]:
    """The meshes grouped by mesh frequency.

    (frequency, meshes) for each distinct mesh frequency, in first-seen order (the planets of a
    stage, its sun and ring meshes share one).

    Parameters
    ----------
    names : iterable of str
        Mesh names.
    mesh_hz : iterable of float
        Their mesh frequencies (Hz).
    rel_tol : float
        Frequencies equal to this relative tolerance are one.

    Returns
    -------
    list of tuple
        ``(frequency_hz, [mesh names])`` per distinct frequency.
    """
    groups: list[tuple[float, list[str]]] = []
    for name, f in zip(names, mesh_hz):
        same = [g for g in groups if math.isclose(g[0], float(f), rel_tol=rel_tol)]
        if same:
            same[0][1].append(name)
        else:
            groups.append((float(f), [name]))
    return groups


def cross_excitation(spectrum: pd.DataFrame, meshes: pd.DataFrame, rel_tol: float = 1e-9) -> pd.DataFrame:
    """How strongly the other stages excite each mesh.

    For every mesh i and every other mesh frequency f: the amplitude of δ_i at f over δ_i's
    amplitude at its own mesh frequency, how strongly the other stages excite mesh i.  Meshes that
    share a mesh frequency (the planets of one stage, its sun and ring meshes) are one column
    (``at_mesh`` names them); a frequency equal to i's own is not a cross term.  Each amplitude is
    read at the spectral line nearest the frequency.

    Parameters
    ----------
    spectrum : pandas.DataFrame
        The δ spectra of all meshes, long: columns ``mesh``, ``freq_hz``, ``amp_m``.
    meshes : pandas.DataFrame
        Columns ``mesh`` and ``mesh_hz`` (Hz), one row per mesh.
    rel_tol : float
        Mesh frequencies equal to this relative tolerance are one.

    Returns
    -------
    pandas.DataFrame
        Columns ``mesh``, ``at_mesh`` (the meshes of frequency f), ``at_hz`` (f, Hz), ``amp_m``
        (δ_i at f, m), ``own_amp_m`` (δ_i at its own mesh frequency, m) and ``ratio``
        (amp_m / own_amp_m; NaN if own_amp_m is 0).
    """
    hz = meshes["mesh_hz"].to_numpy(dtype=float)
    groups = frequency_groups(meshes["mesh"], hz, rel_tol)
    rows = []
    for name, own_hz in zip(meshes["mesh"], hz):
        sp = spectrum[spectrum["mesh"] == name]
        f = sp["freq_hz"].to_numpy()
        amp = sp["amp_m"].to_numpy()

        def at(freq):
            return float(amp[int(np.argmin(np.abs(f - freq)))]) if len(f) else np.nan
        own = at(own_hz)
        for g_hz, names in groups:
            if abs(g_hz - own_hz) > rel_tol * max(abs(g_hz), abs(own_hz)):
                rows.append({"mesh": name, "at_mesh": mesh_group_label(names, meshes["mesh"]), "at_hz": g_hz,
                             "amp_m": at(g_hz), "own_amp_m": own,
                             "ratio": at(g_hz) / own if own > 0 else np.nan})
    return pd.DataFrame(rows, columns=["mesh", "at_mesh", "at_hz", "amp_m", "own_amp_m", "ratio"])
