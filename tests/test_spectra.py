import numpy as np
import pandas as pd
import pytest

from gearstudy.analysis.spectra import amplitude_spectrum, harmonic_amplitudes

MESH_HZ = 625.0
SPP = 64  # samples per mesh period
DT = 1.0 / (MESH_HZ * SPP)


def _t(periods=40):
    return np.arange(periods * SPP) * DT


def _line(spec, order):
    i = int(np.argmin(np.abs(spec["order"].to_numpy() - order)))
    return spec.iloc[i]


def test_columns_frequencies_and_orders():
    t = _t(40)
    spec = amplitude_spectrum(np.sin(2 * np.pi * MESH_HZ * t), DT, MESH_HZ)
    assert list(spec.columns) == ["freq_hz", "order", "amp_m"]
    n = t.size
    assert len(spec) == n // 2 + 1
    np.testing.assert_allclose(spec["freq_hz"].diff().iloc[1:], 1.0 / (n * DT))
    np.testing.assert_allclose(spec["order"], spec["freq_hz"] / MESH_HZ)
    assert spec["freq_hz"].iloc[0] == 0.0
    assert spec["freq_hz"].iloc[-1] == pytest.approx(0.5 / DT)
    # the peak is at the mesh frequency, order 1
    peak = spec.iloc[int(spec["amp_m"].iloc[1:].idxmax())]
    assert peak["freq_hz"] == pytest.approx(MESH_HZ)
    assert peak["order"] == pytest.approx(1.0)
    assert (spec["amp_m"] >= 0).all()


@pytest.mark.parametrize("window,rtol", [("rectangular", 1e-6), ("hann", 1e-3)])
@pytest.mark.parametrize("order", [1.0, 2.0, 0.5, 3.0])
def test_sinusoid_amplitude_recovered(window, rtol, order):
    a = 3e-5
    t = _t(40)
    x = 4e-5 + a * np.sin(2 * np.pi * order * MESH_HZ * t + 0.7)
    spec = amplitude_spectrum(x, DT, MESH_HZ, window=window)
    line = _line(spec, order)
    assert line["order"] == pytest.approx(order)
    assert line["freq_hz"] == pytest.approx(order * MESH_HZ)
    assert line["amp_m"] == pytest.approx(a, rel=rtol)
    # DC line carries the mean, no leakage of the mean into low lines
    assert spec["amp_m"].iloc[0] == pytest.approx(4e-5, rel=1e-9)
    assert spec["amp_m"].iloc[1] < 1e-6 * a


def test_rectangular_is_clean_off_line():
    a = 3e-5
    t = _t(40)
    spec = amplitude_spectrum(a * np.cos(2 * np.pi * MESH_HZ * t), DT, MESH_HZ, window="rectangular")
    other = spec[np.abs(spec["order"] - 1.0) > 1e-9]
    assert other["amp_m"].max() < 1e-9 * a


def test_two_tone_signal():
    t = _t(50)
    a1, a2 = 3e-5, 5e-6
    x = 4e-5 + a1 * np.sin(2 * np.pi * MESH_HZ * t) + a2 * np.cos(2 * np.pi * 2 * MESH_HZ * t + 0.3)
    for window, rtol in (("rectangular", 1e-6), ("hann", 1e-3)):
        spec = amplitude_spectrum(x, DT, MESH_HZ, window=window)
        h = harmonic_amplitudes(spec, orders=(1, 2, 3))
        assert list(h["order"]) == [1.0, 2.0, 3.0]
        np.testing.assert_allclose(h["freq_hz"], [MESH_HZ, 2 * MESH_HZ, 3 * MESH_HZ])
        assert h["amp_m"].iloc[0] == pytest.approx(a1, rel=rtol)
        assert h["amp_m"].iloc[1] == pytest.approx(a2, rel=rtol)
        assert h["amp_m"].iloc[2] < 1e-6 * a1
        # the two tones are the only local maxima of the non-DC spectrum (Hann spreads each
        # tone over its two neighbouring lines at half amplitude, so "two largest" would not do)
        a = spec["amp_m"].to_numpy()[1:]
        peaks = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] > a[2:]) & (a[1:-1] > 1e-3 * a1)) + 2
        np.testing.assert_allclose(spec["order"].to_numpy()[peaks], [1.0, 2.0])


def test_odd_length_and_nyquist():
    # odd N: no Nyquist line; even N: Nyquist tone reads its amplitude
    n = 2 * SPP * 10
    t = np.arange(n) * DT
    x = 2e-6 * np.cos(np.pi * np.arange(n))  # alternating +-A: Nyquist tone
    spec = amplitude_spectrum(x, DT, MESH_HZ, window="rectangular")
    assert spec["amp_m"].iloc[-1] == pytest.approx(2e-6, rel=1e-9)
    spec_odd = amplitude_spectrum(np.sin(2 * np.pi * MESH_HZ * t[:-1]), DT, MESH_HZ)
    assert len(spec_odd) == (n - 1) // 2 + 1


def test_array_window_and_named_scipy_window():
    t = _t(32)
    x = 1e-5 * np.sin(2 * np.pi * MESH_HZ * t)
    ref = amplitude_spectrum(x, DT, MESH_HZ, window="rectangular")
    arr = amplitude_spectrum(x, DT, MESH_HZ, window=np.ones(t.size))
    pd.testing.assert_frame_equal(ref, arr)
    bh = amplitude_spectrum(x, DT, MESH_HZ, window="blackmanharris")
    assert _line(bh, 1.0)["amp_m"] == pytest.approx(1e-5, rel=1e-6)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(dte_m=np.ones((4, 2)), dt_s=1e-5, mesh_hz=625.0), "dte_m"),
        (dict(dte_m=[1.0], dt_s=1e-5, mesh_hz=625.0), "dte_m"),
        (dict(dte_m=[1.0, np.nan, 2.0], dt_s=1e-5, mesh_hz=625.0), "dte_m"),
        (dict(dte_m=np.ones(8), dt_s=0.0, mesh_hz=625.0), "dt_s"),
        (dict(dte_m=np.ones(8), dt_s=1e-5, mesh_hz=-1.0), "mesh_hz"),
        (dict(dte_m=np.ones(8), dt_s=1e-5, mesh_hz=625.0, window="nosuch"), "window"),
        (dict(dte_m=np.ones(8), dt_s=1e-5, mesh_hz=625.0, window=np.ones(3)), "window"),
    ],
)
def test_amplitude_spectrum_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        amplitude_spectrum(**kwargs)


