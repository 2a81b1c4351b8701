"""Smoke and reproducibility tests for gearstudy.plots on small synthetic tables.

The synthetic data mimic the real ones (δ mean ~40 µm, fluctuation ~30 µm, mesh 625 Hz) so the
same builders can be used to eyeball the figures (save them with ``plots.save`` and open the PNGs).
"""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from gearstudy import plots
from gearstudy.analysis.spectra import amplitude_spectrum

MESH_HZ = 625.0
SPP = 128


# ------------------------------------------------------------------------------------------
# synthetic data
# ------------------------------------------------------------------------------------------


def synthetic_case(periods=64, subharmonic=0.0):
    """ts, spectrum, poincare for a δ(t) with mesh harmonics (and optionally a 1/2 subharmonic)."""
    w = 2 * np.pi * MESH_HZ
    t = (10 + np.arange(periods * SPP) / SPP) / MESH_HZ  # starts on a mesh-period multiple
    comps = [(3e-5, 1.0, 0.0), (6e-6, 2.0, 0.5), (2e-6, 3.0, 1.0), (subharmonic, 0.5, 0.3)]
    d = 4e-5 + sum(a * np.sin(k * w * t + p) for a, k, p in comps)
    v = sum(a * k * w * np.cos(k * w * t + p) for a, k, p in comps)
    ts = pd.DataFrame({"t_s": t, "dte_m": d, "dte_rate_m_s": v})
    spec = amplitude_spectrum(d, t[1] - t[0], MESH_HZ)
    strobe = slice(0, None, int(round(1 / (MESH_HZ * (t[1] - t[0])))))  # once per mesh period
    pp = pd.DataFrame({"dte_m": d[strobe], "dte_rate_m_s": v[strobe]})
    return ts, spec, pp


def _regime(dmin, dmax, b):
    if dmin > b:
        return "no-impact"
    if dmax <= b and dmin >= -b:
        return "no-contact"
    if dmin >= -b:
        return "single-sided"
    return "double-sided"


def synthetic_grid():
    rows = []
    backlash = np.linspace(0, 1e-4, 11)
    cms = [200.0, 400.0, 800.0, 1600.0, 3200.0]
    for j, cm in enumerate(cms):
        for i, b in enumerate(backlash):
            amp = 3e-5 * (1.6 - 0.25 * j) * (1 + 0.5 * b / 1e-4)
            mean = 4e-5 - (0.6e-4 if b > 8e-5 and cm >= 1600 else 0.0)
            dmin, dmax = mean - amp, mean + amp
            if b > 8e-5 and cm >= 1600:
                dmin, dmax = -2e-5, 2e-5
            motion = "period-1"
            lle = -8.0 - 0.002 * cm
            if j == 0 and 3 <= i <= 5:
                motion, lle = "period-2", -1.5
            if j == 0 and 6 <= i <= 7:
                motion, lle = "chaotic", 40.0 + 10 * i
            if j == 1 and i == 6:
                motion, lle = "quasi-periodic", -0.05
            status = "ok"
            if (i, j) in ((9, 0), (4, 3)):
                status = "not converged"
            rows.append(
                dict(
                    case_id=f"g{j:02d}{i:02d}", backlash_m=b, cm=cm, damping_scale=cm / 800.0,
                    speed_rpm=1500.0, mesh_hz=MESH_HZ, regime=_regime(dmin, dmax, b),
                    motion=motion if status == "ok" else None, period=1, dte_min_m=dmin,
                    dte_max_m=dmax, dte_amp_m=(dmax - dmin) / 2, lle_per_s=lle if status == "ok" else np.nan,
                    status=status,
                )
            )
    return pd.DataFrame(rows)


def synthetic_speed():
    rows = []
    for b in (2e-5, 3.2e-5, 8.8e-5):
        for n in np.arange(300.0, 3001.0, 100.0):
            f = n * 25 / 60
            amp = 3e-5 * (1 + 1.2 / (1 + ((f - 196.3) / 40) ** 2) + 0.6 / (1 + ((f - 392.6) / 50) ** 2))
            amp *= 1 + 0.3 * b / 1e-4
            mean = 4e-5
            rows.append(
                dict(
                    backlash_m=b, speed_rpm=n, mesh_hz=f, regime=_regime(mean - amp, mean + amp, b),
                    dte_amp_m=amp, status="failed" if (b == 3.2e-5 and n == 1200.0) else "ok",
                )
            )
    return pd.DataFrame(rows)


