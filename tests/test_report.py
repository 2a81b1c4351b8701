"""Tests for gearstudy.report on a small but realistic *fake* results directory.

:func:`write_fake_results` writes every file of the pipeline's results layout (tables, figure-case
arrays, sweeps, claims, provenance, resolved config, figures). The numbers are invented to look like
the real ones (mesh 625 Hz, δ ~ 10-70 µm, λ ~ -8 1/s) and include the awkward cases the report must
handle: cases whose status is not ok (NaN metrics), a chaotic figure case without Floquet exponent,
a claim without conditions, up/down sweeps that disagree. The figures are matplotlib placeholders
(this is the only place placeholders are drawn); the real ones come from gearstudy.plots.

Run by hand to eyeball a report:  python tests/test_report.py OUTDIR
"""

from __future__ import annotations

import base64
import json
import math
import re
import shutil
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from gearstudy import report

MESH_HZ = 625.0
SPP = 128  # samples per mesh period
SCRIPT_TITLE = "<script>alert(1)</script> backlash study & co"
FIGURE_NAMES = (
    "fig2", "fig3", "fig4", "regime_map", "lle_map", "motion_map", "speed_regimes",
    "bifurcation_backlash_m", "bifurcation_cm", "bifurcation_speed_rpm", "amplitude_vs_backlash",
    "convergence",
)
FIG_CASES = (("Fig. 2", "fig2", 2.0e-5), ("Fig. 3", "fig3", 3.2e-5), ("Fig. 4", "fig4", 8.8e-5))


# ------------------------------------------------------------------------------------------
# fake results
# ------------------------------------------------------------------------------------------


def _regime(dmin, dmax, b):
    if dmin > b:
        return "no-impact"
    if dmax <= b and dmin >= -b:
        return "no-contact"
    if dmin >= -b:
        return "single-sided"
    return "double-sided"


def _fake_metrics(b, cm, speed_rpm, status="ok"):
    """Plausible-looking steady-state metrics of one case (made up, smooth in the parameters)."""
    res = 1.0 + 1.5 * math.exp(-(((speed_rpm - 1250.0) / 300.0) ** 2))
    amp = 2.2e-5 * (800.0 / cm) ** 0.3 * (1.0 + 0.6 * b / 1e-4) * res
    mean = 3.5e-5 - 0.25 * b
    dmin, dmax = mean - amp, mean + amp
    regime = _regime(dmin, dmax, b)
    motion, period, lle, err = "period-1", 1.0, -8.0 - 0.002 * cm, 0.05
    if cm <= 300 and 3.5e-5 <= b <= 5e-5:
        motion, period, lle, err = "period-2", 2.0, -1.2, 0.04
    if cm <= 300 and 5e-5 < b <= 6.5e-5:
        motion, period, lle, err = "chaotic", math.nan, 35.0 + 2e5 * b, 3.0
    if cm == 400.0 and abs(b - 6e-5) < 1e-12:
        motion, period, lle, err = "quasi-periodic", math.nan, -0.02, 0.03
    drive = {"no-impact": 0, "no-contact": 0, "single-sided": 1, "double-sided": 1}[regime]
    back = 1 if regime == "double-sided" else 0
    rms = 0.5 * (dmax - dmin) / math.sqrt(2) + abs(mean)
    row = dict(
        speed_rpm=float(speed_rpm), mesh_hz=speed_rpm * 25 / 60.0, regime=regime, motion=motion,
        period=period, impacts_drive=float(drive), impacts_back=float(back), dte_min_m=dmin,
        dte_max_m=dmax, dte_rms_m=rms, dte_amp_m=(dmax - dmin) / 2, force_rms_N=6e6 * max(rms - b, 1e-6),
        force_max_N=6e6 * max(dmax - b, 1e-6) + 0.8 * cm, lle_per_s=lle, lle_error_per_s=err,
        transient_s=0.6 + 0.1 * (800.0 / cm), status=status,
    )
    if status != "ok":
        for k in ("motion",):
            row[k] = None
        for k in ("period", "lle_per_s", "lle_error_per_s", "dte_min_m", "dte_max_m", "dte_rms_m",
                  "dte_amp_m", "force_rms_N", "force_max_N"):
            row[k] = math.nan
        if status == "failed":
            row["regime"] = None
    return row


def _case_rows(prefix, bs, cms, speeds, bad=()):
    rows = []
    for s in speeds:
        for j, cm in enumerate(cms):
            for i, b in enumerate(bs):
                status = bad.get((i, j), "ok") if isinstance(bad, dict) else "ok"
                row = dict(case_id=f"{prefix}{len(rows):04d}", backlash_m=float(b), cm=float(cm),
                           damping_scale=float(cm) / 800.0)
                row.update(_fake_metrics(b, cm, s, status))
                rows.append(row)
    return rows


