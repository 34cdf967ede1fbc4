"""The generated accuracy tables (granflow.accuracy.tables, granflow.accuracy.knob_tables): made from the
versioned summaries, current in README.md and docs/numerics.md, and each preset within the error it states."""

import ast
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from granflow.accuracy import knob_tables
from granflow.accuracy.tables import MARKERS, SUMMARY_MARKERS, build, load, markdown, summary, write
from granflow.presets import PRESETS, STATED_ERROR, record, resolve

REPO = Path(__file__).resolve().parents[1]


def _run(names=("draft", "standard", "standard_fixed_n")):
    """A synthetic accuracy_presets result (errors over regime, phi, eps) and the reference run."""
    rng = np.random.default_rng(1)
    dims = ("name", "regime", "phi", "eps")
    shape = (len(names), 2, 3, 2)
    settings = {n: resolve(n) for n in names if n in PRESETS}
    settings["standard_fixed_n"] = resolve("standard", {"points_per_quality": None})
    presets = xr.Dataset({"wall_time": (dims, rng.uniform(0.1, 1.0, shape))}, coords={"name": list(names)},
                         attrs={"settings": repr(settings), "creation_time": "2026-12-22T05:00:00Z", "git_commit": "abc" * 8})
    for obs in ("mu", "pressure", "pe_max"):
        presets[f"max_error_{obs}"] = ("name", rng.uniform(1e-4, 1e-2, len(names)))
    presets["total_wall_time"] = presets.wall_time.sum(["regime", "phi", "eps"])
    presets["peak_memory"] = ("name", np.full(len(names), 5e7))
    reference = xr.Dataset({"wall_time": (dims[1:], np.full(shape[1:], 2.0)), "peak_memory": ((), 2e8)},
                           attrs=record("reference", resolve("reference")))
    return presets, reference


def test_the_summary_adds_the_reference_at_zero_error_and_its_own_time():
    presets, reference = _run()
    ds = build(presets, reference, note="load 9")
    assert list(ds.name.values) == ["draft", "standard", "standard_fixed_n", "reference"]
    ref = ds.sel(name="reference")
    assert float(ref.max_error_mu) == float(ref.max_error_pe_max) == 0.0 and float(ref.total_wall_time) == 24.0
    np.testing.assert_array_equal(ds.max_error_mu.values[:3], presets.max_error_mu.values)
    assert ds.attrs["machine"] == "load 9" and ds.attrs["measured_commit"] == "abc" * 8
    table = markdown(ds)
    assert "| `standard_fixed_n` | points_per_quality = none |" in table and "| `draft` | - |" in table
    assert "| `reference` | - | 0 | 0 | 0 | 24.0 s |" in table and table.splitlines()[-1].endswith("| 200 |") and "load 9" in table
    standard = float(ds.sel(name="standard").total_wall_time)
    assert f"| {24.0 / standard:.2f} |" in table
    assert "standard_fixed_n" not in summary(ds) and "| `reference` | 0 | 0 | 0 |" in summary(ds)


def test_write_replaces_only_the_blocks(tmp_path):
    doc, readme = tmp_path / "numerics.md", tmp_path / "README.md"
    doc.write_text(f"intro\n{MARKERS[0]}\nold\n{MARKERS[1]}\noutro\n")
    readme.write_text(f"top\n{SUMMARY_MARKERS[0]}\nold\n{SUMMARY_MARKERS[1]}\nend\n")
    ds = build(*_run())
    write(doc, readme, ds)
    assert doc.read_text() == f"intro\n{MARKERS[0]}\n\n{markdown(ds)}\n\n{MARKERS[1]}\noutro\n"
    assert readme.read_text() == f"top\n{SUMMARY_MARKERS[0]}\n\n{summary(ds)}\n\n{SUMMARY_MARKERS[1]}\nend\n"
    doc.write_text("no markers")
    with pytest.raises(ValueError, match="markers .* in .*numerics.md"):
        write(doc, None, ds)


