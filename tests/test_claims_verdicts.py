"""`claims.evaluate` on small hand-built tables whose verdict is known for every claim, and the
report against claims.json rendered from the same inputs (they can never disagree).

The tables are written here, row by row, so the expected verdict of each claim follows from
reading them: e.g. an amplitude that rises with b at both damping levels makes "amplitude
increases" hold and "amplitude decreases" not hold; one level rising and one falling makes both
hold partly.  Verdict vocabulary: yes (holds), partly, no (does not hold), n/a (not decidable).
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gearstudy.analysis import claims

pytestmark = pytest.mark.filterwarnings("ignore:An input array is constant")

CONFIG = {"grid": {"damping_axis": "cm"}, "speed_rpm": 1500.0}
BS = [1e-5, 2e-5, 3e-5, 4e-5]
TITLES = ["Three backlash values give three different states",
          "Response amplitude increases with backlash",
          "Response amplitude decreases with backlash",
          "Larger backlash makes the response less nonlinear; smaller backlash more",
          "Decreasing the backlash controls the nonlinear vibration",
          "Damping influences the response (quantified)",
          "Impacting responses are unstable"]


def _case(b, cm, amp, harm, force, regime="single-sided", lle=1.0, err=0.1, status="ok"):
    return dict(backlash_m=b, cm=cm, status=status, regime=regime, dte_amp_m=amp, harmonic_ratio=harm,
                force_max_N=force, lle_per_s=lle, lle_error_per_s=err, impacts_drive=1.0, impacts_back=0.0)


def _write(tmp: Path, cases, speed, figs):
    paths = {}
    for name, rows in (("cases", cases), ("speed", speed), ("figure_cases", figs)):
        paths[name] = tmp / f"{name}.parquet"
        pd.DataFrame(rows).to_parquet(paths[name])
    return paths


def _figs(*regimes):
    return [dict(figure=f"fig{i + 2}", backlash_m=b, regime=r) for i, (b, r) in enumerate(zip((2e-5, 3.2e-5, 8.8e-5), regimes))]


def _speed(per_speed):
    return [dict(speed_rpm=s, status="ok", regime=r, backlash_m=b)
            for s, regs in per_speed.items() for b, r in zip((2e-5, 3.2e-5, 8.8e-5), regs)]


PAPER3 = ("no-impact", "single-sided", "double-sided")


def _verdicts(tmp_path, cases, speed, figs):
    out = claims.evaluate(CONFIG, **_write(tmp_path, cases, speed, figs))
    assert [c["claim"] for c in out[:7]] == TITLES
    return [c["holds"] for c in out[:7]], out


def test_every_claim_holds(tmp_path):
    # amplitude and peak force rise with b, harmonic ratio falls, at both damping levels;
    # every impacting case has LLE > 0 beyond its error; the three paper states at every speed
    cases = [_case(b, cm, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b) for cm in (500.0, 1000.0) for b in BS]
    verdicts, out = _verdicts(tmp_path, cases, _speed({1000.0: PAPER3, 1500.0: PAPER3}), _figs(*PAPER3))
    assert verdicts == ["yes", "yes", "no", "yes", "yes", "n/a", "yes"]
    assert "0 of 8 impacting grid cases have a negative" in out[6]["finding"]


def test_every_claim_holds_partly(tmp_path):
    # cm = 500 as above; cm = 1000 the other way round; half the impacting cases stable
    cases = [_case(b, 500.0, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b, lle=1.0) for b in BS]
    cases += [_case(b, 1000.0, 1e-4 - b, 0.1 + 1e4 * b, 1e4 - 1e8 * b, lle=-5.0) for b in BS]
    figs = _figs("no-impact", "single-sided", "single-sided")  # the figure cases are not the paper's three
    speed = _speed({1000.0: PAPER3, 1500.0: ("single-sided",) * 3})  # ... but one sampled speed is
    verdicts, _ = _verdicts(tmp_path, cases, speed, figs)
    assert verdicts == ["partly", "partly", "partly", "partly", "partly", "n/a", "partly"]


def test_no_claim_holds(tmp_path):
    # amplitude and force fall with b, harmonic ratio rises; every impacting case stable
    cases = [_case(b, cm, 1e-4 - b, 0.1 + 1e4 * b, 1e4 - 1e8 * b, lle=-8.0, err=0.01) for cm in (500.0, 1000.0) for b in BS]
    figs = _figs(*("single-sided",) * 3)
    verdicts, out = _verdicts(tmp_path, cases, _speed({1000.0: ("single-sided",) * 3}), figs)
    assert verdicts == ["no", "no", "yes", "no", "no", "n/a", "no"]
    assert "8 of 8 impacting grid cases" in out[6]["finding"]


def test_three_distinct_states_that_are_not_the_papers_hold_partly(tmp_path):
    cases = [_case(b, cm, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b) for cm in (500.0, 1000.0) for b in BS]
    speed = _speed({1500.0: ("no-contact", "single-sided", "double-sided")})
    verdicts, _ = _verdicts(tmp_path, cases, speed, _figs("no-contact", "single-sided", "double-sided"))
    assert verdicts[0] == "partly"


def test_stability_claim_is_not_decidable_without_impacting_cases(tmp_path):
    cases = [_case(b, cm, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b, regime="no-impact") for cm in (500.0, 1000.0) for b in BS]
    verdicts, out = _verdicts(tmp_path, cases, _speed({1500.0: PAPER3}), _figs(*PAPER3))
    assert verdicts[6] == "n/a" and "0 of 0" in out[6]["finding"]
    assert verdicts[1:5] == ["yes", "no", "yes", "yes"]


def test_only_ok_cases_count(tmp_path):
    # the falling rows at cm = 1000 failed: only the rising level counts
    cases = [_case(b, 500.0, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b) for b in BS]
    cases += [_case(b, 1000.0, 1e-4 - b, 0.1 + 1e4 * b, 1e4 - 1e8 * b, status="failed", lle=-5.0) for b in BS]
    verdicts, _ = _verdicts(tmp_path, cases, _speed({1500.0: PAPER3}), _figs(*PAPER3))
    assert verdicts == ["yes", "yes", "no", "yes", "yes", "n/a", "yes"]


def test_trend_rule_thresholds():
    assert [claims.trend_of(r) for r in (-1.0, -0.81, -0.8, 0.0, 0.8, 0.81, 1.0)] == \
        ["decreases", "decreases", "none", "none", "none", "increases", "increases"]


def test_trend_claims_are_not_decidable_without_ok_cases(tmp_path):
    cases = [_case(b, cm, 1e-5 + b, 1.0 - 1e4 * b, 1e3 + 1e8 * b, status="failed") for cm in (500.0, 1000.0) for b in BS]
    verdicts, _ = _verdicts(tmp_path, cases, _speed({1500.0: PAPER3}), _figs(*PAPER3))
    assert verdicts[1:5] == ["n/a"] * 4


# ------------------------------------------------------------ report vs claims.json
LABELS = {"yes": "holds", "no": "does not hold", "partly": "holds partly", "n/a": "not decidable"}


def test_report_verdicts_equal_claims_json(tmp_path):
    """claims.json from claims.evaluate on the results' own tables, then the report from that
    directory: every claim row shows its claims.json verdict, in order, and the tallies agree."""
    import html as _html

    import yaml
    from test_report import write_fake_results

    from gearstudy import report

    res = write_fake_results(tmp_path / "results")
    cases = pd.read_parquet(res / "cases.parquet")
    if "harmonic_ratio" not in cases:  # the fake grid lacks it: add one that falls with b
        cases["harmonic_ratio"] = 1.0 / (1.0 + 1e5 * cases["backlash_m"])
        cases.to_parquet(res / "cases.parquet")
    config = yaml.safe_load((res / "config.resolved.yaml").read_text(encoding="utf-8"))
    found = claims.evaluate(config, cases=res / "cases.parquet", speed=res / "speed.parquet",
                            figure_cases=res / "figure_cases.parquet")
    assert {c["holds"] for c in found} <= set(LABELS)
    (res / "claims.json").write_text(json.dumps(found, indent=1, ensure_ascii=False), encoding="utf-8")
    html_path, _ = report.build_report(res, tmp_path / "out" / "report.html", None)
    text = html_path.read_text(encoding="utf-8")
    table = text[text.index('<table class="claims">'):]
    table = table[:table.index("</table>")]
    rows = re.findall(r"<tr>(.*?)</tr>", table, flags=re.S)
    shown = []
    for row in rows:
        verdict = re.search(r'class="verdict verdict-[^"]*">(.*?)</span>', row, flags=re.S)
        if verdict:
            cells = [_html.unescape(re.sub(r"<[^>]+>", "", c)).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", row, flags=re.S)]
            shown.append((cells[0], _html.unescape(verdict.group(1)).strip()))
    assert shown == [(_html.unescape(c["claim"]), LABELS[c["holds"]]) for c in found]
    plain = _html.unescape(re.sub(r"\s+", " ", re.sub(r"<[^>]+>", "", text)))
    tally = {k: sum(c["holds"] == k for c in found) for k in LABELS}
    assert f"({tally['yes']} hold, {tally['partly']} partly, {tally['no']} do not" in plain
