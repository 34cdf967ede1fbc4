"""One state on 1 and on 2 MPI ranks (LAMMPS domain decomposition, launched with mpiexec): the same state
within errors, written once by rank 0."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granflow.io import read_dataset

PROTOCOL = {"box": 7.0, "kn": 4.0e5, "transient_strain": 3.0, "sample_strain": 9.0, "max_extensions": 0,
            "start_temperature": 0.6, "compress_time": 3.0, "seed": 11}


def _mpiexec():
    found = shutil.which("mpiexec", path=str(Path(sys.executable).parent)) or shutil.which("mpiexec")
    if found is None:
        pytest.fail("mpiexec (from the mpich wheel of the dem extra) is not on PATH")
    return found


@pytest.fixture(scope="module")
def states(tmp_path_factory):
    out = {}
    for ranks in (1, 2):
        path = tmp_path_factory.mktemp(f"ranks{ranks}") / "state.nc"
        subprocess.run([_mpiexec(), "-n", str(ranks), sys.executable, "-m", "granflow.dem.run_state", "--phi", "0.4",
                        "--eps", "0.85", "--protocol", json.dumps(PROTOCOL), "--output", str(path),
                        "--log", str(path.with_suffix(".log"))], check=True, timeout=600)
        out[ranks] = read_dataset(path)
    return out


def test_two_ranks_give_the_same_state_within_errors(states):
    one, two = (states[r].squeeze(("eps", "phi")) for r in (1, 2))
    assert int(one["ranks"]) == 1 and int(two["ranks"]) == 2
    assert int(one["n_particles"]) == int(two["n_particles"])
    for name in ("mu", "pe", "temperature", "pressure"):
        a, b = float(one[name]), float(two[name])
        err = float(np.hypot(one[f"{name}_err"], two[f"{name}_err"]))
        assert abs(a - b) < 3.0 * err, f"{name}: {a:.4f} (1 rank) vs {b:.4f} (2 ranks), combined error {err:.4f}"
    assert one.attrs["protocol_box"] == 7.0 and "git_commit" in two.attrs