def test_the_blocks_of_the_docs_are_current():
    """README.md and docs/numerics.md hold what `python -m granflow.accuracy tables --write` writes."""
    ds = load()
    numerics = (REPO / "docs" / "numerics.md").read_text()
    assert f"{MARKERS[0]}\n\n{markdown(ds)}\n\n{MARKERS[1]}" in numerics
    knobs = knob_tables.MARKERS
    assert f"{knobs[0]}\n\n{knob_tables.markdown(knob_tables.load())}\n\n{knobs[1]}" in numerics
    assert f"{SUMMARY_MARKERS[0]}\n\n{summary(ds)}\n\n{SUMMARY_MARKERS[1]}" in (REPO / "README.md").read_text()


def _study():
    """A synthetic one-knob study: two knobs, the second with one setting fewer (NaN padding)."""
    rng = np.random.default_rng(2)
    dims = ("knob", "setting", "regime", "phi", "eps")
    value = np.array([[64.0, 128.0, 512.0], [1e-4, 1e-7, np.nan]])
    is_ref = np.array([[False, False, True], [False, True, False]])
    error = rng.uniform(1e-4, 1e-2, (2, 3, 2, 3, 2)) * ~is_ref[:, :, None, None, None]
    study = xr.Dataset({"error_mu": (dims, error), "peak_memory": (("knob", "setting"), np.full((2, 3), 4e7))},
                       coords={"knob": ["points_per_block", "pe_max_rtol"], "setting": [0, 1, 2], "phi": [0.01, 0.3, 0.58],
                               "value": (("knob", "setting"), value), "is_reference": (("knob", "setting"), is_ref)},
                       attrs={"creation_time": "2026-12-22T09:00:00Z", "git_commit": "def" * 8})
    for obs in ("mu", "pressure", "pe_max"):
        study[f"max_error_{obs}"] = study.error_mu.max(["regime", "phi", "eps"]) * (0.5 if obs == "pe_max" else 1.0)
    study["total_wall_time"] = (("knob", "setting"), np.array([[10.0, 20.0, 100.0], [60.0, 100.0, np.nan]]))
    return study


def test_the_knob_summary_has_one_row_per_setting_and_the_error_at_each_phi():
    study = _study()
    ds = knob_tables.build(study, xr.Dataset(attrs={"creation_time": "2026-12-22T05:07:05Z"}), note="load 1")
    assert ds.sizes["row"] == 5 and list(ds.knob.values) == ["points_per_block"] * 3 + ["pe_max_rtol"] * 2
    np.testing.assert_array_equal(ds.max_error_mu_by_phi.values[1], study.error_mu.sel(knob="points_per_block", setting=1).max(["regime", "eps"]).values)
    table = knob_tables.markdown(ds)
    assert "| points_per_block | 512 (ref) | 0 | 0 | 0 | 100.0 s | 40 |" in table
    assert "| pe_max_rtol | 0.0001 |" in table and "load 1" in table and "2026-12-22 05:07 UTC" in table
    assert table.count("| points_per_block |") == 3 + 2  # the reference has no row of errors per phi
    assert "| knob | value | φ = 0.01 | φ = 0.3 | φ = 0.58 |" in table


def test_each_preset_keeps_the_error_it_states():
    """The measured largest error of mu, P and Pe_max of every preset is within STATED_ERROR, and the
    summary was measured with the presets' knobs of today."""
    ds = load()
    settings = ast.literal_eval(ds.attrs["settings"])
    for name in PRESETS:
        assert settings[name] == resolve(name), f"{name} changed since the run: rerun the accuracy presets"
        worst = max(float(ds.sel(name=name)[v]) for v in ("max_error_mu", "max_error_pressure", "max_error_pe_max"))
        assert worst <= STATED_ERROR[name], (name, worst)