def synthetic_sweep():
    rng = np.random.default_rng(0)
    vals = np.linspace(0.0, 1e-4, 41)
    rows = []
    for direction, seq in (("up", vals), ("down", vals[::-1])):
        for k, b in enumerate(seq):
            base = 1.5e-5 + 0.3 * b
            if direction == "down" and 5e-5 <= b <= 6.5e-5:
                pts, lle = [base - 1.2e-5], -3.0  # coexisting branch (hysteresis)
            elif 3e-5 <= b < 5e-5:
                pts, lle = [base + 6e-6, base - 6e-6], -1.0
            elif 5e-5 <= b <= 6.5e-5:
                pts, lle = list(base + 1.5e-5 * rng.uniform(-1, 1, 60)), 35.0
            else:
                pts, lle = [base], -8.0 + 0.02 * k
            rows.append(
                dict(
                    sweep="backlash_m", value=b, direction=direction, point=k, backlash_m=b, cm=800.0,
                    poincare_dte_m=pts, lle_per_s=lle,
                    status="not converged" if (direction == "up" and k == 38) else "ok",
                )
            )
    return pd.DataFrame(rows)


def synthetic_damping_lines():
    g = synthetic_grid()
    return g[g["cm"].isin([200.0, 800.0, 3200.0])].reset_index(drop=True)


def all_figures():
    ts, spec, pp = synthetic_case()
    ts2, spec2, pp2 = synthetic_case(subharmonic=5e-6)
    grid = synthetic_grid()
    return {
        "case_fig2": plots.figure_case(ts, spec, pp, 2e-5, MESH_HZ, "Fig. 2 — b = 20 µm (synthetic)"),
        "case_fig4": plots.figure_case(ts2, spec2, pp2, 8.8e-5, MESH_HZ, "Fig. 4 — b = 88 µm (synthetic)"),
        "regime_map": plots.regime_map(grid),
        "lle_map": plots.lle_map(grid, "backlash_m", "cm"),
        "motion_map": plots.motion_map(grid, "backlash_m", "cm"),
        "speed_regimes": plots.speed_regimes(synthetic_speed()),
        "bifurcation": plots.bifurcation(synthetic_sweep(), "backlash b (µm)"),
        "amplitude_vs_backlash": plots.amplitude_vs_backlash(synthetic_damping_lines(), by="cm"),
    }


# ------------------------------------------------------------------------------------------
# tests
# ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def figures():
    return all_figures()


@pytest.mark.parametrize("name", [
    "case_fig2", "case_fig4", "regime_map", "lle_map", "motion_map", "speed_regimes",
    "bifurcation", "amplitude_vs_backlash",
])
def test_figure_saves_nonempty_and_reproducible(figures, name, tmp_path):
    fig = figures[name]
    assert isinstance(fig, Figure)
    p1 = plots.save(fig, tmp_path / "a" / name)
    p2 = plots.save(fig, tmp_path / "b" / name)
    assert [p.suffix for p in p1] == [".svg", ".png"]
    for a, b in zip(p1, p2):
        data = a.read_bytes()
        assert len(data) > 5000
        assert data == b.read_bytes(), f"{a.name} differs between two saves"
    svg = p1[0].read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert "dc:date" not in svg
    assert p1[1].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_case_figure_panels(figures):
    fig = figures["case_fig2"]
    panels = [(t.get_text(), ax) for ax in fig.axes for t in ax.texts if t.get_text() in ("(a)", "(b)", "(c)")]
    assert [p[0] for p in panels] == ["(a)", "(b)", "(c)"]
    axa, axb, axc = [p[1] for p in panels]
    assert "µm" in axa.get_ylabel() and "ms" in axa.get_xlabel()
    assert "Hz" in axb.get_xlabel() and "µm" in axb.get_ylabel()
    assert "m/s" in axc.get_ylabel()
    assert axb.get_xlim()[1] == pytest.approx(6 * MESH_HZ)
    # 8 mesh periods at 625 Hz = 12.8 ms
    assert axa.get_xlim()[1] == pytest.approx(8 / MESH_HZ * 1e3, rel=1e-6)
    w, h = fig.get_size_inches()
    assert 7.0 <= w <= 7.6 and h < 3.2


def _legend_texts(fig):
    return [t.get_text() for leg in fig.legends for t in leg.get_texts()]


def test_regime_legend_lists_all_four_even_if_absent():
    grid = synthetic_grid()
    only = grid[grid["regime"] == "no-impact"]
    fig = plots.regime_map(only)
    texts = _legend_texts(fig)
    for r in plots.REGIMES:
        assert plots.REGIME_LABELS[r] in texts
    assert plots.NOT_OK_LABEL in texts


