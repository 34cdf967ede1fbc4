"""Snakemake adapter: one step of the accuracy study (granflow.accuracy) -> results/accuracy/*.nc."""

import xarray as xr

from granflow import accuracy
from granflow.io import check_inputs, write_dataset
from granflow.presets import record, resolve
from granflow.progress import configure_logging

smk = snakemake  # noqa: F821 (injected by Snakemake)
mode = smk.params.mode
log = configure_logging(smk.log[0], f"accuracy.{mode}")
check_inputs(smk.input)  # a corrupt input is named and moved aside: the next run rebuilds it
table = getattr(smk.params, "presets", None)
if mode == "reference":
    ds = accuracy.reference_run(smk.params.study, table=table)
elif mode == "study":
    ds = accuracy.study(smk.params.study, knobs=list(smk.params.knobs), reference=xr.load_dataset(smk.input[0]), table=table)
elif mode == "combine":
    ds = accuracy.combine([xr.load_dataset(p) for p in smk.input])
elif mode == "presets":
    settings = accuracy.named_settings(list(smk.params.names), table=table)
    ds = accuracy.evaluate_settings(settings, xr.load_dataset(smk.input[0]), smk.params.study, table=table)
elif mode == "gas":
    ds = accuracy.gas_scan_study(smk.params.gas)
else:
    raise ValueError(f"unknown accuracy step {mode!r}")
reference = (getattr(smk.params, "study", None) or {}).get("reference", "reference")
if mode in ("reference", "study", "presets") and isinstance(reference, str):
    # the study's own record is its reference: every error in the file is measured against it
    ds.attrs.update(record(reference, resolve(reference, table=table), table))
if mode in ("study", "combine"):
    log.info("summary:\n%s", accuracy.summary_table(ds))
write_dataset(ds, smk.output[0], config={"mode": mode, **{k: v for k, v in dict(smk.params).items() if k != "code"}},
              history=f"snakemake rule accuracy ({mode})")
log.info("wrote %s", smk.output[0])
