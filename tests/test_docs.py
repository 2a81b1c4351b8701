"""The README is the front page and the documentation site is complete: the Quickstart's commands are
the ones CI runs, every config key is described in its schema, and the generated pages carry them."""
import re
from pathlib import Path

import pytest
import yaml

from gearstudy.config import schema_doc

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
CI = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
INSTALL_AND_RUN = 'python3.11 -m venv .venv && . .venv/bin/activate && pip install -e ".[test]" && snakemake --cores 2'
TESTS = '.venv/bin/python -m pytest -q -m "not slow"'
SLOW = ".venv/bin/python -m pytest -q -m slow"


def _bash_blocks(text):
    return [b.strip() for b in re.findall(r"```bash\n(.*?)```", text, flags=re.S)]


def test_readme_is_a_short_front_page():
    assert len(README.splitlines()) <= 150


def test_quickstart_is_two_commands_and_ci_runs_them():
    quick = README.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    assert _bash_blocks(quick) == [INSTALL_AND_RUN, TESTS]
    assert 'pip install -q -e ".[test]"' in CI and "mkdocs build --strict" in CI
    steps = [line for line in CI.splitlines() if line.strip() and not line.startswith(("#", "export"))]
    assert steps[-1].strip() == TESTS  # the README's test command is CI's last step
    assert steps[-2].strip() == SLOW  # and the slow checks it leaves out run just before it


def test_readme_links_resolve():
    for target in re.findall(r"\]\(([^)#]+)", README):
        if "://" not in target:
            assert (ROOT / target).exists(), target


def test_every_nav_page_exists_or_is_generated():
    nav = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))["nav"]
    pages = []

    def walk(items):
        for item in items:
            for value in item.values():
                walk(value) if isinstance(value, list) else pages.append(value)
    walk(nav)
    generated = {"index.md", "config_reference.md"}  # mkdocs_hooks.py
    for page in pages:
        assert page in generated or (ROOT / "docs" / page).is_file(), page
    on_disk = {p.relative_to(ROOT / "docs").as_posix() for p in (ROOT / "docs").rglob("*.md")}
    assert on_disk <= set(pages), sorted(on_disk - set(pages))


@pytest.mark.parametrize("name", sorted(schema_doc.SCHEMAS))
def test_every_schema_key_has_a_description(name):
    keys = schema_doc.schema_keys(schema_doc.load_schema(name))
    assert len(keys) > 30
    assert [k.path for k in keys if not k.description] == []


def test_config_reference_lists_every_key_with_its_default():
    page = schema_doc.config_reference_markdown()
    for name in schema_doc.SCHEMAS:
        for key in schema_doc.schema_keys(schema_doc.load_schema(name)):
            assert f"`{key.path}`" in page, key.path
    # a pair study's defaults are config/config.yaml's values
    row = next(line for line in page.splitlines() if line.startswith("| `speed_rpm`"))
    assert "`1500`" in row and "ASSUMPTION" in row
    row = next(line for line in page.splitlines() if line.startswith("| `atlas.chunk_rows`"))
    assert "`26`" in row


def test_the_dimensionless_examples_in_model_md_are_what_the_code_gives():
    """docs/model.md states motions and regimes of the dimensionless pair; they are re-run here (a
    statement about results lives where a test can catch it going stale)."""
    import re

    from gearstudy import simulate
    from gearstudy.gearbox.nondim import from_dimensionless

    text = (ROOT / "docs/model.md").read_text(encoding="utf-8")
    head = re.search(r"<!-- dimensionless-examples: zeta=([\d.]+) F=([\d.]+) eps=([\d.]+) -->(.*?)<!-- /dimensionless",
                     text, re.S)
    zeta, F, eps = (float(head.group(i)) for i in (1, 2, 3))
    rows = re.findall(r"\| ([\d.]+) \| (\S+) \| (\S+) \| (−?[\d.]+)", head.group(4))
    assert len(rows) >= 8
    for omega, motion, regime, lle in rows:
        res = simulate(from_dimensionless(zeta, F, eps, float(omega)))
        assert (res.motion, res.regime) == (motion, regime), omega
        assert res.lle_per_s == pytest.approx(float(lle.replace("−", "-")), rel=0.25 if motion == "chaotic" else 0.01)


def test_the_generated_blocks_of_the_pages_are_committed_and_current():
    """Every page reads complete outside the site: no bare placeholder, and each generated block
    (--help texts, included files, the train file's keys) is what the code gives now."""
    from gearstudy import docblocks

    for page in sorted((ROOT / "docs").rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        heads = re.findall(r"<!-- (cli-help|include-yaml|train-mesh-keys|train-solid-keys)(?::[^>]*)? -->", text)
        ends = sum(text.count(f"<!-- /{name} -->") for name in docblocks.GENERATED)
        assert len(heads) == ends, f"{page.name}: a generated block without its end marker"
    assert docblocks.stale_pages(ROOT) == [], "stale: run python -m gearstudy.docblocks"
    trains = (ROOT / "docs" / "trains.md").read_text(encoding="utf-8")
    for key in ("`geometry`", "`km_harmonics`", "`face_width_mm`", "required, or from `geometry`"):
        assert key in trains
    assert "```yaml\nbodies:" in trains or "```yaml\n#" in trains
