"""The claims table: built from result files only, loud on missing inputs."""

import numpy as np
import pytest

import granflow
from granflow.claims import GAS_CLAIMS, MissingInput, claims_table, write_claims_csv
from granflow.transitions import gas_transitions

GAS_PHI = np.linspace(0.002, 0.6, 300)


@pytest.fixture(scope="module")
def gas_results(tmp_path_factory):
    root = tmp_path_factory.mktemp("kinetic")
    phi = GAS_PHI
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
    assert set(table.result.values) <= {"PASS", "FAIL"}
    # whether a paper statement holds is the table's output, not locked in here; the one verdict with a
    # closed form: P^c < P0 on the whole grid iff the collisional trace coefficient is negative there
    from granflow.kinetic.sheared_enskog import coefficients

    lowers = bool(np.all(coefficients(GAS_PHI).trace_c2 < 0))
    verdicts = {(str(k), str(c)): str(r) for k, c, r in zip(table.key.values, table.convention.values, table.result.values)}
    for convention in ("paper", "consistent"):
        assert verdicts[("collisional_pressure", convention)] == ("PASS" if lowers else "FAIL")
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


# --- master-curve, Pe_E and switch-setting claims, on synthetic result files ----------------------
import xarray as xr  # noqa: E402

from granflow.analysis.master_curve import master_curve_dataset  # noqa: E402
from granflow.analysis.liquid_gas import liquid_gas_transition  # noqa: E402
from granflow.claims import ANALYSIS_CLAIMS, GITT_CLAIMS, setting_claims  # noqa: E402


def _flow(phi, x0_of_phi, ratios=np.geomspace(1e-4, 1, 9)):
    """Friction curves following eqMupe exactly with x0 = Pe0/Pe_max per phi."""
    pe_max = 0.1 * (1 + np.asarray(phi))
    pe = pe_max[:, None] * ratios[None, :]
    x0 = np.asarray([x0_of_phi(p) for p in phi])
    mu = 0.5 / (1 + (x0 * pe_max)[:, None] / pe)
    ds = xr.Dataset({"pe": (("phi", "ratio"), pe), "mu": (("phi", "ratio"), mu),
                     "pe_max": ("phi", pe_max), "mu_max": ("phi", mu[:, -1])},
                    coords={"phi": np.asarray(phi), "ratio": ratios})
    out = master_curve_dataset(ds)
    out.attrs.update(switch_kappa=1.0, switch_pressure_sign=1)
    return out


def test_master_curve_claims_on_exact_and_broken_collapses(tmp_path):
    phi85 = np.array([0.05, 0.1, 0.2, 0.3, 0.35, 0.45, 0.55])
    good = _flow(phi85, lambda p: 0.02 if 0.1 <= p <= 0.35 else 0.5)  # collapses on [0.10, 0.35] only
    phi99 = np.array([0.01, 0.05, 0.1, 0.2, 0.3, 0.4])
    gas = _flow(phi99, lambda p: 0.3 if p in (0.01, 0.4) else 0.02)
    paths = {"master_curve_085": tmp_path / "m85.nc", "master_curve_099": tmp_path / "m99.nc"}
    good.to_netcdf(paths["master_curve_085"])
    gas.to_netcdf(paths["master_curve_099"])
    claims = [c for c in ANALYSIS_CLAIMS if c.key.startswith(("master_", "mu_increasing"))]
    table = claims_table(paths, claims=claims)
    result = dict(zip(table.key.values, table.result.values))
    assert result == {"master_collapse_085": "PASS", "master_collapse_099": "PASS",
                      "mu_increasing_085": "PASS", "mu_increasing_099": "PASS"}
    assert set(table.setting.values) == {"kappa=1.0, pressure_sign=1"}
    assert good.attrs["collapse_phi_min"] == 0.1 and good.attrs["collapse_phi_max"] == 0.35
    # every curve collapsing: the 0.99 ends are no longer worse -> FAIL
    _flow(phi99, lambda p: 0.02).to_netcdf(paths["master_curve_099"])
    table = claims_table(paths, claims=claims)
    assert dict(zip(table.key.values, table.result.values))["master_collapse_099"] == "FAIL"


