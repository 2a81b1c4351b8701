"""Manufacturing tolerances (gearstudy.loads.tolerances), checked against values the module does not compute:
closed-form probabilities, moments and Sobol' indices, derived here with the standard library."""
import json
import math
import warnings
from statistics import NormalDist

import numpy as np
import pytest

from gearstudy.loads import tolerances as T

PHI = NormalDist().cdf          # standard normal CDF (stdlib: independent of scipy)
Z95 = NormalDist().inv_cdf(0.95)  # one-sided 95 % point, 1.645
MICRO = 1e-6

# the brief's example table (SI units: m, m, N·s/m)
EXAMPLE = {"backlash_m": {"dist": "normal", "mean": 4e-5, "std": 5e-6},
           "er": {"dist": "truncnormal", "mean": 3e-5, "std": 5e-6, "low": 0.0, "high": 6e-5},
           "cm": {"dist": "uniform", "low": 600, "high": 1000}}
PHYSICAL = {"backlash_m": (0.0, None), "er": (0.0, None), "cm": (0.0, None)}


def std_normal_pdf(z):
    return math.exp(-0.5 * z * z) / math.sqrt(2 * math.pi)


# ----------------------------------------------------------------------------------------------
# distributions
# ----------------------------------------------------------------------------------------------

def test_the_example_table_parses_sorted_by_name_and_round_trips():
    spec = T.parse_spec(EXAMPLE, PHYSICAL)
    assert list(spec) == ["backlash_m", "cm", "er"]
    assert spec["er"]["low"] == 0.0 and spec["er"].dist == "truncnormal"
    assert T.parse_spec(T.spec_config(spec), PHYSICAL) == spec


def test_normal_and_uniform_sample_moments_and_bounds():
    x = T.samples(T.parse_spec(EXAMPLE, PHYSICAL), 2 ** 14, seed=5)
    b, cm = x["backlash_m"], x["cm"]
    assert abs(b.mean() - 4e-5) < 0.01 * 5e-6 and abs(b.std() - 5e-6) < 0.01 * 5e-6
    # uniform(a, b): mean (a + b)/2, std (b − a)/√12, all inside [a, b]
    assert 600 <= cm.min() and cm.max() <= 1000
    assert abs(cm.mean() - 800) < 1e-3 * 400 and abs(cm.std() - 400 / math.sqrt(12)) < 1e-3 * 400


def test_truncnormal_is_the_parent_normal_cut_to_low_high():
    """mean/std are the parent normal's (scipy loc/scale), not the truncated distribution's: with
    α = (low − μ)/σ, β = (high − μ)/σ, Z = Φ(β) − Φ(α), the truncated mean is μ + σ(φ(α) − φ(β))/Z and
    its variance σ²[1 + (αφ(α) − βφ(β))/Z − ((φ(α) − φ(β))/Z)²] (Johnson, Kotz & Balakrishnan)."""
    mu, sigma, low, high = 30e-6, 10e-6, 25e-6, 60e-6  # cut hard on one side: the moments move a lot
    spec = {"er": {"dist": "truncnormal", "mean": mu, "std": sigma, "low": low, "high": high}}
    x = T.samples(spec, 2 ** 14, seed=2)["er"]
    alpha, beta = (low - mu) / sigma, (high - mu) / sigma
    Z = PHI(beta) - PHI(alpha)
    shift = (std_normal_pdf(alpha) - std_normal_pdf(beta)) / Z
    mean = mu + sigma * shift
    std = sigma * math.sqrt(1 + (alpha * std_normal_pdf(alpha) - beta * std_normal_pdf(beta)) / Z - shift ** 2)
    assert low <= x.min() and x.max() <= high
    assert x.min() - low < 1e-3 * sigma and high - x.max() < 1e-1 * sigma  # reaches the low bound
    assert abs(x.mean() - mean) < 2e-3 * std and abs(x.std() - std) < 2e-3 * std
    assert mean - mu > 0.5 * sigma  # the trap: the parent mean is not the sample mean
    tol = T.parse_spec(spec)["er"]
    assert tol.mean == pytest.approx(mean, rel=1e-9) and tol.std == pytest.approx(std, rel=1e-9)
    # the brief's e_r: cut at ±6σ, indistinguishable from the parent normal
    er = T.samples(EXAMPLE, 2 ** 12, seed=1)["er"]
    assert 0.0 <= er.min() and er.max() <= 6e-5 and abs(er.mean() - 3e-5) < 0.01 * 5e-6


