"""The claims of the paper (:data:`gearstudy.config.study.PAPER`, cited by its title), each tested
against the computed tables (never assumed). The report shows them for the paper's own gear pair,
or, if the config asks (`report: {claims: always}`), as the paper's claims tested on another one."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

TREND = 0.8  # |Spearman ρ| above which a trend along backlash counts as monotone


def _um(x: float) -> str:
    return f"{x * 1e6:.3g} µm"


def _trend(df: pd.DataFrame, by: str, x: str, y: str) -> pd.Series:
    """Spearman ρ of y against x within each level of `by` (ok cases only)."""
    ok = df[(df["status"] == "ok") & np.isfinite(df[y])]
    return ok.groupby(by)[y].apply(lambda s: s.corr(ok.loc[s.index, x], method="spearman")).dropna()


def trend_of(rho: float) -> str:
    """Classify a Spearman ρ as a monotone trend.

    The one rule for a monotone trend: "increases" if ρ > TREND, "decreases" if ρ < −TREND,
    else "none". The claims below and the report's sentences both use it.

    Parameters
    ----------
    rho : float
        A Spearman rank correlation, in [−1, 1] (NaN: "none").

    Returns
    -------
    str
        ``"increases"``, ``"decreases"`` or ``"none"``.
    """
    return "increases" if rho > TREND else ("decreases" if rho < -TREND else "none")


def backlash_trend(cases: pd.DataFrame, by: str, y: str = "dte_amp_m") -> pd.Series:
    """Spearman ρ of a response against backlash, per level of another column.

    Spearman ρ of ``y`` against backlash at each level of ``by`` (ok cases only); classify each
    with :func:`trend_of`.

    Parameters
    ----------
    cases : pandas.DataFrame
        The case grid: columns ``status``, ``backlash_m``, ``by`` and ``y``.
    by : str
        The column whose levels are judged one by one (the damping axis, ``cm`` or
        ``damping_scale``).
    y : str
        The response column (non-finite values are left out).

    Returns
    -------
    pandas.Series
        ρ per level of ``by`` (levels without a ρ, e.g. one backlash value, dropped).
    """
    return _trend(cases, by, "backlash_m", y)


def _share(rho: pd.Series, direction: str) -> float:
    """Fraction of the trends going `direction`; NaN when there is no trend to judge."""
    return float(np.mean(rho.map(trend_of) == direction)) if len(rho) else math.nan


def _count(rho: pd.Series, direction: str) -> int:
    return int(np.sum(rho.map(trend_of) == direction)) if len(rho) else 0


def _verdict(share: float) -> str:
    if not np.isfinite(share):
        return "n/a"  # the tables decide nothing (no ok case, or one backlash value per damping level)
    return "yes" if share >= 0.999 else ("no" if share <= 0.001 else "partly")


def _speed_ranges(speeds: np.ndarray) -> str:
    if len(speeds) == 0:
        return "no speed"
    speeds = np.sort(speeds)
    return f"{len(speeds)} of the sampled speeds, {speeds[0]:.4g}–{speeds[-1]:.4g} rpm"


COEXIST_TOL = 1e-2  # distinct orbits: DTE extremes differ by more than this fraction of the DTE scale


def coexistence(branches: pd.DataFrame, tol: float = COEXIST_TOL) -> pd.DataFrame:
    """Parameter values where distinct stable orbits coexist.

    Parameter values where two or more distinct stable orbits coexist, from a branch table
    (one row per point: run, window, branch, point, value, stable, dte_min_m, dte_max_m). At every
    stable point, the stable segments (both ends stable) of all branches of its run and window
    spanning its parameter are interpolated; an orbit counts as distinct when its DTE maximum or
    minimum differs by more than ``tol`` of the DTE scale. Returns one row per such point:
    run, window, value, orbits (number of distinct stable orbits there).

    Parameters
    ----------
    branches : pandas.DataFrame or None
        The branch table (columns ``run``, ``window``, ``branch``, ``point``, ``value``,
        ``stable``, ``dte_min_m``, ``dte_max_m``).
    tol : float
        Fraction of the DTE scale (the largest |δ| extreme of the table) by which distinct
        orbits differ.

    Returns
    -------
    pandas.DataFrame
        Columns ``run``, ``window``, ``value``, ``orbits``; empty (with those columns) for no
        table.
    """
    cols = ["run", "window", "value", "orbits"]
    if branches is None or not len(branches):
        return pd.DataFrame(columns=cols)
    scale = float(np.nanmax(np.abs(branches[["dte_min_m", "dte_max_m"]].to_numpy(float)))) or 1.0
    rows = []
    for (run, window), grp in branches.groupby(["run", "window"], sort=True):
        segs = []
        for _, br in grp.groupby("branch", sort=True):
            br = br.sort_values("point")
            v, st = br["value"].to_numpy(float), br["stable"].to_numpy(bool)
            lo, hi = br["dte_min_m"].to_numpy(float), br["dte_max_m"].to_numpy(float)
            segs += [(v[i], v[i + 1], lo[i], lo[i + 1], hi[i], hi[i + 1]) for i in range(len(v) - 1)
                     if st[i] and st[i + 1]]
        for p in np.unique(grp.loc[grp["stable"].astype(bool), "value"].to_numpy(float)):
            found = []
            for a, b, l0, l1, h0, h1 in segs:
                if min(a, b) <= p <= max(a, b):
                    w = 0.0 if a == b else (p - a) / (b - a)
                    orbit = (l0 + w * (l1 - l0), h0 + w * (h1 - h0))
                    if not any(abs(orbit[0] - o[0]) <= tol * scale and abs(orbit[1] - o[1]) <= tol * scale
                               for o in found):
                        found.append(orbit)
            if len(found) > 1:
                rows.append({"run": run, "window": window, "value": float(p), "orbits": len(found)})
    return pd.DataFrame(rows, columns=cols)


def _list(values, unit="rpm") -> str:
    values = sorted(float(v) for v in values)
    return ", ".join(f"{v:.4g}" for v in values) + f" {unit}" if values else "none"


def continuation_claim(branches: pd.DataFrame, bifurcations: pd.DataFrame) -> dict:
    """The claim of a unique steady state, tested on the continuation tables.

    What continuation shows: is the steady state unique (no fold, hence no jump, and no two
    stable orbits at one speed) over the continued windows? Verdict from the two tables.

    Parameters
    ----------
    branches : pandas.DataFrame
        The branch table of the continuation runs (:func:`coexistence`'s columns and
        ``backlash_m``).
    bifurcations : pandas.DataFrame
        The bifurcation table (columns ``type``, ``value``).

    Returns
    -------
    dict
        ``{claim, paper_says, finding, holds, conditions}``; ``holds`` is ``"yes"`` when there is
        no fold and no coexisting stable orbits, else ``"no"``.

    References
    ----------
    * "Dynamic characteristics of a spur gear transmission system for a wind turbine", the paper
      (:data:`gearstudy.config.study.PAPER`): its abstract, Figs. 2–4, body text and conclusion.
    """
    folds = bifurcations[bifurcations["type"] == "fold"]
    pds = bifurcations[bifurcations["type"] == "period-doubling"]
    ns = bifurcations[bifurcations["type"] == "neimark-sacker"]
    graz = bifurcations[bifurcations["type"] == "grazing"]
    co = coexistence(branches)
    runs = []
    for run, grp in branches.groupby("run", sort=False):
        b = grp["backlash_m"].iloc[0]
        rng = ", ".join(f"{g['value'].min():.4g}–{g['value'].max():.4g}" for _, g in grp.groupby("window"))
        runs.append(f"b = {_um(b)}: {grp['branch'].nunique()} branch(es) over {rng} rpm")
    unstable = int((~branches["stable"].astype(bool)).sum())
    finding = (f"{'; '.join(runs)}. Folds: {len(folds)} ({_list(folds['value'])}); period doublings: {len(pds)} "
               f"({_list(pds['value'])}); Neimark–Sacker: {len(ns)}; grazings: {len(graz)} ({_list(graz['value'])}). "
               f"Unstable orbit points: {unstable} of {len(branches)}. Coexisting stable orbits: "
               + (f"at {len(co)} points, {co['value'].min():.4g}–{co['value'].max():.4g} rpm" if len(co) else "none"))
    holds = "yes" if not len(folds) and not len(co) else "no"
    return dict(
        claim="One steady state per backlash: no jump, no coexisting orbits",
        paper_says=("Figs. 2–4 show one steady response per backlash value; the paper mentions no jump "
                    "phenomenon or coexisting attractors (implicitly: the response is unique)"),
        finding=finding, holds=holds,
        conditions="periodic-orbit continuation in speed around both contact resonances (stable and unstable "
                   "branches, bifurcations from the Floquet multipliers)")


PAPER_STATES = frozenset({"no-impact", "single-sided", "double-sided"})  # the paper's "three completely different states"


def state_flags(regimes) -> tuple[bool, bool]:
    """Whether the regimes at the figure backlash values are distinct, and the paper's three.

    For the regimes at the figure backlash values at one speed (a case that is not ok counts
    as "not ok"): whether they are all different, and whether they are the paper's three.

    Parameters
    ----------
    regimes : iterable of str
        One regime per figure backlash value, or ``"not ok"``.

    Returns
    -------
    distinct : bool
        All different, none ``"not ok"``.
    as_paper : bool
        Distinct and exactly PAPER_STATES (no-impact, single-sided, double-sided).
    """
    regimes = list(regimes)
    distinct = len(set(regimes)) == len(regimes) and "not ok" not in regimes
    return distinct, distinct and set(regimes) == PAPER_STATES


def three_states(atlas: pd.DataFrame, figure_backlash: dict, rtol: float = 1e-6) -> pd.DataFrame:
    """Per atlas speed, the regimes at the figure backlash values.

    Per atlas speed: the regime at each figure backlash (the atlas row at that backlash, within
    ``rtol`` of the backlash axis range) and whether they are all different (``distinct``) and the
    paper's three, no-impact, single-sided and double-sided (``as_paper``). Rows: speed_rpm, one
    column per figure label, distinct, as_paper. Figure values not on the atlas axis are left out.

    Parameters
    ----------
    atlas : pandas.DataFrame
        The regime atlas (columns ``speed_rpm``, ``backlash_m``, ``status``, ``regime``).
    figure_backlash : dict
        Figure label → backlash (m).
    rtol : float
        Tolerance relative to the range of the atlas's backlash axis.

    Returns
    -------
    pandas.DataFrame
        Columns ``speed_rpm``, one per figure label (regime or ``"not ok"``), ``distinct``,
        ``as_paper``; one row per atlas speed.
    """
    b_axis = np.unique(atlas["backlash_m"].to_numpy(float))
    tol = rtol * (b_axis.max() - b_axis.min() or 1.0)
    cols = {}
    for label, b in figure_backlash.items():
        j = np.argmin(np.abs(b_axis - b))
        if abs(b_axis[j] - b) <= tol:
            row = atlas[atlas["backlash_m"] == b_axis[j]].set_index("speed_rpm")
            ok = row["status"] == "ok"
            cols[label] = row["regime"].where(ok, "not ok")
    out = pd.DataFrame(cols).sort_index()
    out.index.name = "speed_rpm"
    flags = [state_flags(r) for r in out.to_numpy(dtype=object)]
    out["distinct"] = [d for d, _ in flags] if len(cols) else False
    out["as_paper"] = [p for _, p in flags] if len(cols) else False
    return out.reset_index()



def evaluate(config: dict, *, cases: Path, speed: Path, figure_cases: Path, branches: Path | None = None,
             bifurcations: Path | None = None) -> list[dict]:
    """Test the paper's claims against the computed tables.

    Each claim as {claim, paper_says, finding, holds, conditions}, from the three tables
    (paths) and, when continuation ran, the branch and bifurcation tables; ``config`` gives the
    damping axis and the speed.

    The claims: three backlash values give three different states; the response amplitude
    increases with backlash, and (the body text) decreases; larger backlash makes the response
    less nonlinear (harmonic ratio); decreasing the backlash controls the vibration (peak mesh
    force); damping influences the response; impacting responses are unstable (LLE); with
    continuation, one steady state per backlash (:func:`continuation_claim`). Trends are
    Spearman ρ along backlash per damping level (:func:`backlash_trend`, :func:`trend_of`).

    Parameters
    ----------
    config : dict
        The resolved study config (``grid.damping_axis``, ``speed_rpm``).
    cases : path
        The case grid (parquet): ``status``, ``regime``, ``backlash_m``, the damping-axis column,
        ``dte_amp_m``, ``harmonic_ratio``, ``force_max_N``, ``lle_per_s``, ``lle_error_per_s``,
        ``impacts_drive``, ``impacts_back``.
    speed : path
        The speed grid (parquet): ``speed_rpm``, ``status``, ``regime``.
    figure_cases : path
        The figure cases (parquet): ``figure``, ``backlash_m``, ``regime``.
    branches, bifurcations : path, optional
        The continuation tables (parquet); the continuation claim only with both.

    Returns
    -------
    list of dict
        One per claim: ``claim``, ``paper_says``, ``finding`` (from the tables), ``holds``
        (``"yes"``, ``"no"``, ``"partly"`` or ``"n/a"``) and ``conditions``.

    References
    ----------
    * "Dynamic characteristics of a spur gear transmission system for a wind turbine", the paper
      (:data:`gearstudy.config.study.PAPER`): its abstract, Figs. 2–4, body text and conclusion.
    * Its ref. [16], as the paper reads it: impacts mean an unstable motion state.
    """
    cases = pd.read_parquet(cases)
    speed = pd.read_parquet(speed)
    figs = pd.read_parquet(figure_cases)
    from gearstudy.gearbox.params import SPEC

    damping = config["grid"]["damping_axis"]
    n_rpm = config["speed_rpm"]
    at = f"at {n_rpm:g} rpm" + (" (assumed speed)" if n_rpm == SPEC["speed_rpm"][0] else " (configured speed)")
    claims = []

    # 1. three different states for the three figure backlashes (the paper's "state of shock"
    # is read as no-impact: its three states are no-impact, single-sided, double-sided)
    regimes = [f"{r.figure} (b = {_um(r.backlash_m)}): {r.regime}" for r in figs.itertuples()]
    at_speed = speed.assign(regime=speed["regime"].where(speed["status"] == "ok", "not ok"))
    flags = at_speed.groupby("speed_rpm")["regime"].agg(lambda r: state_flags(r) if len(r) == len(figs)
                                                        else (False, False))
    distinct, as_paper = flags.map(lambda f: f[0]), flags.map(lambda f: f[1])
    default_as_paper = state_flags(figs["regime"])[1]
    claims.append(dict(
        claim="Three backlash values give three different states",
        paper_says=("Figs. 2–4: 'three completely different states': no impact ('state of shock'), "
                    "single-sided and double-sided impact, for b = 20, 32, 88 µm"),
        finding=(f"{'; '.join(regimes)} {at}. Three distinct regimes at {_speed_ranges(distinct[distinct].index.to_numpy())}; "
                 f"the paper's three (no-impact, single-sided, double-sided) at "
                 f"{_speed_ranges(as_paper[as_paper].index.to_numpy())}."),
        holds="yes" if default_as_paper else ("partly" if as_paper.any() or distinct.any() else "no"),
        conditions=f"{at}; speed sweep {speed['speed_rpm'].min():.4g}–{speed['speed_rpm'].max():.4g} rpm"))

    # 2./3. amplitude vs backlash: the paper says both "increases" and "decreases"
    rho = backlash_trend(cases, damping)
    up, down = _share(rho, "increases"), _share(rho, "decreases")
    claims.append(dict(
        claim="Response amplitude increases with backlash",
        paper_says="Abstract and conclusion: amplitude increases and vibration is enhanced as backlash grows",
        finding=(f"DTE amplitude rises monotonically with backlash (Spearman ρ > {TREND}) for {_count(rho, 'increases')} "
                 f"of {len(rho)} damping levels; median ρ = {np.median(rho):.2f}" if len(rho) else "no ok cases"),
        holds=_verdict(up), conditions=f"{at}; {damping} from {cases[damping].min():g} to {cases[damping].max():g}"))
    claims.append(dict(
        claim="Response amplitude decreases with backlash",
        paper_says=("Body text: 'When backlash increases gradually, the response amplitude is decreased "
                    "obviously' — this contradicts the abstract and the conclusion"),
        finding=f"amplitude falls monotonically (ρ < −{TREND}) for {_count(rho, 'decreases')} of {len(rho)} damping levels",
        holds=_verdict(down), conditions=at))

    # 4. larger backlash -> less nonlinear response (harmonic content of δ)
    rho_h = backlash_trend(cases, damping, "harmonic_ratio")
    less = _share(rho_h, "decreases")
    claims.append(dict(
        claim="Larger backlash makes the response less nonlinear; smaller backlash more",
        paper_says="'the backlash increases, the nonlinear system response becomes less'",
        finding=(f"harmonic ratio √ΣA²(2–6×)/A(1×) of δ falls with backlash (ρ < −{TREND}) for {_count(rho_h, 'decreases')} "
                 f"of {len(rho_h)} damping levels (median ρ = {np.median(rho_h):.2f}); at large backlash the teeth "
                 "separate for good (no-contact) and the response is linear again" if len(rho_h) else "no ok cases"),
        holds=_verdict(less), conditions=at))

    # 5. smaller backlash controls the (nonlinear) vibration
    rho_f = backlash_trend(cases, damping, "force_max_N")
    claims.append(dict(
        claim="Decreasing the backlash controls the nonlinear vibration",
        paper_says="Conclusion: 'the decrease of the backlash could effectively control the nonlinear vibration'",
        finding=(f"peak dynamic mesh force grows with backlash (ρ > {TREND}) for {_count(rho_f, 'increases')} of "
                 f"{len(rho_f)} damping levels, falls for {_count(rho_f, 'decreases')}; impacts per period at the "
                 f"smallest/largest backlash: {_impacts(cases, 'min')} / {_impacts(cases, 'max')}"),
        holds=_verdict(_share(rho_f, "increases")), conditions=at))

    # 6. influence of damping (the paper names it but shows no result)
    rho_d = _trend(cases, "backlash_m", damping, "dte_amp_m")
    changes = cases[cases["status"] == "ok"].groupby("backlash_m")["regime"].nunique()
    claims.append(dict(
        claim="Damping influences the response (quantified)",
        paper_says="Abstract: 'the influences of backlash and damping coefficient are given quantitatively' (no damping result is shown)",
        finding=(f"DTE amplitude falls with {damping} (ρ < −{TREND}) at {_count(rho_d, 'decreases')} of {len(rho_d)} backlash "
                 f"values and rises at {_count(rho_d, 'increases')}; the regime changes with {damping} at "
                 f"{int(np.sum(changes > 1))} of {len(changes)} backlash values"),
        holds="n/a", conditions=at))

    # 7. impacts mean unstable motion (the paper's reading of its ref. [16])
    impact = cases[(cases["status"] == "ok") & cases["regime"].isin(["single-sided", "double-sided"])]
    stable = impact[impact["lle_per_s"] + impact["lle_error_per_s"] < 0]
    claims.append(dict(
        claim="Impacting responses are unstable",
        paper_says="'when the system exits the impacts ... the system presents an unstable motion state'",
        finding=(f"{len(stable)} of {len(impact)} impacting grid cases have a negative largest Lyapunov exponent "
                 "(asymptotically stable periodic motion)"),
        holds=_verdict(1.0 - len(stable) / len(impact)) if len(impact) else "n/a", conditions=at))

    # 8. what continuation shows: jumps (folds) and coexisting stable orbits
    if branches is not None and bifurcations is not None:
        claims.append(continuation_claim(pd.read_parquet(branches), pd.read_parquet(bifurcations)))
    return claims


def _impacts(cases: pd.DataFrame, which: str) -> str:
    ok = cases[cases["status"] == "ok"]
    b = ok["backlash_m"].min() if which == "min" else ok["backlash_m"].max()
    sel = ok[ok["backlash_m"] == b]
    return f"{(sel['impacts_drive'] + sel['impacts_back']).mean():.2g} (b = {_um(b)})"
