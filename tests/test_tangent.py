"""The tangent dynamics of the kernel: a basis of p columns, the window recorded with it, and the
step exponential.  Checked against the full basis, one uninterrupted window and scipy's expm."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from test_wind_turbine import ROOT

from gearstudy.config.study import load_config, solver_options, study_train
from gearstudy.dynamics import kernel
from gearstudy.dynamics.lyapunov import qr_reorthonormalize
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.nondim import from_dimensionless


@pytest.fixture(scope="module")
def drivetrain():
    """The 5-MW at low load (0.2 MN·m, 8 rpm: the intermediate stage's six meshes rattle at ~60 Hz):
    13 meshes with phased waves, many slow steps (stage switches and impacts)."""
    cfg = load_config(ROOT / "config" / "wind_turbine.yaml")
    low = study_train(cfg).with_value("rotor.torque", -2.0e5).with_value("generator.torque", 2061.9)
    s = model.system_of(low.with_value("speed_rpm", 8.0))
    tab = kernel.build_tables(s, kernel.samples_per_T0_for(s, solver_options(cfg)["samples_per_period"]))
    x = model.static_equilibrium(s, tab)
    kernel.propagate(_Sections(tab, 20000), x, 0, tab.code_at(x, 0), 5)  # 0.3 s of transient
    return s, tab, x, 5 * 20000


class _Sections:
    """The tables advancing `steps` steps per call (as the solver's long window does)."""

    def __init__(self, tab, steps):
        self._tab, self.N = tab, steps

    def __getattr__(self, name):
        return getattr(self._tab, name)


def test_a_basis_of_p_columns_is_the_first_p_columns_of_the_full_basis(drivetrain):
    """Gram–Schmidt is sequential: column j never sees columns after it, so following p columns
    gives what the full basis gives in its first p (through impacts and stiffness switches)."""
    s, tab, x0, n0 = drivetrain
    view = _Sections(tab, 1000)
    runs = {}
    for p in (s.nx, 3):
        x, Y, log_r = x0.copy(), np.ascontiguousarray(np.eye(s.nx)[:, :p]), np.zeros(s.nx)
        code, n = tab.code_at(x, n0), n0
        for _ in range(4):
            flow = kernel.benettin(view, x, n, code, 1, Y, log_r, 40)
            assert flow.status == 0
            qr_reorthonormalize(Y, log_r)
            code, n = flow.region, n + 1000
        runs[p] = x, Y, log_r
    (xf, Yf, lf), (xp, Yp, lp) = runs[s.nx], runs[3]
    assert np.array_equal(xf, xp)
    np.testing.assert_allclose(Yp, Yf[:, :3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(lp[:3], lf[:3], rtol=1e-12)
    assert np.all(lp[3:] == 0.0) and np.all(lf[3:] != 0.0)


def test_a_window_recorded_in_sections_with_its_tangent_is_one_window_and_benettin(drivetrain):
    s, tab, x0, n0 = drivetrain
    code = tab.code_at(x0, n0)
    whole = kernel.record_window(_Sections(tab, 3000), x0.copy(), n0, code, 1)
    x, Y, log_r = x0.copy(), np.ascontiguousarray(np.eye(s.nx)[:, :2]), np.zeros(s.nx)
    parts, n, c = [], n0, code
    for _ in range(3):
        parts.append(kernel.record_window(_Sections(tab, 1000), x, n, c, 1, Y, log_r, 40))
        n, c = n + 1000, parts[-1].region
    joined = kernel.joined(parts)
    np.testing.assert_array_equal(joined.samples, whole.samples)
    for name in ("onsets_drive", "onsets_back", "dte_min_m", "dte_max_m", "visited"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(whole, name), err_msg=name)
    assert joined.onsets_drive.sum() + joined.onsets_back.sum() > 0  # the window has impacts
    xb, Yb, lb = x0.copy(), np.ascontiguousarray(np.eye(s.nx)[:, :2]), np.zeros(s.nx)
    kernel.benettin(_Sections(tab, 3000), xb, n0, code, 1, Yb, lb, 40)
    np.testing.assert_array_equal(xb, x)
    np.testing.assert_allclose(Yb, Y, atol=1e-12)
    np.testing.assert_allclose(lb, log_r, rtol=1e-12)


def test_non_periodic_pair_leading_exponent_alone_is_that_of_the_full_spectrum():
    pair = from_dimensionless(0.05, 0.1, 0.2, 1.3)  # chaotic
    full = simulate(pair)
    one = simulate(pair, lyapunov_exponents=1)
    assert full.motion == one.motion == "chaotic"
    assert len(one.lyapunov_spectrum_per_s) == 1 and len(full.lyapunov_spectrum_per_s) == 2
    assert one.lle_per_s == pytest.approx(full.lle_per_s, rel=1e-9)
    assert one.lle_error_per_s == pytest.approx(full.lle_error_per_s, rel=1e-6)


@pytest.mark.parametrize("norm", [1e-3, 0.4, 3.0, 60.0])
def test_the_step_exponential_is_scipys(norm):
    """Paterson–Stockmeyer evaluation of the degree-16 Taylor series, balanced, with squarings."""
    rng = np.random.default_rng(3)
    n = 12
    A = rng.standard_normal((n, n))
    A *= norm / np.abs(A).sum(axis=0).max()
    balance = np.ones(n)
    balance[n // 2:] = 7.0
    E = kernel._expm_balanced(A, balance)
    ref = scipy.linalg.expm(A)
    assert np.abs(E - ref).max() <= 2e-14 * np.abs(ref).max() * max(1.0, norm)