def test_samples_never_leave_the_physical_bounds():
    # 4.75σ from the bound: allowed (≤ 1e-6 of the mass beyond), and the rare tail value is clipped
    spec = T.parse_spec({"backlash_m": {"dist": "normal", "mean": 4.8e-6, "std": 1e-6}}, {"backlash_m": (0.0, None)})
    assert T.samples(spec, 2 ** 16, seed=0)["backlash_m"].min() >= 0.0


# ----------------------------------------------------------------------------------------------
# bad specs: one line naming the key and the allowed values
# ----------------------------------------------------------------------------------------------

def _with(key, value=None, **entry):
    """EXAMPLE with one entry replaced (by the fields given, or by a non-mapping value)."""
    return {**EXAMPLE, key: entry if value is None else value}


@pytest.mark.parametrize("config, bounds, message", [
    (_with("backlash_m", dist="normal", mean=4e-5, std=-1), None,
     "tolerances.backlash_m.std = -1 is out of range: allowed > 0"),
    (_with("backlash_m", dist="normal", mean=4e-5, std=0.0), None,
     "tolerances.backlash_m.std = 0 is out of range: allowed > 0"),
    (_with("backlash_m", dist="gauss", mean=4e-5, std=5e-6), None,
     "tolerances.backlash_m.dist = 'gauss' is not supported: allowed normal, truncnormal, uniform"),
    (_with("backlash_m", mean=4e-5, std=5e-6), None, "tolerances.backlash_m.dist is missing: allowed normal"),
    (_with("backlash_m", dist="normal", mean=4e-5), None,
     "tolerances.backlash_m.std is missing: a normal needs mean, std"),
    (_with("backlash_m", dist="normal", mean=4e-5, sd=5e-6), None,
     "tolerances.backlash_m.sd is not a field of a normal: allowed mean, std"),
    (_with("er", dist="truncnormal", mean=math.nan, std=5e-6, low=0.0, high=6e-5), None,
     "tolerances.er.mean = nan is out of range: allowed a finite number"),
    (_with("er", dist="truncnormal", mean=3e-5, std=5e-6, low=0.0, high=math.inf), None,
     "tolerances.er.high = inf is out of range: allowed a finite number"),
    (_with("er", dist="truncnormal", mean="3e-5", std=5e-6, low=0.0, high=6e-5), None,
     "tolerances.er.mean = '3e-5' is out of range: allowed a finite number"),
    (_with("er", dist="truncnormal", mean=3e-5, std=5e-6, low=0.0), None,
     "tolerances.er.high is missing: a truncnormal needs mean, std, low, high"),
    (_with("cm", dist="uniform", low=1000, high=600), None,
     "tolerances.cm.low = 1000 is out of range: allowed < high (= 600)"),
    (_with("cm", dist="uniform", low=600, high=600), None,
     "tolerances.cm.low = 600 is out of range: allowed < high (= 600)"),
    (_with("backlash_m", dist="uniform", low=-1e-6, high=5e-5), PHYSICAL,
     "tolerances.backlash_m.low = -1e-06 is out of range: allowed >= 0 (the physical lower bound)"),
    (_with("er", dist="truncnormal", mean=3e-5, std=5e-6, low=-1e-5, high=6e-5), PHYSICAL,
     "tolerances.er.low = -1e-05 is out of range: allowed >= 0"),
    # a normal whose mass is mostly below the physical bound (backlash < 0: no such gearbox)
    (_with("backlash_m", dist="normal", mean=-1e-6, std=5e-6), PHYSICAL,
     "tolerances.backlash_m = normal(mean=-1e-06, std=5e-06) puts most of its mass below the physical lower "
     "bound 0"),
    # ... or only 2.3 % of it: still no such gearbox, and the message says what to write instead
    (_with("backlash_m", dist="normal", mean=1e-5, std=5e-6), PHYSICAL,
     "puts 0.0228 of its mass below the physical lower bound 0: allowed at most 1e-06, i.e. "
     "mean - 4.75 std >= 0 (or use dist: truncnormal with low: 0)"),
    # truncnormal bounds far in the parent's tail: mean/std were taken for the truncated ones
    (_with("er", dist="truncnormal", mean=3e-5, std=1e-7, low=0.0, high=1e-5), None,
     "tolerances.er = truncnormal(mean=3e-05, std=1e-07, low=0, high=1e-05): [low, high] holds only"),
    (_with("backlash_m", dist="normal", mean=4e-5, std=True), None,
     "tolerances.backlash_m.std = True is out of range: allowed a finite number"),
    (_with("backlash_m", 4e-5), None, "tolerances.backlash_m = 4e-05: allowed a mapping with dist"),
    ({}, None, "tolerances = {}: allowed a non-empty mapping"),
    ({"stage2.backlash_m": {"dist": "normal", "mean": 4e-5, "std": -1}}, None,
     "tolerances.stage2.backlash_m.std = -1 is out of range: allowed > 0"),
])
def test_bad_specs_raise_one_line_naming_the_key(config, bounds, message):
    with pytest.raises(ValueError) as info:
        T.parse_spec(config, bounds)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_bad_specs_reach_samples_and_designs_too():
    with pytest.raises(ValueError, match=r"tolerances\.cm\.low = 1000"):
        T.samples(_with("cm", dist="uniform", low=1000, high=600), 8, seed=0)
    with pytest.raises(ValueError, match="rows"):
        T.samples(EXAMPLE, 8, seed=0, rows=(4, 9))
    with pytest.raises(ValueError, match="n = 0 is out of range"):
        T.samples(EXAMPLE, 0, seed=0)