def test_motion_map_categories():
    fig = plots.motion_map(synthetic_grid())
    texts = _legend_texts(fig)
    assert texts[:2] == ["period-1", "period-2"]
    assert texts[-3:] == ["quasi-periodic", "chaotic", plots.NOT_OK_LABEL]


def test_map_validation():
    grid = synthetic_grid()
    with pytest.raises(ValueError, match="duplicate"):
        plots.regime_map(pd.concat([grid, grid.iloc[:1]]))
    with pytest.raises(ValueError, match="missing column"):
        plots.regime_map(grid.drop(columns="regime"))
    bad = grid.copy()
    bad.loc[0, "regime"] = "sideways"
    with pytest.raises(ValueError, match="sideways"):
        plots.regime_map(bad)


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_lle_map_one_signed(sign, tmp_path):
    grid = synthetic_grid()
    grid["lle_per_s"] = sign * (7.0 + grid["cm"] / 1000.0)
    fig = plots.lle_map(grid)
    plots.save(fig, tmp_path / f"lle{sign:+.0f}")
    cb = [ax for ax in fig.axes if ax.get_ylabel().startswith("largest")][0]
    ticks = cb.get_yticks()
    assert 0.0 in ticks and np.all(sign * ticks >= 0)


def test_bifurcation_accepts_string_lists(tmp_path):
    sw = synthetic_sweep()
    sw["poincare_dte_m"] = [json.dumps([float(v) for v in p]) for p in sw["poincare_dte_m"]]
    sw.loc[0, "poincare_dte_m"] = "4.5e-05 4.6e-05"  # space separated also accepted
    fig = plots.bifurcation(sw)
    assert "µm" in fig.axes[1].get_xlabel()
    plots.save(fig, tmp_path / "bif", formats=("svg",))


def test_single_row_grid_and_pdf(tmp_path):
    grid = synthetic_grid()
    fig = plots.regime_map(grid[grid["cm"] == 800.0])
    paths = plots.save(fig, tmp_path / "one", formats=("pdf",))
    assert paths[0].read_bytes()[:4] == b"%PDF"
    with pytest.raises(ValueError, match="format"):
        plots.save(fig, tmp_path / "one", formats=("bmp",))


def test_reproducible_across_processes(tmp_path):
    """A fresh interpreter writes the same bytes (no hash randomisation, dates or ids leak in)."""
    here = Path(__file__).resolve().parent
    code = textwrap.dedent(
        f"""
        import sys
        sys.path[:0] = [{str(here)!r}, {str(here.parent)!r}]
        import test_plots as tp
        from gearstudy import plots
        ts, spec, pp = tp.synthetic_case()
        plots.save(plots.figure_case(ts, spec, pp, 2e-5, tp.MESH_HZ, "x"), sys.argv[1])
        plots.save(plots.regime_map(tp.synthetic_grid()), sys.argv[2])
        """
    )
    outs = []
    for run in ("r1", "r2"):
        d = tmp_path / run
        subprocess.run([sys.executable, "-c", code, str(d / "case"), str(d / "map")], check=True,
                       env={"PYTHONHASHSEED": "random", "PATH": ""}, cwd=tmp_path)
        outs.append(d)
    for name in ("case.svg", "case.png", "map.svg", "map.png"):
        assert (outs[0] / name).read_bytes() == (outs[1] / name).read_bytes(), name