def _write_table(df, path, csv=True):
    path.parent.mkdir(parents=True, exist_ok=True)
    df.to_parquet(path, index=False)
    if csv:
        df.to_csv(path.with_suffix(".csv"), index=False)


def _placeholder_figure(path_base, name, panels):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib as mpl
    from matplotlib.figure import Figure

    with mpl.rc_context({"svg.fonttype": "path", "svg.hashsalt": "fixture", "font.size": 7}):
        fig = Figure(figsize=(7.5, 2.6 if panels == 3 else 3.0), layout="constrained")
        axs = fig.subplots(1, panels, squeeze=False)[0]
        x = np.linspace(0, 1, 200)
        for k, ax in enumerate(axs):
            ax.plot(x, np.sin(2 * np.pi * (k + 1) * x), lw=0.8)
            ax.set_title(f"({'abc'[k]}) placeholder {name}" if panels == 3 else f"placeholder {name}")
        fig.savefig(f"{path_base}.svg", metadata={"Date": None, "Creator": None})
        fig.savefig(f"{path_base}.png", dpi=60, metadata={"Software": None})


def write_fake_results(root, *, title=SCRIPT_TITLE, omit_figures=(), figures=True, params=None, extra_config=None):
    """Write a complete fake results directory (the pipeline's results layout) under ``root``.

    ``omit_figures``: names (without extension, e.g. ``"lle_map"`` or ``"lle_map.svg"``) of figure
    files to leave out, to exercise the PNG fallback and the missing-figure note.
    Returns the results directory.
    """
    res = Path(root)
    res.mkdir(parents=True, exist_ok=True)
    bs = np.round(np.linspace(0.0, 1.0e-4, 26), 12)  # 4 µm steps
    cms = np.array([200.0, 300.0, 400.0, 600.0, 800.0, 1000.0, 1200.0, 1600.0, 2400.0, 3200.0, 4800.0])
    bad = {(3, 0): "not converged", (20, 7): "failed", (12, 4): "not converged"}
    cases = pd.DataFrame(_case_rows("grid", bs, cms, [1500.0], bad))
    _write_table(cases, res / "cases.parquet")

    speeds = np.arange(300.0, 3001.0, 150.0)
    srows = []
    for _, _, b in FIG_CASES:
        srows += _case_rows(f"spd{int(b * 1e7):03d}_", [b], [800.0], speeds)
    speed = pd.DataFrame(srows)
    speed["case_id"] = [f"speed{i:04d}" for i in range(len(speed))]
    _write_table(speed, res / "speed.parquet")

    # figure cases (+ arrays)
    fc_rows = []
    for k, (label, slug, b) in enumerate(FIG_CASES):
        row = dict(case_id=slug, backlash_m=b, cm=800.0, damping_scale=1.0)
        row.update(_fake_metrics(b, 800.0, 1500.0))
        lle = row["lle_per_s"]
        if slug == "fig4":  # make one chaotic, with no Floquet exponent
            row.update(motion="chaotic", period=math.nan, lle_per_s=42.0, lle_error_per_s=2.5)
            lle = 42.0
        trace = -(500 / 0.207 + 500 / 44.355 + 800 * (0.01 / 0.207 + 0.16 / 44.355))
        row.update(
            figure=label, nolds_lle_per_s=(lle * 1.3 if lle > 0 else -0.4 + 0.1 * k), nolds_samples=8192,
            floquet_lle_per_s=(math.nan if slug == "fig4" else lle * (1 + 2e-4 * (k + 1))),
            lyapunov_sum_per_s=trace * (1 + 3e-6 * (k + 1)), trace_per_s=trace,
            xcheck_dte_error=2.0e-6 * (k + 1),
        )
        fc_rows.append(row)
        t = (64 + np.arange(64 * SPP) / SPP) / MESH_HZ
        w = 2 * np.pi * MESH_HZ
        mean, amp = (row["dte_max_m"] + row["dte_min_m"]) / 2, row["dte_amp_m"]
        d = mean + amp * (np.sin(w * t) + 0.2 * np.sin(2 * w * t + 0.3) + 0.1 * k * np.sin(0.5 * w * t))
        v = amp * w * (np.cos(w * t) + 0.4 * np.cos(2 * w * t + 0.3) + 0.05 * k * np.cos(0.5 * w * t))
        _write_table(pd.DataFrame({"t_s": t, "dte_m": d, "dte_rate_m_s": v}),
                     res / "figure_cases" / f"{slug}_timeseries.parquet", csv=False)
        n = t.size
        amp_f = np.abs(np.fft.rfft(d * np.hanning(n))) * 2 / np.hanning(n).sum()
        f = np.fft.rfftfreq(n, t[1] - t[0])
        _write_table(pd.DataFrame({"freq_hz": f, "order": f / MESH_HZ, "amp_m": amp_f}),
                     res / "figure_cases" / f"{slug}_spectrum.parquet", csv=False)
        _write_table(pd.DataFrame({"dte_m": d[::SPP], "dte_rate_m_s": v[::SPP]}),
                     res / "figure_cases" / f"{slug}_poincare.parquet", csv=False)
        tc = np.linspace(0.0, 1.5, 400)
        _write_table(pd.DataFrame({"t_s": tc, "residual_m": 3e-5 * np.exp(-8.0 * tc) + 1e-13}),
                     res / "figure_cases" / f"{slug}_convergence.parquet", csv=False)
    _write_table(pd.DataFrame(fc_rows), res / "figure_cases.parquet")

    # bifurcation sweeps
    sweeps = {"backlash_m": np.linspace(0.0, 1.2e-4, 31), "cm": np.linspace(100.0, 3000.0, 30),
              "speed_rpm": np.linspace(300.0, 3000.0, 28)}
    for name, values in sweeps.items():
        rows = []
        for direction in ("up", "down"):
            order = values if direction == "up" else values[::-1]
            for p, val in enumerate(order):
                b, cm, sp = 4e-5, 250.0, 1500.0
                if name == "backlash_m":
                    b = val
                elif name == "cm":
                    cm = val
                else:
                    sp = val
                m = _fake_metrics(b, cm, sp)
                if direction == "down" and name == "backlash_m" and 3e-5 <= val <= 4.4e-5:
                    m.update(motion="period-1", period=1.0, lle_per_s=-6.0, regime="single-sided")
                mean = (m["dte_max_m"] + m["dte_min_m"]) / 2
                npts = {"period-1": 1, "period-2": 2}.get(m["motion"], 24)
                pts = [mean + m["dte_amp_m"] * math.sin(1.7 * q + p) for q in range(npts)]
                rows.append(dict(sweep=name, value=float(val), direction=direction, point=p,
                                 case_id=f"{name}_{direction}_{p:03d}", backlash_m=b, cm=cm,
                                 damping_scale=cm / 800.0, **m, poincare_dte_m=pts))
        _write_table(pd.DataFrame(rows), res / "bifurcation" / f"{name}.parquet", csv=False)

    claims = [
        dict(claim="Three contact states occur as the backlash changes", paper_says=
             "no impact, single-sided and double-sided impact states", finding=
             "grid shows no-impact, single-sided, double-sided and no-contact cases", holds="yes",
             conditions="cm ≥ 200 N·s/m, n1 = 1500 rpm"),
        dict(claim="The vibration amplitude increases with backlash", paper_says=
             "when the backlash increases, the vibration amplitude increases", finding=
             "DTE amplitude grows from 24 µm to 35 µm over 0–100 µm", holds="partly",
             conditions="true for cm ≤ 1600 N·s/m"),
        dict(claim="Smaller backlash makes the response more nonlinear", paper_says=
             "when the backlash decreases, the nonlinear response becomes more prominent", finding=
             "chaos only at 52–64 µm", holds="no", conditions=None),
        dict(claim="Impacts make the motion unstable", paper_says="impacts → unstable motion",
             finding="impacting period-1 orbits have λ₁ < 0 (stable)", holds="no", conditions=""),
        dict(claim="Damping influences the response (quantified)", paper_says="influences are given quantitatively",
             finding="the paper gives no numbers to compare", holds="n/a", conditions="at 1500 rpm"),
    ]
    (res / "claims.json").write_text(json.dumps(claims, indent=1, ensure_ascii=False), encoding="utf-8")

    # provenance.json and config.resolved.yaml as gearstudy.stages.pair.stage_report writes them
    prov = dict(
        git_commit="71caf0a0123456789abcdef0123456789abcdef0", git_dirty=True,
        packages={"gearstudy": "0.1.0", "numpy": "2.1.0", "scipy": "1.14.1", "numba": "0.60.0",
                  "pandas": "2.2.3", "matplotlib": "3.9.2", "nolds": "0.6.2", "snakemake": "9.1.0",
                  "weasyprint": None},
        config_sha256="3f" * 32, platform="Linux-6.1.0-x86_64-with-glibc2.36", python="3.11.2",
        cpu_count=16, numba_threads=None, run_date_utc="2025-01-02 03:04:05 UTC",
        jobs=23, job_time_s=30211.4, wall_time_s=4321.5,
    )
    (res / "provenance.json").write_text(json.dumps(prov, indent=2, sort_keys=True), encoding="utf-8")

    config = dict(
        title=title, params=dict(params or {}), speed_rpm=1500, mesh_damping="always",
        solver=dict(samples_per_period=32, rtol=1e-8, window_periods=64),
        figures=[{"name": slug, "label": label, "backlash_m": b} for label, slug, b in FIG_CASES],
        grid=dict(damping_axis="cm", backlash_m={"from": 0.0, "to": 1e-4, "points": 26},
                  damping={"values": cms.tolist()}, chunk_rows=5),
        speed={"from": 300.0, "to": 3000.0, "points": len(speeds), "chunk": 10},
        bifurcation={k: {"from": float(v[0]), "to": float(v[-1]), "points": len(v)} for k, v in sweeps.items()},
        **(extra_config or {}),
    )
    (res / "config.resolved.yaml").write_text(yaml.safe_dump(config, allow_unicode=True, sort_keys=True),
                                              encoding="utf-8")
    # the pair's sanity panel and resonances, as the pipeline's `sanity` stage writes them
    from gearstudy.stages.pair import stage_sanity

    stage_sanity(config, [res / "sanity.json"])

    if figures:
        figdir = res / "figures"
        figdir.mkdir(exist_ok=True)
        for name in FIGURE_NAMES:
            _placeholder_figure(figdir / name, name, 3 if name.startswith("fig") else 1)
        for name in omit_figures:
            for p in ([figdir / name] if "." in name else [figdir / f"{name}.svg", figdir / f"{name}.png"]):
                p.unlink(missing_ok=True)
    return res


