"""Documentation that is generated from code must match the code."""
import re
from pathlib import Path

from tailwalker.model.parameters import parameter_table

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_model_parameter_table_is_current():
    text = (DOCS / "model.md").read_text()
    begin, end = "<!-- parameters:begin -->\n", "<!-- parameters:end -->"
    table = text.split(begin, 1)[1].split(end, 1)[0].strip()
    assert table == parameter_table(), "regenerate with: python -m tailwalker.model.parameters"


def test_the_readme_gives_the_quick_presets_time_as_its_help_does():
    from tailwalker.studies import reproduce

    readme = (DOCS.parent / "README.md").read_text()
    assert f"({reproduce.QUICK_TIME})" in readme
    assert reproduce.QUICK_TIME in " ".join(reproduce.__doc__.split())


def _local_links(page: Path) -> list[str]:
    """The relative targets of a markdown page's links and images (no URLs, no anchors)."""
    targets = re.findall(r"\]\(([^)\s]+)\)", page.read_text())
    return [t.split("#", 1)[0] for t in targets if "://" not in t and not t.startswith("#")]


def test_every_link_of_the_readme_the_docs_and_the_committed_reports_resolves():
    """A committed run keeps a subset of its folder (no animation, no series): its report, the
    README and docs/ may only link to files that are in the repository."""
    pages = [DOCS.parent / "README.md", *sorted(DOCS.glob("*.md")), *sorted(DOCS.glob("figures/**/*.md"))]
    missing = [f"{p.relative_to(DOCS.parent)} -> {t}" for p in pages for t in _local_links(p)
               if t and not (p.parent / t).exists()]
    assert not missing, missing


README = DOCS.parent / "README.md"


def test_the_readme_keeps_the_commands_ci_runs():
    text = README.read_text()
    assert ('python3 -m venv .venv && . .venv/bin/activate && pip install -e ".[test]" && python -m pytest -q'
            in text)
    assert ("python3 -m venv .venv && . .venv/bin/activate && pip install -e . && "
            "tailwalker reproduce --quick --out runs/quick") in text


def test_the_readme_is_a_five_minute_read_that_links_the_command_reference():
    text = " ".join(README.read_text().split())
    assert len(text.split()) <= 1200, len(text.split())
    assert "](docs/commands.md" in text and "design card" not in text
    assert "Berenguer and Monasterio-Huelin" in text
    assert "Evolution of Neuro-Controllers for Trajectory Planning Applied to a Bipedal Walking Robot with a Tail" in text
    assert "--engine exudyn|mujoco" in text and 'pip install -e ".[mujoco]"' in text


def test_the_command_reference_lists_the_signed_forward_progress():
    text = (DOCS / "commands.md").read_text()
    rows = {line.split("|")[1].strip() + " " + line.split("|")[2].strip(): line
            for line in text.splitlines() if line.startswith("| ") and line.count("|") >= 4}
    assert "`forward_m`" in rows["simulate `summary.json`"] and "`forward_m`" in rows["trial `summary.json`"]
    for command in ("simulate", "trial", "evolve", "study", "report", "reproduce", "fmu export"):
        assert f"tailwalker {command}" in text, command


def test_the_licence_is_the_one_pyproject_names():
    import tomllib

    licence = (DOCS.parent / "LICENSE").read_text()
    assert tomllib.loads((DOCS.parent / "pyproject.toml").read_text())["project"]["license"]["text"] == "MIT"
    assert licence.startswith("MIT License") and "Copyright (c) 2026 the tailwalker authors" in licence