def test_import_and_use_leave_matplotlib_global_state_alone(tmp_path):
    """Importing gearstudy.plots, building figures and saving them changes neither matplotlib's
    rcParams nor its backend (the style is a context, the Agg canvas is per figure) and needs no
    pyplot. A fresh interpreter: this module has imported the package already."""
    here = Path(__file__).resolve().parent
    code = textwrap.dedent(
        f"""
        import sys
        sys.path[:0] = [{str(here)!r}, {str(here.parent)!r}]
        import matplotlib
        before = matplotlib.rcParams.copy()
        backend = matplotlib.rcParams._get("backend")  # _get: reading "backend" would resolve it
        import gearstudy.plots
        assert matplotlib.rcParams.copy() == before, "import changed rcParams"
        assert matplotlib.rcParams._get("backend") is backend, "import chose a backend"
        import test_plots as tp
        from gearstudy import plots
        ts, spec, pp = tp.synthetic_case()
        fig = plots.figure_case(ts, spec, pp, 2e-5, tp.MESH_HZ, "x")
        plots.save(fig, sys.argv[1] + "/case", formats=("svg", "png", "pdf"))
        fig.savefig(sys.argv[1] + "/plain.svg")
        plots.save(plots.convergence({{"a": ts.assign(residual_m=ts["dte_m"])}}), sys.argv[1] + "/conv")
        changed = {{k for k in before if matplotlib.rcParams._get(k) != before[k]}}
        assert not changed, f"figures changed rcParams {{sorted(changed)}}"
        assert matplotlib.rcParams._get("backend") is backend, "figures chose a backend"
        assert "matplotlib.pyplot" not in sys.modules
        """
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "MPLBACKEND"}
    proc = subprocess.run([sys.executable, "-c", code, str(tmp_path)], env=env, cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_style_is_a_context_and_plain_savefig_is_reproducible(tmp_path):
    import matplotlib as mpl
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from gearstudy.plots.style import style

    before = mpl.rcParams.copy()
    with style():
        assert mpl.rcParams["font.size"] == 8.0 and mpl.rcParams["svg.hashsalt"] == "gearstudy"
    assert mpl.rcParams.copy() == before
    grid = synthetic_grid()
    a, b = plots.regime_map(grid), plots.regime_map(grid)
    assert isinstance(a.canvas, FigureCanvasAgg)
    # no plots.save: the canvas writes in the house style (fixed hash salt for the element ids)
    a.savefig(tmp_path / "a.svg", metadata={"Date": None})
    b.savefig(tmp_path / "b.svg", metadata={"Date": None})
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()
    assert mpl.rcParams.copy() == before


def test_save_is_atomic(tmp_path, monkeypatch):
    """Each file goes to a temporary file beside it, then os.replace: a failing save leaves the
    previous figure whole and no temporary file behind."""
    import os

    grid = synthetic_grid()
    first = plots.save(plots.regime_map(grid), tmp_path / "map")
    old = {p: p.read_bytes() for p in first}
    replaced = []
    real_replace = os.replace
    monkeypatch.setattr(os, "replace", lambda src, dst: (replaced.append((Path(src), Path(dst))),
                                                         real_replace(src, dst))[1])
    plots.save(plots.regime_map(grid), tmp_path / "map")
    assert [d for _, d in replaced] == first
    assert all(s.parent == d.parent and s.name.startswith(f".{d.name}.") for s, d in replaced)

    fig = plots.regime_map(grid)
    real_savefig = type(fig).savefig

    def broken(self, fname, **kwargs):
        real_savefig(self, fname, **kwargs)  # a complete file in the temporary ...
        Path(fname).write_bytes(Path(fname).read_bytes()[:100])  # ... cut short, then a failure
        raise OSError("disk full")

    monkeypatch.setattr(type(fig), "savefig", broken)
    with pytest.raises(OSError, match="disk full"):
        plots.save(fig, tmp_path / "map")
    assert {p: p.read_bytes() for p in first} == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.png", "map.svg"]


# ------------------------------------------------------------------------------------------
# periodic orbits (issue 13): frequency response, regime atlas, softening jump, basins
# ------------------------------------------------------------------------------------------


def synthetic_orbits():
    """An S-shaped response at one backlash (two folds, an unstable middle branch, a grazing) and
    a plain one at another; a period-2 branch born at a doubling."""
    rows = []

    def branch(bid, b, values, dmax, dmin, stable, period=1, window=0):
        for i, (v, hi, lo, s) in enumerate(zip(values, dmax, dmin, stable)):
            rows.append(dict(run=f"r{b:g}", window=window, backlash_m=b, branch=bid, period=period, point=i,
                             param="speed_rpm", value=v, stable=s, dte_min_m=lo, dte_max_m=hi, regime="single-sided",
                             mu_max_abs=0.5 if s else 1.4))

    v = np.linspace(90, 140, 30)
    branch(0, 2e-5, v, 5e-5 + 3e-5 * np.exp(-((v - 120) / 8) ** 2), 3e-5 - 5e-5 * np.exp(-((v - 120) / 8) ** 2),
           v < 135)
    branch(1, 2e-5, np.linspace(135, 120, 10), np.linspace(7e-5, 9e-5, 10), np.linspace(1e-5, -1e-5, 10), [False] * 10)
    branch(2, 2e-5, np.linspace(128, 140, 8), np.linspace(7e-5, 7.5e-5, 8), np.linspace(1e-5, 0.8e-5, 8), [True] * 8,
           period=2)
    branch(0, 8.8e-5, v, 8e-5 + 0 * v, 2e-5 + 0 * v, [True] * len(v))
    br = pd.DataFrame(rows)
    bf = pd.DataFrame([
        dict(run="r2e-05", window=0, backlash_m=2e-5, branch=0, period=1, type="fold", param="speed_rpm", value=135.0,
             tolerance=1e-6, dte_min_m=1e-5, dte_max_m=7e-5, regime="single-sided", mu_max_abs=1.0),
        dict(run="r2e-05", window=0, backlash_m=2e-5, branch=0, period=1, type="period-doubling", param="speed_rpm",
             value=128.0, tolerance=1e-6, dte_min_m=1e-5, dte_max_m=7e-5, regime="single-sided", mu_max_abs=1.0),
        dict(run="r2e-05", window=0, backlash_m=2e-5, branch=0, period=1, type="grazing", param="speed_rpm",
             value=112.0, tolerance=1e-6, dte_min_m=2e-5, dte_max_m=6e-5, regime="no-impact", mu_max_abs=0.5),
    ])
    speed = pd.DataFrame({"backlash_m": 2e-5, "speed_rpm": [95.0, 110.0, 125.0], "status": "ok",
                          "dte_max_m": [5e-5, 6e-5, 7.5e-5], "dte_min_m": [3e-5, 2e-5, -1e-5]})
    return br, bf, speed


def synthetic_atlas():
    speeds = np.geomspace(60, 3000, 40)
    bs = np.linspace(0, 1e-4, 21)
    rows = []
    for b in bs:
        for n in speeds:
            amp = 3e-5 * (1 + 2 * np.exp(-((np.log(n) - np.log(125)) / 0.1) ** 2))
            mean = 7e-5
            dmin, dmax = mean - amp, mean + amp
            rows.append(dict(speed_rpm=n, backlash_m=b, status="ok", regime=_regime(dmin, dmax, b),
                             margin_drive_m=dmin - b, margin_back_m=dmin + b, margin_contact_m=dmax - b))
    return pd.DataFrame(rows)


def synthetic_basins(n=30):
    x, v = np.meshgrid(np.linspace(-3, 3, n), np.linspace(-2, 2, n))
    label = (np.sin(2 * x + v) > 0.3).astype(int).ravel()
    return pd.DataFrame({"Omega": 0.66, "x": x.ravel(), "x_rate": v.ravel(), "label": label,
                         "attractor_regime": np.where(label == 0, "no-impact", "single-sided"),
                         "attractor_period": 1, "attractor_x": np.where(label == 0, 1.1, 0.4),
                         "attractor_x_rate": np.where(label == 0, 0.1, -0.3)})


def test_orbit_figures_render_and_save(tmp_path):
    br, bf, speed = synthetic_orbits()
    figs = {
        "fr": plots.frequency_response(br, bf, window=0, speed=speed, title="window 1"),
        "atlas": plots.regime_atlas(synthetic_atlas(), {"Fig. 2": 2e-5, "Fig. 4": 8e-5, "off axis": 3.33e-5},
                                    speed_rpm=1500.0),
        "lit": plots.literature_continuation(br[br["backlash_m"] == 2e-5], bf, basins_Omega=130.0),
        "basins": plots.literature_basins(synthetic_basins()),
    }
    for name, fig in figs.items():
        assert isinstance(fig, Figure)
        paths = plots.save(fig, tmp_path / name)
        assert all(p.stat().st_size > 5000 for p in paths), name
    # the frequency response has one panel per backlash and a legend with every bifurcation type present
    texts = [t.get_text() for leg in figs["fr"].legends for t in leg.get_texts()]
    assert {"stable", "unstable", "fold", "period doubling", "grazing", "brute force (speed grid)"} <= set(texts)
    assert len([a for a in figs["fr"].axes if a.get_xlabel() or a.lines]) == 2
    # the basin legend carries the fractions
    frac = synthetic_basins()["label"].value_counts(normalize=True)
    texts = [t.get_text() for leg in figs["basins"].legends for t in leg.get_texts()]
    assert any(f"{100 * frac[1]:.1f} %" in t and "single-sided" in t for t in texts)


def test_three_states_uses_the_figure_rows_of_the_atlas():
    at = synthetic_atlas()
    tri = plots.three_states(at, {"a": 0.0, "b": 5e-5, "c": 1e-4, "off": 3.33e-5})
    assert list(tri.columns) == ["speed_rpm", "a", "b", "c", "distinct", "as_paper"]
    assert len(tri) == at["speed_rpm"].nunique()
    row = tri.iloc[0]
    assert row["distinct"] == (len({row["a"], row["b"], row["c"]}) == 3)
