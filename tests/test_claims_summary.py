"""The claims summary of the README and the report, generated from a claims CSV."""

import csv

import pytest

from granflow import claims_summary as cs
from granflow.claims import write_claims_csv
from granflow.cli import main

DEFAULT = "coefficients=fixed, stress_correlator=advected, c_advected=exact, kappa=1.0, pressure_sign=1, chi=clisby_mccoy"
ROWS = [
    # key, source, statement, convention, setting, value, result, detail
    ("lun_minimum", "figLun1/2", "mu_de has a minimum", "paper", "-", 0.2, "PASS", "d"),
    ("lun_minimum", "figLun1/2", "mu_de has a minimum", "consistent", "-", 0.2, "PASS", "d"),
    ("imm_virial", "figIMMMuv1-3", "the virial pressure restores the inversion", "paper", "-", 1.0, "PASS", "d"),
    ("imm_virial", "figIMMMuv1-3", "the virial pressure restores the inversion", "consistent", "-", 0.0, "FAIL", "d"),
    ("gitt_mu_max_085", "figMu85", "mu_GITT has a maximum near 0.40", "-", DEFAULT, 0.58, "FAIL", "d"),
    ("gitt_mu_max_085[switch_pressure_sign]", "figMu85 (switch setting)", "mu_GITT has a maximum near 0.40", "-",
     DEFAULT.replace("pressure_sign=1", "pressure_sign=-1"), 0.58, "FAIL", "d"),
    ("bgk_equals_imm", "BGK paragraph", "BGK reproduces the IMM", "paper", "-", 1e-15, "PASS", "d"),
    ("dilute_limit", "docs/physics.md §R", "dilute limit sqrt(5/8)", "paper", "-", 1.0, "FAIL", "d"),
]


def _write(path, rows=ROWS):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["key", "source", "statement", "convention", "setting", "value", "result", "detail"])
        w.writerows(rows)
    return path


@pytest.mark.parametrize("source,key,expected", [
    ("figLun1/2", "lun_minimum", ("figLun1", "figLun2")),
    ("figIMMMue1-3", "imm", ("figIMMMue1", "figIMMMue2", "figIMMMue3")),
    ("figPeMath text", "pe", ("figPeMath",)),
    ("BGK paragraph", "bgk", ()),
    ("figMu85 (switch setting)", "gitt_mu_max_085[switch_both]", ("switch_both",)),
])
def test_figure_names(source, key, expected):
    assert cs.figure_names(source, key) == expected


def test_summary_verdicts_and_conditions(tmp_path):
    by_key = {s.key: s for s in cs.summarise(cs.read_claims(_write(tmp_path / "claims.csv")))}
    assert by_key["lun_minimum"].status == "holds"
    assert by_key["imm_virial"].status == "depends"
    assert by_key["gitt_mu_max_085"].status == "fails"
    assert by_key["gitt_mu_max_085"].verdicts == (("default switches", False),)
    assert by_key["gitt_mu_max_085[switch_pressure_sign]"].verdicts == (("pressure_sign = -1", False),)
    recon = cs.summarise([{"key": "r", "statement": "s", "source": "figMu85", "convention": "-", "result": "FAIL",
                           "setting": "reconstruction=pressure_trace, pressure_trace=stress_vertex"},
                          {"key": "r", "statement": "s", "source": "figMu85", "convention": "-", "result": "FAIL",
                           "setting": "reconstruction=printed"}])[0]
    assert recon.verdicts == (("reconstruction pressure_trace", False), ("reconstruction printed", False))
    assert cs.markdown([recon]).endswith("| **fails** (reconstruction pressure_trace; reconstruction printed) | - |")


def test_markdown_links_scenes_only_and_counts(tmp_path):
    text = cs.markdown(cs.summarise(cs.read_claims(_write(tmp_path / "claims.csv"))), scenes={"figLun1", "figMu85"})
    assert text.startswith("Of 6 checkable statements of the paper, 2 hold and 3 fail; 1 hold")
    assert "[figLun1](results/figures/figLun1.png), figLun2 |" in text
    assert "| holds (paper convention); **fails** (consistent convention) | - |" in text
    assert "| **fails** (pressure_sign = -1) | - |" in text
    assert "BGK paragraph | holds | - |" in text
    assert "| [docs/physics.md §R](docs/physics.md) | **fails** | - |" in text


def test_replace_between_keeps_the_rest_and_needs_markers():
    begin, end = cs.MARKERS["md"]
    text = f"head\n{begin}\nold\n{end}\ntail\n"
    new = cs.replace_between(text, "NEW", "md")
    assert new == f"head\n{begin}\n\nNEW\n\n{end}\ntail\n"
    assert cs.replace_between(new, "NEW", "md") == new
    with pytest.raises(ValueError):
        cs.replace_between("no markers", "NEW", "md")


def test_cli_writes_readme_and_report_from_a_claims_table(tmp_path, capsys):
    import numpy as np
    import xarray as xr

    names = ("key", "source", "statement", "convention", "setting", "value", "result", "detail")
    cols = list(zip(*ROWS))
    table = xr.Dataset({n: ("claim", np.array(c, dtype=float if n == "value" else str)) for n, c in zip(names, cols)})
    claims = write_claims_csv(table, tmp_path / "claims.csv")
    readme, report = tmp_path / "README.md", tmp_path / "workflow.rst"
    readme.write_text("# title\n\n" + "\n".join(cs.MARKERS["md"]) + "\n\nrest\n")
    report.write_text("Intro.\n\n" + "\n".join(cs.MARKERS["rst"]) + "\n")
    argv = ["claims-table", "--claims", str(claims), "--config", str(tmp_path / "none.yaml"), "--write",
            "--readme", str(readme), "--report", str(report)]
    assert main(argv) == 0
    assert "| **fails** (pressure_sign = -1) |" in readme.read_text() and readme.read_text().endswith("rest\n")
    rst = report.read_text()
    assert ".. list-table::" in rst and "     - **fails** (pressure_sign = -1)" in rst
    assert main(["claims-table", "--claims", str(tmp_path / "missing.csv")]) == 2
