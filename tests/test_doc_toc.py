"""Every doc over 150 lines opens with a current table of contents (tools/doc_toc.py)."""

import importlib.util
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("doc_toc", REPO / "tools" / "doc_toc.py")
doc_toc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(doc_toc)


def test_anchors_are_githubs():
    assert doc_toc.anchor("4. Accuracy presets and measured errors") == "4-accuracy-presets-and-measured-errors"
    assert doc_toc.anchor("Timings (2 cores, `snakemake -j2`)") == "timings-2-cores-snakemake--j2"


def test_a_new_section_makes_the_block_stale_until_rewritten():
    text = "# T\n\nintro\n\n## One\n\ntext\n"
    new = doc_toc.with_toc(text)
    assert new.index(doc_toc.MARKERS[0]) < new.index("## One") and "- [One](#one)" in new
    assert doc_toc.with_toc(new) == new
    grown = new + "\n## Two\n"
    assert doc_toc.with_toc(grown) != grown and "- [Two](#two)" in doc_toc.with_toc(grown)


def test_every_long_doc_has_a_current_table_of_contents():
    """Run `python tools/doc_toc.py --write` after adding or renaming a section."""
    assert doc_toc.main([]) == 0
