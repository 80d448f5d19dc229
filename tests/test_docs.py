"""Documentation that is generated from code must match the code."""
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
