"""Snakemake adapter: the claims table results/claims.csv and results/claims.nc from the result files."""

import json

import xarray as xr

from granflow.claims import (ANALYSIS_CLAIMS, GAS_CLAIMS, GITT_CLAIMS, calibration_claims, claims_table,
                             reconstruction_claims, setting_claims, write_claims_csv)
from granflow.analysis.grain_master_curve import grain_master_curve
from granflow.claims_grains import judge_with_grains
from granflow.dem.reference import load as load_grains
from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

log = configure_logging(snakemake.log[0], "claims")  # noqa: F821 (injected by Snakemake)
check_inputs(snakemake.input)  # noqa: F821 (a corrupt input is named and moved aside: the next run rebuilds it)
paths = dict(snakemake.input.items())  # noqa: F821
calibrations = list(snakemake.params.calibrations)  # noqa: F821
if calibrations:  # the versioned calibration map (not a rule input: `all` must not run the fits)
    from granflow.studies.calibration import path as calibration_path

    paths["calibration"] = str(calibration_path())
claims = (GAS_CLAIMS + GITT_CLAIMS + ANALYSIS_CLAIMS + setting_claims(snakemake.params.settings)  # noqa: F821
          + reconstruction_claims(snakemake.params.reconstructions) + calibration_claims(calibrations))  # noqa: F821
table = claims_table(paths, claims, conventions=tuple(snakemake.params.conventions))  # noqa: F821 (raises MissingInput)
grain_master = {eps: grain_master_curve(eps) for eps in (0.85, 0.99)}
table = judge_with_grains(table, load_grains(), {"sheared_enskog": read_dataset(paths["sheared_enskog"]),
                                                 "grain_master": {e: m for e, m in grain_master.items() if m is not None}})
judged = [r for r in table["dem_result"].values.tolist() if r != "-"]
log.info("simulated grains judge %d rows: %d PASS, %d FAIL", len(judged), judged.count("PASS"), judged.count("FAIL"))
results = table["result"].values.tolist()
log.info("%d rows: %d PASS, %d FAIL", len(results), results.count("PASS"), results.count("FAIL"))
for i in range(table.sizes["claim"]):
    if results[i] == "FAIL":
        log.info("FAIL %s [%s | %s]: %s = %.4g (%s)", table.key.values[i], table.convention.values[i],
                 table.setting.values[i], table.statement.values[i], table.value.values[i], table.detail.values[i])
table.attrs["inputs"] = ", ".join(f"{k}={v}" for k, v in paths.items())
used = {}
for key, path in paths.items():  # the accuracy preset of every input (gas models: none, closed form)
    with xr.open_dataset(path) as ds:
        used[key] = ds.attrs.get("accuracy_preset", "none")
table.attrs.update(accuracy_preset=", ".join(sorted(set(used.values()))), accuracy_inputs=json.dumps(used, sort_keys=True))
write_dataset(table, snakemake.output.nc, config={"inputs": paths, "conventions": snakemake.params.conventions},  # noqa: F821
              history="snakemake rule claims")
write_claims_csv(table, snakemake.output.csv)  # noqa: F821
log.info("wrote %s and %s", snakemake.output.csv, snakemake.output.nc)  # noqa: F821
