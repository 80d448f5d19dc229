"""Documentation that is generated from code must match the code."""
from pathlib import Path

from tailwalker.model.parameters import parameter_table

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_model_parameter_table_is_current():
    text = (DOCS / "model.md").read_text()
    begin, end = "<!-- parameters:begin -->\n", "<!-- parameters:end -->"
    table = text.split(begin, 1)[1].split(end, 1)[0].strip()
    assert table == parameter_table(), "regenerate with: python -m tailwalker.model.parameters"
