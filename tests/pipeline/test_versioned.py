"""Parse-time reads of a versioned file's job settings (granflow.pipeline.versioned)."""

import numpy as np
import xarray as xr

from granflow.io import write_dataset
from granflow.pipeline.versioned import computed_at, job_settings


def test_a_file_matches_only_the_settings_it_was_computed_at(tmp_path):
    path = tmp_path / "stored.nc"
    job = {"phi": [0.05, 0.35], "eps": [0.85], "accuracy": {"preset": "standard", "h0": 1e-3}, "names": ["a"]}
    write_dataset(xr.Dataset({"mu": ("phi", np.array([0.1, 0.2]), {"units": "1", "long_name": "mu"})}), path, config=job)
    assert job_settings(path)["accuracy"] == job["accuracy"]
    assert computed_at(path, job, ("phi", "eps", "accuracy"))
    assert not computed_at(path, {**job, "accuracy": {"preset": "draft", "h0": 1e-3}}, ("phi", "eps", "accuracy"))
    assert not computed_at(path, {**job, "phi": [0.05, 0.36]}, ("phi",))
    assert job_settings(tmp_path / "absent.nc") is None and not computed_at(tmp_path / "absent.nc", job, ("phi",))