# ----------------------------------------------------------------------------------------------
# determinism, chunks, powers of two
# ----------------------------------------------------------------------------------------------

def test_same_seed_bit_identical_other_seed_different():
    a, b, c = (T.samples(EXAMPLE, 256, seed=s) for s in (7, 7, 8))
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not any(np.array_equal(a[k], c[k]) for k in a)


def test_chunks_of_a_design_are_the_design():
    n = 512
    whole = T.samples(EXAMPLE, n, seed=3)
    halves = [T.samples(EXAMPLE, n, seed=3, rows=r) for r in ((0, n // 2), (n // 2, n))]
    uneven = [T.samples(EXAMPLE, n, seed=3, rows=r) for r in ((0, 100), (100, 101), (101, n))]
    for parts in (halves, uneven):
        assert all(np.array_equal(np.concatenate([p[k] for p in parts]), whole[k]) for k in whole)


def test_chunks_of_a_sobol_design_are_the_design():
    pytest.importorskip("SALib")
    X, design = T.sobol_design(EXAMPLE, 64, seed=3)
    rows = design.n_rows
    parts = [T.sobol_design(EXAMPLE, 64, seed=3, rows=r)[0] for r in ((0, rows // 2), (rows // 2, rows))]
    assert all(np.array_equal(np.concatenate([p[k] for p in parts]), X[k]) for k in X)
    again, _ = T.sobol_design(EXAMPLE, 64, seed=3)
    assert all(np.array_equal(again[k], X[k]) for k in X)


def test_reordered_config_keys_give_the_same_design():
    reordered = {k: EXAMPLE[k] for k in reversed(list(EXAMPLE))}
    a, b = T.samples(EXAMPLE, 64, seed=1), T.samples(reordered, 64, seed=1)
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_a_count_that_is_not_a_power_of_two_is_rounded_up_with_a_warning():
    assert T.sobol_size(1000) == 1024 and T.sobol_size(1024) == 1024 and T.sobol_size(1) == 1
    with pytest.warns(UserWarning, match="n = 1000 is not a power of two: rounded up to 1024"):
        x = T.samples(EXAMPLE, 1000, seed=0)
    assert len(x["cm"]) == 1024
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        T.samples(EXAMPLE, 1024, seed=0)


# ----------------------------------------------------------------------------------------------
# the Monte Carlo driver
# ----------------------------------------------------------------------------------------------

def test_evaluate_calls_the_model_per_sample_and_reports_progress():
    x = T.samples(EXAMPLE, 64, seed=0)
    seen, calls = [], []

    def model(p):
        seen.append(p)
        return {"regime": "double-sided" if p["backlash_m"] < 4e-5 else "single-sided",
                "ratio": p["er"] / p["backlash_m"]}
    out = T.evaluate(model, x, progress=lambda done, total: calls.append((done, total)))
    assert len(seen) == 64 and set(seen[0]) == {"backlash_m", "cm", "er"}
    assert all(isinstance(v, float) for v in seen[0].values())
    assert out["regime"].dtype.kind == "U" and out["ratio"].dtype == float
    np.testing.assert_array_equal(out["ratio"], x["er"] / x["backlash_m"])
    assert calls[-1] == (64, 64) and 2 <= len(calls) <= 64
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    lines = []
    T.evaluate(lambda p: {"y": 1.0}, x, progress=T.progress_printer(lines.append), every=16)
    assert len(lines) == 4 and lines[-1].startswith("samples 64 / 64, ") and lines[-1].endswith(" /s")


def test_a_failing_model_names_the_sample():
    x = T.samples(EXAMPLE, 8, seed=0)
    calls = []

    def model(p):
        calls.append(p)
        if len(calls) == 4:
            raise RuntimeError("solver failed")
        return {"y": 0.0}
    with pytest.raises(RuntimeError, match="solver failed") as info:
        T.evaluate(model, x)
    assert any("sample 3 of 8" in note for note in info.value.__notes__)
    outputs = iter([{"y": 0.0}, {"z": 0.0}])
    with pytest.raises(ValueError, match="model outputs at sample 1 are"):
        T.evaluate(lambda p: next(outputs), x)


# ----------------------------------------------------------------------------------------------
# regime probabilities
# ----------------------------------------------------------------------------------------------

def _threshold_model(b_c):
    return lambda p: {"regime": "double-sided" if p["backlash_m"] < b_c else "single-sided"}


@pytest.mark.parametrize("method", T.INTERVALS)
def test_regime_probability_of_a_closed_form_threshold(method):
    """model(b) = double-sided iff b < b_c: P = Φ((b_c − μ)/σ) for b ~ normal(μ, σ) and
    (b_c − low)/(high − low) for b ~ uniform(low, high)."""
    mu, sigma, b_c = 40 * MICRO, 5 * MICRO, 33 * MICRO
    cases = [({"backlash_m": {"dist": "normal", "mean": mu, "std": sigma}}, PHI((b_c - mu) / sigma)),
             ({"backlash_m": {"dist": "uniform", "low": 30 * MICRO, "high": 50 * MICRO}}, (b_c - 30e-6) / 20e-6)]
    for spec, exact in cases:
        out = T.evaluate(_threshold_model(b_c), T.samples(spec, 2 ** 12, seed=4))
        table = T.regime_probabilities(out["regime"], categories=("no-impact", "single-sided", "double-sided"),
                                       method=method)
        rows = {r["regime"]: r for r in table}
        ds = rows["double-sided"]
        assert ds["low"] <= exact <= ds["high"] and ds["method"] == method and ds["n"] == 2 ** 12
        assert abs(ds["p"] - exact) < 2 / 2 ** 12  # one-dimensional QMC: error ~ 1/n, not 1/√n
        assert rows["no-impact"]["count"] == 0 and rows["no-impact"]["low"] == 0 < rows["no-impact"]["high"]
        assert sum(r["p"] for r in rows.values()) == pytest.approx(1.0)


def test_binomial_intervals_are_conservative_for_sobol_points():
    """A 2-D smooth boundary (double-sided iff b < e_r) with b ~ uniform(10, 60) µm and
    e_r ~ normal(30, 5) µm: P = (1/50 µm) ∫ P(e_r > b) db (≈ 0.4). Over 32 seeds every Wilson
    interval covers it and the actual error is well below the binomial standard error that the
    interval assumes: for Sobol' points the interval is conservative."""
    spec = {"backlash_m": {"dist": "uniform", "low": 10 * MICRO, "high": 60 * MICRO},
            "er": {"dist": "normal", "mean": 30 * MICRO, "std": 5 * MICRO}}
    # P = (1/50) ∫_10^60 (1 − Φ((b − 30)/5)) db in µm, by the midpoint rule on 20 000 cells
    cells = 20_000
    exact = sum(1 - PHI((10 + 50 * (i + 0.5) / cells - 30) / 5) for i in range(cells)) / cells
    errors, covered = [], 0
    for seed in range(32):
        x = T.samples(spec, 1024, seed=seed)
        row = T.regime_probabilities(np.where(x["backlash_m"] < x["er"], "double-sided", "single-sided"),
                                     categories=("double-sided", "single-sided"))[0]
        covered += row["low"] <= exact <= row["high"]
        errors.append(row["p"] - exact)
    binomial_se = math.sqrt(exact * (1 - exact) / 1024)
    assert covered == 32
    assert math.sqrt(np.mean(np.square(errors))) < 0.5 * binomial_se


def test_interval_formulas_against_their_definitions():
    n, conf = 50, 0.95
    z, alpha = NormalDist().inv_cdf(0.975), 0.05

    def binom_cdf(k, p):
        return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(k + 1))
    for k in (0, 1, 7, 25, 50):
        low, high = T.clopper_pearson_interval(k, n, conf)
        # Clopper–Pearson: P(X ≥ k | low) = α/2 and P(X ≤ k | high) = α/2
        if k > 0:
            assert 1 - binom_cdf(k - 1, low) == pytest.approx(alpha / 2, rel=1e-6)
        if k < n:
            assert binom_cdf(k, high) == pytest.approx(alpha / 2, rel=1e-6)
        # Wilson: the p where the score statistic |p̂ − p| / √(p(1 − p)/n) equals z
        wl, wh = T.wilson_interval(k, n, conf)
        for p in (wl, wh):
            if 0 < p < 1:
                assert abs(k / n - p) == pytest.approx(z * math.sqrt(p * (1 - p) / n), rel=1e-9)
        if 0 < k < n:
            assert low <= wl and wh <= high  # Clopper–Pearson is the wider (at k = 0 Wilson's top is a hair higher)
    assert T.wilson_interval(0, n)[1] == pytest.approx(z * z / (n + z * z))
    assert T.clopper_pearson_interval(0, n)[1] == pytest.approx(1 - (alpha / 2) ** (1 / n))


def test_regime_probabilities_reject_an_unexpected_label():
    with pytest.raises(ValueError, match="label 'failed' is not a regime: allowed no-impact, double-sided"):
        T.regime_probabilities(["no-impact", "failed"], categories=("no-impact", "double-sided"))
    with pytest.raises(ValueError, match="method = 'wald' is not supported: allowed wilson, clopper-pearson"):
        T.regime_probabilities(["no-impact"], method="wald")
    rows = T.regime_probabilities(["b", "a", "b", "b"])
    assert [(r["regime"], r["count"]) for r in rows] == [("a", 1), ("b", 3)]


# ----------------------------------------------------------------------------------------------
# b*: the backlash below which double-sided impacts are 95 % certain
# ----------------------------------------------------------------------------------------------

SYNTHETIC = {"backlash_m": {"dist": "uniform", "low": 10 * MICRO, "high": 60 * MICRO},
             "er": {"dist": "normal", "mean": 30 * MICRO, "std": 5 * MICRO}}


def _synthetic(n=2 ** 12, seed=1):
    """Double-sided iff b < e_r: each gearbox's critical backlash is its own e_r ~ normal(30, 5) µm,
    so P(double-sided | b) = 1 − Φ((b − 30 µm)/5 µm) and b* = 30 µm − z_0.95·5 µm = 21.78 µm."""
    x = T.samples(SYNTHETIC, n, seed=seed)
    out = T.evaluate(lambda p: {"regime": "double-sided" if p["backlash_m"] < p["er"] else "single-sided"}, x)
    return x["backlash_m"], out["regime"]


def test_backlash_threshold_of_a_synthetic_model_with_a_known_answer():
    b, regime = _synthetic()
    exact = (30 - Z95 * 5) * MICRO
    r = T.backlash_threshold(b, regime, n_boot=300, seed=2)  # labels compared with "double-sided"
    assert r["status"] == "ok" and r["link"] == "probit" and r["n_event"] == int(np.sum(regime == "double-sided"))
    assert r["low"] <= exact <= r["high"] and r["high"] - r["low"] < 2 * MICRO
    assert r["b_median"] == pytest.approx(30 * MICRO, rel=0.01) and r["spread"] == pytest.approx(5 * MICRO, rel=0.05)
    assert r["fraction_below"] >= 0.95 and r["n_boot_undefined"] == 0
    assert r == T.backlash_threshold(b, regime == "double-sided", n_boot=300, seed=2)  # seeded: repeatable
    logit = T.backlash_threshold(b, regime, link="logit", n_boot=100)
    assert logit["b_star"] == pytest.approx(exact, rel=0.03)  # a logistic curve is close to Φ here


def test_backlash_threshold_of_a_sharp_threshold_and_of_degenerate_data():
    b = T.samples(SYNTHETIC, 1024, seed=0)["backlash_m"]
    r = T.backlash_threshold(b, b < 25 * MICRO)
    assert r["status"] == "separated" and r["low"] <= 25 * MICRO <= r["high"] and r["low"] <= r["b_star"] <= r["high"]
    assert r["high"] - r["low"] < 0.2 * MICRO
    assert T.backlash_threshold(b, b < 1.0)["status"] == "all-event"
    assert T.backlash_threshold(b, b > 1.0)["b_star"] == -math.inf
    assert math.isnan(T.backlash_threshold(b, b > 25 * MICRO)["b_star"])  # P rises with b: no such b*
    with pytest.raises(ValueError, match="link = 'cloglog' is not supported: allowed probit, logit"):
        T.backlash_threshold(b, b < 25 * MICRO, link="cloglog")


# ----------------------------------------------------------------------------------------------
# Sobol' indices (SALib)
# ----------------------------------------------------------------------------------------------

def ishigami_indices(a, b):
    """Closed forms of f = sin x1 + a sin² x2 + b x3⁴ sin x1, x_i ~ uniform(−π, π) independent.

    Moments: E sin x = 0, E sin² x = 1/2, E sin⁴ x = 3/8, E x⁴ = π⁴/5, E x⁸ = π⁸/9.
    V2 = Var(a sin² x2) = a²(3/8 − 1/4) = a²/8.
    The x1, x3 part g = sin x1 (1 + b x3⁴): Var g = E sin² x1 · E(1 + b x3⁴)² = ½(1 + 2bπ⁴/5 + b²π⁸/9);
    V1 = Var E[g | x1] = ½(1 + bπ⁴/5)²; V3 = Var E[g | x3] = 0 (E sin x1 = 0); V13 = Var g − V1 =
    ½b²π⁸(1/9 − 1/25) = 8b²π⁸/225. V = V1 + V2 + V13. S_i = V_i/V, ST1 = (V1 + V13)/V, ST2 = S2,
    ST3 = V13/V.
    """
    pi4, pi8 = math.pi ** 4, math.pi ** 8
    V1, V2, V13 = 0.5 * (1 + b * pi4 / 5) ** 2, a * a / 8, 8 * b * b * pi8 / 225
    V = V1 + V2 + V13
    assert V == pytest.approx(a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5)  # the usual total
    return (V1 / V, V2 / V, 0.0), ((V1 + V13) / V, V2 / V, V13 / V)


def test_ishigami_indices_recovered_through_the_design():
    pytest.importorskip("SALib")
    a, b = 7.0, 0.1
    S1, ST = ishigami_indices(a, b)
    # the literature's rounded values (Saltelli et al. 2008, a = 7, b = 0.1): the derivation checks out
    assert [round(s, 4) for s in S1 + ST] == [0.3139, 0.4424, 0.0, 0.5576, 0.4424, 0.2437]
    spec = {f"x{i}": {"dist": "uniform", "low": -math.pi, "high": math.pi} for i in (1, 2, 3)}
    X, design = T.sobol_design(spec, 2 ** 12, seed=3)
    assert len(X["x1"]) == design.n_rows == 2 ** 12 * (3 + 2)
    y = T.evaluate(lambda p: {"y": math.sin(p["x1"]) + a * math.sin(p["x2"]) ** 2
                              + b * p["x3"] ** 4 * math.sin(p["x1"])}, X)["y"]
    rows = T.sobol_indices(design, y)
    assert [r["parameter"] for r in rows] == ["x1", "x2", "x3"]
    for r, s1, st in zip(rows, S1, ST):
        assert abs(r["S1"] - s1) <= r["S1_conf"] and abs(r["ST"] - st) <= r["ST_conf"]
        assert r["S1_conf"] < 0.05 and r["ST_conf"] < 0.05  # N = 2^12 pins them to a few hundredths


def test_sobol_indices_of_non_uniform_tolerances_use_their_distributions():
    """y = x1 + x2 + x3 with independent inputs: S1_i = ST_i = Var x_i / Σ Var x_j. Normal std 2
    (var 4), uniform(0, 6) (var 36/12 = 3), truncnormal std 1 cut at ±8σ (var 1): 1/2, 3/8, 1/8.
    A design that mapped every input uniformly onto some box would give other shares."""
    pytest.importorskip("SALib")
    spec = {"x1": {"dist": "normal", "mean": 1.0, "std": 2.0},
            "x2": {"dist": "uniform", "low": 0.0, "high": 6.0},
            "x3": {"dist": "truncnormal", "mean": 0.0, "std": 1.0, "low": -8.0, "high": 8.0}}
    X, design = T.sobol_design(spec, 2 ** 11, seed=9)
    rows = T.sobol_indices(design, X["x1"] + X["x2"] + X["x3"], n_resamples=300)
    for r, share in zip(rows, (4 / 8, 3 / 8, 1 / 8)):
        assert abs(r["S1"] - share) <= max(r["S1_conf"], 0.01) and abs(r["ST"] - share) <= max(r["ST_conf"], 0.01)


def test_sobol_design_handle_round_trips_and_checks_the_outputs():
    pytest.importorskip("SALib")
    X, design = T.sobol_design(EXAMPLE, 16, seed=4, rows=(0, 10))
    assert len(X["cm"]) == 10 and design.n_rows == 16 * 5
    again = T.SobolDesign.from_dict(json.loads(json.dumps(design.to_dict())))
    assert again == design
    y = np.arange(design.n_rows, dtype=float)
    assert T.sobol_indices(again, y, n_resamples=50) == T.sobol_indices(design, y, n_resamples=50)
    with pytest.raises(ValueError, match=r"outputs: 79 values: allowed 80 = N·\(d \+ 2\) = 16·\(3 \+ 2\)"):
        T.sobol_indices(design, y[:-1])
    y[3] = math.nan
    with pytest.raises(ValueError, match="outputs: 1 non-finite values"):
        T.sobol_indices(design, y)
    with pytest.warns(UserWarning, match="constant"):
        assert math.isnan(T.sobol_indices(design, np.ones(design.n_rows))[0]["S1"])
    _, bounded = T.sobol_design(T.parse_spec(EXAMPLE, PHYSICAL), 16, seed=4)
    assert T.SobolDesign.from_dict(json.loads(json.dumps(bounded.to_dict()))).spec() == T.parse_spec(EXAMPLE, PHYSICAL)