# ------------------------------------------------------------------------------------------
# HTML inspection helpers
# ------------------------------------------------------------------------------------------


class _Collector(HTMLParser):
    """Collects sections (id -> tags/text inside), images, inline svgs, table-cell text."""

    VOID = {"img", "br", "meta", "link", "input", "hr", "col", "source", "wbr"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack = []  # (tag, attrs)
        self.sections = {}  # id -> {"figures": n, "captions": [text], "attrs": {...}}
        self.imgs, self.svgs, self.cells, self.links = [], [], [], []
        self.text = []
        self._caption = None
        self._cell = None
        self._svg_depth = 0
        self._svg_len = 0
        self.title = ""
        self._in_title = False
        self.scripts = 0

    def _open_sections(self):
        return [dict(a)["id"] for t, a in self.stack if t == "section" and "id" in dict(a)]

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "script":
            self.scripts += 1
        if tag == "title":
            self._in_title = True
        if tag == "section" and "id" in a:
            self.sections[a["id"]] = {"figures": 0, "captions": [], "attrs": a}
        if tag == "figure":
            for sid in self._open_sections():
                self.sections[sid]["figures"] += 1
        if tag == "figcaption":
            self._caption = []
        if tag in ("td", "th"):
            self._cell = []
        if tag == "img":
            self.imgs.append(a)
        if tag in ("a", "link") and a.get("href"):
            self.links.append(a["href"])
        if tag == "svg":
            self._svg_depth += 1
        if tag not in self.VOID:
            self.stack.append((tag, attrs))

    def handle_endtag(self, tag):
        if tag == "title":
            self._in_title = False
        if tag == "figcaption" and self._caption is not None:
            text = " ".join("".join(self._caption).split())
            for sid in self._open_sections():
                self.sections[sid]["captions"].append(text)
            self._caption = None
        if tag in ("td", "th") and self._cell is not None:
            self.cells.append(" ".join("".join(self._cell).split()))
            self._cell = None
        if tag == "svg":
            self._svg_depth -= 1
            if self._svg_depth == 0:
                self.svgs.append(self._svg_len)
                self._svg_len = 0
        # pop to the matching tag (tolerant of implicit closes)
        for k in range(len(self.stack) - 1, -1, -1):
            if self.stack[k][0] == tag:
                del self.stack[k:]
                break

    def handle_data(self, data):
        if self.stack and self.stack[-1][0] in ("style", "script"):
            return
        self.text.append(data)
        if self._in_title:
            self.title += data
        if self._caption is not None:
            self._caption.append(data)
        if self._cell is not None:
            self._cell.append(data)
        if self._svg_depth:
            self._svg_len += len(data)


def _parse(html: str) -> _Collector:
    c = _Collector()
    c.feed(html)
    c.close()
    return c


NAN_RE = re.compile(r"\b(nan|none|null|inf)\b", re.IGNORECASE)


# ------------------------------------------------------------------------------------------
# fixtures
# ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A fake results dir (lle_map without SVG -> PNG fallback) and the report built from it."""
    root = tmp_path_factory.mktemp("report")
    res = write_fake_results(root / "results", omit_figures=("lle_map.svg",))
    html_path, pdf_path = report.build_report(res, root / "out" / "report.html", root / "out" / "report.pdf")
    html = html_path.read_text(encoding="utf-8")
    return {"root": root, "res": res, "html_path": html_path, "pdf_path": pdf_path, "html": html,
            "doc": _parse(html)}


# ------------------------------------------------------------------------------------------
# tests
# ------------------------------------------------------------------------------------------


def test_formatting():
    def fmt(*a, **k):  # compare with plain spaces (the report uses no-break spaces)
        return report.fmt_num(*a, **k).replace("\u00a0", " ")

    assert fmt(float("nan")) == "—"
    assert fmt(None) == "—"
    assert fmt(float("inf")) == "—"
    assert fmt(2.0e-5, 3, "µm", 1e6) == "20.0 µm"
    assert fmt(-9.6012) == "−9.60"
    assert fmt(0.254e6, 6, exact=True) == "2.54 × 10⁵"
    assert fmt(3.0e-7, 2) == "3.0 × 10⁻⁷"
    assert fmt(44.355, 6, exact=True) == "44.355"
    assert fmt(1234.6, 3) == "1235"
    assert fmt(-1e-20) == "−1.00 × 10⁻²⁰"
    assert fmt(0.0) == "0" and fmt(-0.0001, 1, sci_low=0) == "−0.0001"
    assert report.fmt_pm(-9.6012, 0.05) == ("−9.601", "0.050")
    assert report.fmt_pm(42.04, 2.5) == ("42.0", "2.5")
    assert report.fmt_pm(float("nan"), 1.0) == ("—", "1.0")
    assert report.fmt_pm(-8.1, float("nan")) == ("−8.10", "—")
    assert report.fmt_pm(-8.419763, 1.4e-4) == ("−8.41976", "0.00014")
    assert report.fmt_pm(-0.00001, 0.5) == ("0.00", "0.50")
    assert report.fmt_duration(4321.5) == "1 h 12 min"
    assert report.fmt_duration(75) == "1 min 15 s"


def test_html_parses_and_has_all_sections(built):
    doc = built["doc"]
    for sid in ("summary", "model", "reproduction", "claims", "maps", "bifurcation", "influence",
                "verification", "provenance", "map-regime", "map-lle", "map-motion", "map-speed",
                "bif-backlash-m", "bif-cm", "bif-speed-rpm"):
        assert sid in doc.sections, sid
    assert doc.scripts == 0
    # every TOC link points at an existing id
    anchors = [h[1:] for h in doc.links if h.startswith("#")]
    assert len(anchors) >= 15
    assert all(a in doc.sections for a in anchors), sorted(set(anchors) - set(doc.sections))


@pytest.mark.parametrize("label, slug, b", FIG_CASES)
def test_figure_case_sections(built, label, slug, b):
    sec = built["doc"].sections[slug]
    assert sec["attrs"].get("data-figure") == label
    assert "figure-case" in sec["attrs"].get("class", "")
    assert sec["figures"] == 1
    (cap,) = sec["captions"]
    for panel in ("(a)", "(b)", "(c)"):
        assert panel in cap
    assert label in cap and f"b = {b * 1e6:g} µm" in cap
    assert "Regime:" in cap and "impacts per mesh period" in cap and "motion:" in cap
    assert re.search(r"λ1 = [−\d.]+ ± [\d.]+ 1/s", cap), cap


def test_figures_embedded_and_nonempty(built):
    doc = built["doc"]
    assert len(doc.imgs) == len(FIGURE_NAMES)
    formats = {}
    for img in doc.imgs:
        src = img.get("src", "")
        m = re.match(r"data:(image/svg\+xml|image/png);base64,(.+)$", src, re.S)
        assert m, src[:60]
        payload = base64.b64decode(m.group(2), validate=True)
        assert len(payload) > 500
        if m.group(1) == "image/png":
            assert payload[:8] == b"\x89PNG\r\n\x1a\n"
        else:
            assert b"<svg" in payload[:2000]
        assert img.get("alt")
        formats[m.group(1)] = formats.get(m.group(1), 0) + 1
    assert formats == {"image/svg+xml": len(FIGURE_NAMES) - 1, "image/png": 1}  # lle_map: PNG fallback
    assert all(n > 0 for n in doc.svgs)  # inline svgs (none expected) would have to be non-empty
    # self-contained: no external references of any kind
    html = built["html"]
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//|file:)""", html)
    assert "<link" not in html and "@import" not in html


def test_no_nan_anywhere(built):
    doc = built["doc"]
    bad = [c for c in doc.cells if NAN_RE.search(c)]
    assert not bad, bad[:5]
    text = " ".join(doc.text)
    assert not NAN_RE.search(text), NAN_RE.search(text)
    assert "—" in doc.cells  # the not-ok cases and the missing Floquet exponent show a dash


def test_title_is_escaped(built):
    html, doc = built["html"], built["doc"]
    assert "<script>" not in html
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in html
    assert doc.title.startswith("<script>alert(1)</script>")  # shown as text


def test_numbers_come_from_the_tables(built):
    """Spot checks: summary grid sizes and a pivot cell match the tables."""
    cases = pd.read_parquet(built["res"] / "cases.parquet")
    nb, nc = cases["backlash_m"].nunique(), cases["cm"].nunique()
    text = " ".join(" ".join(built["doc"].text).split())
    assert f"{nb} × {nc} = {len(cases)} cases" in text
    row = cases[(cases["status"] == "ok")].iloc[7]
    assert report.fmt_num(row["dte_amp_m"], 3, None, 1e6) in built["doc"].cells
    assert "1 h 12 min" in text  # wall time from provenance.json
    assert "8 h 23 min" in text  # summed job time
    n_not_ok = int((cases["status"] != "ok").sum())
    assert f"{n_not_ok} cases not ok" in text


def test_deterministic(built, tmp_path):
    html2, _ = report.build_report(built["res"], tmp_path / "again.html", None)
    assert html2.read_text(encoding="utf-8") == built["html"]


def test_atomic_no_leftovers(built):
    out = built["html_path"].parent
    assert sorted(p.name for p in out.iterdir()) == ["report.html", "report.pdf"]


def test_pdf(built):
    import pypdf  # a test dependency (pyproject's test extra): never skipped
    reader = pypdf.PdfReader(str(built["pdf_path"]))
    assert 8 <= len(reader.pages) <= 40
    assert reader.pages[0].mediabox.width == pytest.approx(595.3, abs=1)  # A4
    texts = [p.extract_text() for p in reader.pages]
    full = " ".join(" ".join(texts).split())
    for label, slug, b in FIG_CASES:
        assert f"{label} (reproduction), b = {b * 1e6:g} µm." in full.replace("𝑏", "b")
    # page numbers in the footer and in the table of contents
    assert re.search(rf"\b2 / {len(reader.pages)}\b", " ".join(texts[1].split()))
    toc = " ".join(texts[0].split())
    assert re.search(r"Numerical verification\W+\d+", toc), toc[-400:]
    assert not NAN_RE.search(full)


def test_missing_figure_and_cli(built, tmp_path, capsys, monkeypatch):
    # the PDF path is covered by test_pdf; a stub keeps this test fast
    monkeypatch.setattr(report.render, "render_pdf", lambda html: b"%PDF-1.7 stub")
    res = tmp_path / "results"
    shutil.copytree(built["res"], res)  # (already without lle_map.svg)
    for name in ("convergence.svg", "convergence.png", "motion_map.svg", "motion_map.png"):
        (res / "figures" / name).unlink()
    out_html, out_pdf = tmp_path / "r.html", tmp_path / "r.pdf"
    assert report.main([str(res), str(out_html), str(out_pdf)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(out_html), str(out_pdf)]
    html = out_html.read_text(encoding="utf-8")
    assert html.count("Figure not available") == 2
    assert out_pdf.read_bytes()[:5] == b"%PDF-"


def test_missing_required_file(tmp_path):
    res = write_fake_results(tmp_path / "results", figures=False)
    (res / "provenance.json").unlink()
    with pytest.raises(FileNotFoundError, match="provenance.json"):
        report.build_report(res, tmp_path / "r.html", None)
    assert not (tmp_path / "r.html").exists()


def _text(html: str) -> str:
    import html as _html

    return _html.unescape(re.sub(r"\s+", " ", re.sub(r"<[^>]+>", "", html))).replace("𝑏", "b")


def test_paper_pair_is_a_reproduction_and_cites_the_title(built):
    from gearstudy.config.study import PAPER

    html = built["html"]
    text = _text(html)
    assert 'id="reproduction"' in html and 'id="figure-cases"' not in html
    assert f"Reproduction of the paper's {PAPER['figures']}" in text
    assert text.count(PAPER["title"]) >= 3  # subtitle, model, claims
    assert "Sanity panel" in text and "to ground through kt1" in text
    assert "Warning — geometry: pinion base radius" in text


def test_other_pair_is_not_called_a_reproduction(tmp_path):
    """A changed parameter makes it another gear pair: no reproduction, the parameter tagged override,
    the claims (still given here) shown as the paper's claims tested on this configuration."""
    res = write_fake_results(tmp_path / "results", title="My own pair", params={"phi": 0.1}, figures=False)
    out, _ = report.build_report(res, tmp_path / "r.html", None)
    html = out.read_text(encoding="utf-8")
    text = _text(html)
    assert 'id="reproduction"' not in html and "reproduction" not in text.lower()
    assert "Figure cases of this configuration: My own pair" in text
    assert "The paper's claims, tested on this configuration" in text
    assert "This is not the paper's gear pair (phi = 0.1 (paper: 0))" in text
    m = re.search(r'<td class="sym"><var>φ</var></td>.*?<span class="src src-(\w+)">', html, re.S)
    assert m and m.group(1) == "override"


def test_sections_switched_off_are_left_out(tmp_path):
    """No grid, speed, sweeps or claims: the report has none of their sections and still renders."""
    res = write_fake_results(tmp_path / "results", title="Figure cases only", figures=False)
    for name in ("cases.parquet", "cases.csv", "speed.parquet", "speed.csv", "claims.json"):
        (res / name).unlink()
    shutil.rmtree(res / "bifurcation")
    out, _ = report.build_report(res, tmp_path / "r.html", None)
    html = out.read_text(encoding="utf-8")
    for sid in ("claims", "maps", "bifurcation", "influence"):
        assert f'id="{sid}"' not in html, sid
    for sid in ("summary", "model", "reproduction", "verification", "provenance"):
        assert f'id="{sid}"' in html, sid


# ---------------------------------------------------------------- issue 13: periodic orbits

def _write_orbit_tables(res: Path):
    """Continuation tables with one fold-free branch per figure backlash and three grazings at 20 µm,
    a small atlas over speed x backlash with the figure values as rows, and literature tables with
    two folds and a basin grid."""
    rows, bifs = [], []
    for run, b in (("fig2", 2e-5), ("fig3", 3.2e-5), ("fig4", 8.8e-5)):
        for w, v in enumerate((np.linspace(88, 163, 20), np.linspace(330, 612, 10))):
            for i, n in enumerate(v):
                rows.append(dict(run=run, window=w, backlash_m=b, branch=w, period=1, point=i, param="speed_rpm",
                                 value=float(n), stable=True, dte_min_m=2e-5, dte_max_m=6e-5, regime="no-impact",
                                 mu_max_abs=0.9))
    for n in (120.225, 122.144, 128.209):
        bifs.append(dict(run="fig2", window=0, backlash_m=2e-5, branch=0, period=1, type="grazing", param="speed_rpm",
                         value=n, tolerance=1e-6, dte_min_m=2e-5, dte_max_m=6e-5, regime="single-sided",
                         mu_max_abs=0.9))
    (res / "continuation").mkdir(exist_ok=True)
    pd.DataFrame(rows).to_parquet(res / "continuation" / "branches.parquet")
    pd.DataFrame(bifs).to_parquet(res / "continuation" / "bifurcations.parquet")
    arows = []
    for b in (0.0, 2e-5, 3.2e-5, 8.8e-5):
        for n in (100.0, 500.0, 1500.0):
            reg = {0.0: "no-impact", 2e-5: "no-impact", 3.2e-5: "single-sided", 8.8e-5: "double-sided"}[b]
            if n == 100.0 and b == 8.8e-5:
                reg = "no-contact"
            arows.append(dict(case_id=f"a{b}{n}", speed_rpm=n, backlash_m=b, status="ok", regime=reg, motion="period-1",
                              period=1, method="shooting", dte_min_m=1e-5, dte_max_m=5e-5, margin_drive_m=1e-5 - b,
                              margin_back_m=1e-5 + b, margin_contact_m=5e-5 - b, lle_per_s=-8.0))
    pd.DataFrame(arows).to_parquet(res / "atlas.parquet")
    lit = res / "literature"
    lit.mkdir(exist_ok=True)
    lrows = [dict(run="literature", window=0, backlash_m=1.6e-3, branch=0, period=1, point=i, param="Omega",
                  value=float(o), stable=not (0.6 < o < 0.7), dte_min_m=1e-3, dte_max_m=2e-3, regime="single-sided",
                  mu_max_abs=0.9, Omega=float(o)) for i, o in enumerate(np.linspace(0.45, 1.3, 30))]
    lrows += [dict(run="literature", window=0, backlash_m=1.6e-3, branch=1, period=1, point=i, param="Omega",
                   value=float(o), stable=True, dte_min_m=1.7e-3, dte_max_m=1.9e-3, regime="no-impact",
                   mu_max_abs=0.9, Omega=float(o)) for i, o in enumerate(np.linspace(0.45, 0.75, 10))]
    pd.DataFrame(lrows).to_parquet(lit / "branches.parquet")
    lb = [dict(run="literature", window=0, backlash_m=1.6e-3, branch=0, period=1, type="fold", param="Omega", value=v,
               tolerance=1e-7, dte_min_m=1e-3, dte_max_m=2e-3, regime="single-sided", mu_max_abs=1.0, Omega=v)
          for v in (0.5853, 0.7314)]
    pd.DataFrame(lb).to_parquet(lit / "bifurcations.parquet")
    x, v = np.meshgrid(np.linspace(-3, 3, 10), np.linspace(-2, 2, 10))
    label = (x.ravel() > 2.0).astype(int)  # 20 of 100 starts reach attractor 1
    pd.DataFrame({"Omega": 0.66, "x": x.ravel(), "x_rate": v.ravel(), "label": label,
                  "attractor_regime": np.where(label == 0, "single-sided", "no-impact"),
                  "attractor_period": 1}).to_parquet(lit / "basins.parquet")


def test_periodic_orbit_section_has_computed_numbers(tmp_path):
    extra = {"continuation": {"speed_rpm": {"band": 0.3}, "backlash_m": "figures"},
             "atlas": {"speed_rpm": {"from": 100.0, "to": 1500.0, "points": 3},
                       "backlash_m": {"from": 0.0, "to": 8.8e-5, "points": 4}, "chunk_rows": 2},
             "literature": {"nondim": {"zeta": 0.05, "load_F": 0.1, "er_over_b": 0.3},
                            "Omega": {"from": 0.5, "to": 2.0, "points": 10}, "portrait_Omega": 1.0,
                            "continuation": {"Omega": {"from": 0.45, "to": 1.3},
                                             "nondim": {"zeta": 0.05, "load_F": 0.1, "er_over_b": 0.1},
                                             "basins": {"Omega": 0.66, "points": 10}}}}
    res = write_fake_results(tmp_path / "results", title="Orbits", figures=False, extra_config=extra)
    _write_orbit_tables(res)
    out, _ = report.build_report(res, tmp_path / "r.html", None)
    html = out.read_text(encoding="utf-8")
    for sid in ("orbits", "orbits-continuation", "orbits-atlas", "orbits-literature"):
        assert f'id="{sid}"' in html, sid
    text = _text(html)
    section = text[text.index("Periodic orbits and bifurcations", text.index("Periodic orbits and bifurcations") + 1):]
    assert "0 folds" in section and "3 grazings (at 120.2, 122.1, 128.2 rpm)" in section
    assert "No fold and no coexistence" in section
    assert "Coexisting stable orbits: none" in section
    # the atlas: Fig. 4 is double-sided, Fig. 3 single-sided, Fig. 2 no-impact at 500 and 1500 rpm;
    # at 100 rpm Fig. 4 is no-contact: three different states, but not the paper's three
    assert "three different regimes occur at 3 of 3 speeds (100–1500 rpm)" in section
    assert "the paper's three (no impact, single-sided, double-sided) at 2 speeds (500–1500 rpm)" in section
    # the literature pair: its two folds, coexistence and the basin fractions from the tables
    assert "Ω = 0.5853, 0.7314" in section
    assert "single-sided impact (period 1) 80 %" in section and "no impact (period 1) 20 %" in section
    assert "Newton shooting on the stroboscopic" in text


if __name__ == "__main__":  # python tests/test_report.py OUTDIR  -> fake results + report
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "report_fixture")
    r = write_fake_results(out / "results")
    for p in report.build_report(r, out / "report.html", out / "report.pdf"):
        print(p)


def test_report_solves_no_eigenproblem_while_rendering(tmp_path, monkeypatch):
    """The sanity panel and the contact resonances come from results/sanity.json (stage `sanity`):
    rendering computes no natural frequency, and without the file the report says which is missing."""
    extra = {"continuation": {"speed_rpm": {"band": 0.3}, "backlash_m": "figures"},
             "literature": {"nondim": {"zeta": 0.05, "load_F": 0.1, "er_over_b": 0.3},
                            "Omega": {"from": 0.5, "to": 2.0, "points": 10}, "portrait_Omega": 1.0,
                            "continuation": {"Omega": {"from": 0.45, "to": 1.3}, "seed_points": 6, "max_period": 2,
                                             "basins": {"Omega": 0.66, "points": 10}}}}
    res = write_fake_results(tmp_path / "results", figures=False, extra_config=extra)
    _write_orbit_tables(res)
    from gearstudy.analysis import sanity
    from gearstudy.gearbox import model

    def forbidden(*args, **kwargs):
        raise AssertionError("eigenvalues computed while rendering")

    monkeypatch.setattr(model, "natural_frequencies_hz", forbidden)
    monkeypatch.setattr(sanity, "sanity_panel", forbidden)
    out, _ = report.build_report(res, tmp_path / "r.html", None)
    text = _text(out.read_text(encoding="utf-8"))
    assert "natural frequencies, teeth in contact" in text and "Continuation around the contact resonances" in text
    (res / "sanity.json").unlink()
    monkeypatch.undo()
    with pytest.raises(FileNotFoundError, match="sanity"):
        report.build_report(res, tmp_path / "r2.html", None)
