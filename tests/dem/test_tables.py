"""The generated DEM tables of docs/dem.md: made from the reference file, and the markers respected."""

import pytest

from granflow.dem.reference import load
from granflow.dem.tables import MARKERS, SUMMARY_MARKERS, liquid_power_balance, markdown, summary, write


def test_tables_hold_every_valid_state_and_the_size_study():
    ref = load()
    text = markdown(ref)
    for eps in ref["eps"].values:
        assert f"**eps = {float(eps):g}**" in text
    rows = [line for line in text.splitlines() if line.startswith("| ") and " ± " in line]
    assert len(rows) >= int(ref["mu"].notnull().sum())
    assert "**Size study**" in text and "N -> inf" in text
    mean, err, count = liquid_power_balance(ref)
    assert count > 0 and abs(mean - 1.0) < 0.05 and err > 0


def test_write_replaces_only_the_blocks(tmp_path):
    doc, readme = tmp_path / "dem.md", tmp_path / "README.md"
    doc.write_text(f"intro\n{MARKERS[0]}\nold\n{MARKERS[1]}\noutro\n")
    readme.write_text(f"top\n{SUMMARY_MARKERS[0]}\nold\n{SUMMARY_MARKERS[1]}\nend\n")
    write(doc, readme=readme)
    text = doc.read_text()
    assert text.startswith("intro\n") and text.endswith("outro\n") and "old" not in text and "**eps = 0.85**" in text
    assert summary(load()) in readme.read_text() and readme.read_text().endswith("end\n")
    doc.write_text("no markers")
    with pytest.raises(ValueError, match="markers"):
        write(doc)


def test_the_generated_dem_blocks_of_the_docs_are_current():
    """docs/dem.md and README.md hold what `python -m granflow dem-tables --write` makes of the versioned files."""
    from pathlib import Path

    from granflow.analysis import grain_flow_tables
    from granflow.dem.reference import load, load_flow

    root = Path(__file__).resolve().parents[2]
    doc, readme = (root / "docs" / "dem.md").read_text(), (root / "README.md").read_text()
    assert markdown(load()).strip() in doc
    assert summary(load()).strip() in readme
    assert grain_flow_tables.markdown(load_flow()).strip() in doc