def test_pe_e_claim_and_setting_claims(gas_results, tmp_path):
    table = claims_table(gas_results, claims=[c for c in ANALYSIS_CLAIMS if c.key == "pe_e_between"])
    assert table.sizes["claim"] == 2 and set(table.convention.values) == {"paper", "consistent"}
    assert np.all((table.value.values >= 0) & (table.value.values <= 1))
    phi = np.array([0.3, 0.4, 0.5, 0.55])
    paths = {}
    bagnold = {}
    for name, mu in (("setting_a", 1 - (phi - 0.41) ** 2), ("setting_b", phi)):
        paths[name] = tmp_path / f"{name}.nc"
        sign = -1 if name == "setting_a" else 1
        bagnold[name] = xr.Dataset({"mu": (("eps", "phi"), mu[None]), "pe_max": (("eps", "phi"), np.ones((1, 4))),
                                    "converged": (("eps", "phi"), np.ones((1, 4), bool))},
                                   coords={"eps": [0.85], "phi": phi},
                                   attrs={"switch_pressure_sign": sign, "gitt_switches": f'{{"pressure_sign": {sign}}}',
                                          "gitt_accuracy": "{}"})
        bagnold[name].to_netcdf(paths[name])
    paths["liquid_gas"] = tmp_path / "transitions_liquid_gas.nc"
    liquid_gas_transition(bagnold).to_netcdf(paths["liquid_gas"])
    table = claims_table(paths, claims=setting_claims(["setting_a", "setting_b"]))
    assert list(table.key.values) == ["gitt_mu_max_085[a]", "gitt_mu_max_085[b]"]
    assert list(table.result.values) == ["PASS", "FAIL"]  # b: still rising at the edge
    assert list(table.setting.values) == ["pressure_sign=-1", "pressure_sign=1"]
    with pytest.raises(MissingInput, match="master_curve_085"):
        claims_table(paths, claims=ANALYSIS_CLAIMS + GITT_CLAIMS)


def test_failed_bagnold_points_are_skipped_and_named(tmp_path):
    # the maximum of mu at 0.42 is interior once the failed edge point (NaN, status kept) is skipped
    phi = np.array([0.3, 0.36, 0.42, 0.48, 0.54, 0.58])
    mu = 1 - (phi - 0.42) ** 2
    mu[-1] = np.nan
    status = np.array(["converged"] * 5 + ["not_bracketed"])
    path = tmp_path / "bag.nc"
    bag = xr.Dataset({"mu": (("eps", "phi"), mu[None]), "pe_max": (("eps", "phi"), np.where(np.isnan(mu), np.nan, 1.0)[None]),
                      "status": (("eps", "phi"), status[None]), "converged": (("eps", "phi"), np.isfinite(mu)[None])},
                     coords={"eps": [0.85], "phi": phi}, attrs={"switch_kappa": 1.0})
    bag.to_netcdf(path)
    liquid_gas_transition({"bagnold/full_eps0.85": bag}).to_netcdf(tmp_path / "lg.nc")
    table = claims_table({"bagnold_full_085": path, "liquid_gas": tmp_path / "lg.nc"},
                         claims=[c for c in GITT_CLAIMS if c.key == "gitt_mu_max_085"])
    assert list(table.result.values) == ["PASS"] and float(table.value[0]) == pytest.approx(0.42)
    assert "skipped failed Bagnold points bagnold_full_085: phi=0.58 (not_bracketed)" in str(table.detail.values[0])


def test_mu_increasing_resolves_only_what_the_preset_resolves(tmp_path):
    phi = np.array([0.1, 0.3, 0.55])
    flow = _flow(phi, lambda p: 0.02)
    path = {"master_curve_085": tmp_path / "m85.nc"}
    claim = [c for c in ANALYSIS_CLAIMS if c.key == "mu_increasing_085"]
    mu = flow.mu.values.copy()
    mu[2, 1] = mu[2, 0] * (1 - 3e-3)               # a fall of 3e-3 at the lowest steps of phi = 0.55

    def verdict(preset):
        out = flow.assign(mu=(flow.mu.dims, mu))
        out.attrs["accuracy_preset"] = preset
        out.to_netcdf(path["master_curve_085"])
        row = claims_table(path, claims=claim)
        return str(row.result.values[0]), str(row.detail.values[0])

    assert verdict("standard")[0] == "PASS"          # below the 1 % the standard preset resolves
    result, detail = verdict("precise")               # beyond the 0.1 % of precise: a real fall
    assert result == "FAIL" and "phi = 0.55" in detail and "3.0e-03" in detail
    assert verdict("standard+overrides")[0] == "FAIL"  # unknown resolution: every fall counts


def test_calibration_rows_are_labelled_judged_by_the_grains_and_left_out_of_the_summary():
    from granflow import claims_summary as cs
    from granflow.claims import CALIBRATION_PREFIX, calibration_claims
    from granflow.claims_grains import judge_with_grains
    from granflow.dem.reference import load as load_grains
    from granflow.studies import calibration

    names = list(calibration.load().calibration.values)
    rows = calibration_claims(names)
    assert len(rows) == 2 * len(names)
    table = claims_table({"calibration": str(calibration.path())}, rows)
    assert all(k.startswith(CALIBRATION_PREFIX) for k in table.key.values)
    for name, setting in zip(np.repeat(names, 2), table.setting.values):
        assert setting.startswith(f"calibration={name} (") and "NOT the reproduction" in setting
    judged = judge_with_grains(table, load_grains(), {})
    assert set(judged.dem_result.values) <= {"PASS", "FAIL"}   # the grains judge every calibration row
    as_rows = [{n: str(judged[n].values[i]) for n in judged.data_vars} for i in range(judged.sizes["claim"])]
    assert cs.summarise(as_rows) == []
