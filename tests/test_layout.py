"""The results layout (gearstudy.config.layout): one place for the paths of the rules, the benchmark list
and the report inputs; no path built twice; every figure in one figures job."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import yaml

from gearstudy.config import study as cfgmod
from gearstudy.config.layout import FIGURE_GROUPS, Layout, figure_group
from gearstudy.report.load import ReportInputs

ROOT = Path(__file__).resolve().parents[1]


def _merged(name=None):
    def update(a, b):
        for k, v in b.items():
            a[k] = update(a.get(k) or {}, v) if isinstance(v, dict) and isinstance(a.get(k), dict) else v
        return a

    out = cfgmod.load_config(ROOT / "config/config.yaml")
    if name:
        extra = cfgmod.load_config(ROOT / "config" / name)
        if extra.get("train"):  # a train study is complete, not merged over config.yaml
            out = extra
            out["train_spec"] = cfgmod.read_train_file(ROOT / out["train"]) if not Path(out["train"]).is_absolute() \
                else cfgmod.read_train_file(out["train"])
        else:
            out = update(out, extra)
    return cfgmod.normalize_numbers(out)


STUDIES = [None] + sorted(p.name for p in (ROOT / "config").glob("*.yaml") if p.name != "config.yaml")


def _all_paths(layout: Layout) -> list[str]:
    paths = [p for v in layout.report_inputs(every=True).values() for p in v] + layout.benchmarks()
    paths += [p for group in layout.figure_groups() for ps in layout.figure_outputs(group).values() for p in ps]
    return paths


@pytest.mark.parametrize("study", STUDIES)
def test_no_path_repeats_a_folder(study):
    """results/literature/literature/… was a path built twice: the literature study now has its own
    directory, and no layout path names one folder twice in a row."""
    try:
        config = _merged(study)
    except FileNotFoundError:
        pytest.skip(f"{study}: its train file is not in the checkout")
    for path in _all_paths(Layout(config)):
        parts = Path(path).parts
        assert all(a != b for a, b in zip(parts, parts[1:])), path


@pytest.mark.parametrize("study", STUDIES)
def test_every_figure_is_in_exactly_one_figures_job(study):
    try:
        config = _merged(study)
    except FileNotFoundError:
        pytest.skip(f"{study}: its train file is not in the checkout")
    layout = Layout(config)
    registry = cfgmod.figure_registry(config)
    groups = layout.figure_groups()
    names = [n for g in groups.values() for n in g]
    assert sorted(names) == sorted(registry) and len(names) == len(set(names))
    for name, spec in registry.items():
        assert name in groups[figure_group(spec["kind"])]
    assert set(groups) <= set(FIGURE_GROUPS)
    # a job's inputs are report inputs (by name) that the study has
    for g in groups:
        assert set(layout.figure_inputs(g)) <= set(layout.report_inputs())


def test_report_inputs_are_the_fields_of_ReportInputs():
    from gearstudy.config.layout import ARRAY_KINDS

    layout = Layout(_merged())
    fields = {f.name for f in dataclasses.fields(ReportInputs)}
    assert set(layout.report_inputs()) - set(ARRAY_KINDS) <= fields
    named = {k: v for k, v in layout.report_inputs().items() if v}
    files = ReportInputs.from_named(named)
    assert files.branches == Path(layout.orbit_tables("continuation")["branches"]["parquet"])
    assert files.bifurcations == Path(layout.orbit_tables("continuation")["bifurcations"]["parquet"])
    assert files.sanity == Path(layout.sanity)
    assert len(files.arrays) == len(ARRAY_KINDS) * len(layout.figure_names)
    with pytest.raises(ValueError, match="unknown report inputs"):
        ReportInputs.from_named({**named, "bogus": ["x"]})


def test_benchmarks_name_every_upstream_job_once():
    layout = Layout(_merged())
    jobs = layout.upstream_jobs()
    assert len(jobs) == len(set(jobs))
    assert {"numba_warm", "tables", "claims", "sanity", "continuation_tables", "atlas"} <= set(jobs)
    assert {f"figures_{g}" for g in layout.figure_groups()} <= set(jobs)
    assert all(b.startswith("logs/benchmarks/") and b.endswith(".tsv") for b in layout.benchmarks())


def test_rules_take_their_paths_from_the_layout():
    """The rule files build no results path of their own (the envelope rules, another study's, aside)."""
    for smk in ("simulate", "orbits", "analyse", "figures", "report"):
        text = (ROOT / "workflow/rules" / f"{smk}.smk").read_text(encoding="utf-8")
        assert 'f"{R}/' not in text and 'f"{L}/' not in text, smk


def test_from_results_dir_reads_the_layout_of_the_resolved_config(tmp_path):
    config = _merged()
    layout = Layout(config, results=str(tmp_path))
    for key in ("figure_cases", "provenance", "sanity", "cases", "branches", "bifurcations"):
        for p in layout.report_inputs()[key]:
            Path(p).parent.mkdir(parents=True, exist_ok=True)
            Path(p).write_text("x")
    Path(layout.resolved_config).write_text(yaml.safe_dump(config))
    Path(layout.sanity).write_text('{"resonance_speeds_rpm": [125.5, 471.1]}')
    Path(layout.figure("fig2", "png")).parent.mkdir(parents=True, exist_ok=True)
    Path(layout.figure("fig2", "png")).write_text("x")
    files = ReportInputs.from_results_dir(tmp_path)
    assert files.cases == tmp_path / "cases.parquet" and files.speed is None and files.claims is None
    assert files.branches == tmp_path / "continuation/branches.parquet"
    assert files.sanity == tmp_path / "sanity.json"
    assert files.figures == (tmp_path / "figures/fig2.png",)
