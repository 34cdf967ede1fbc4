"""The claims table: built from result files only, loud on missing inputs."""

import numpy as np
import pytest

import granflow
from granflow.claims import GAS_CLAIMS, MissingInput, claims_table, write_claims_csv
from granflow.transitions import gas_transitions

EXPECTED_FAIL = {"collisional_pressure"}  # measured: P^c > P0 above phi = 0.463 (tests/kinetic)


@pytest.fixture(scope="module")
def gas_results(tmp_path_factory):
    root = tmp_path_factory.mktemp("kinetic")
    phi = np.linspace(0.002, 0.6, 300)
    eps = [0.85, 0.9, 0.99, 0.9999]
    paths = {}
    for model in ("dilute_elastic", "sheared_enskog", "maxwell", "bgk"):
        paths[model] = root / f"{model}.nc"
        granflow.sweep(model, phi, eps).to_netcdf(paths[model])
    cases = [("dilute_elastic", "full"), ("sheared_enskog", "total"), ("maxwell", "bare"),
             ("maxwell", "eps_expanded"), ("maxwell", "virial")]
    tr_eps = [0.85, 0.9, 0.95, 0.97, 0.98, 0.985, 0.99, 0.995, 0.9999]
    paths["transitions"] = root / "transitions.nc"
    gas_transitions(cases=cases, eps=tr_eps, n_scan=600).to_netcdf(paths["transitions"])
    return paths


def test_gas_claims_table(gas_results, tmp_path):
    table = claims_table(gas_results, claims=GAS_CLAIMS)
    assert table.sizes["claim"] == 2 * len(GAS_CLAIMS)
    for i in range(table.sizes["claim"]):
        print(f"{table.key.values[i]:>22} {table.convention.values[i]:>10} {table.result.values[i]} "
              f"{table.value.values[i]:.4g}  {table.detail.values[i]}")
    failed = {str(k) for k, r in zip(table.key.values, table.result.values) if r == "FAIL"}
    assert failed == EXPECTED_FAIL
    csv_path = write_claims_csv(table, tmp_path / "claims.csv")
    lines = csv_path.read_text().splitlines()
    assert lines[0].startswith("key,source,statement") and len(lines) == table.sizes["claim"] + 1


def test_missing_input_fails_loudly(gas_results, tmp_path):
    paths = dict(gas_results)
    paths["maxwell"] = tmp_path / "absent.nc"
    with pytest.raises(MissingInput, match="maxwell"):
        claims_table(paths, claims=GAS_CLAIMS)
    del paths["bgk"]
    with pytest.raises(MissingInput, match="bgk"):
        claims_table(paths, claims=GAS_CLAIMS)
