"""Snakemake adapter of the calibration map (granflow.studies.calibration): rules calibration_fit (one parameter) and
calibration_data (the versioned file)."""

from granflow.io import check_inputs, read_dataset, write_dataset
from granflow.progress import configure_logging

rule = snakemake.rule  # noqa: F821 (injected by Snakemake)
log = configure_logging(snakemake.log[0], f"calibration.{rule}")  # noqa: F821
check_inputs(snakemake.input)  # noqa: F821
job = dict(snakemake.params.job)  # noqa: F821

if rule == "calibration_fit":
    from granflow.dem.reference import load as load_grains
    from granflow.gitt.rheology import Accuracy
    from granflow.studies.calibration import scan

    accuracy = Accuracy.from_dict(job["accuracy"])
    log.info("calibration %s at eps %s, preset %s, model floor %g", job["name"], job["eps"], accuracy.preset,
             job["model_floor"])
    ds = scan(job["name"], load_grains(), job["eps"], accuracy, job["switches"], floor=job["model_floor"])
    for e, status, best, err in zip(ds.eps.values, ds.fit_status.values[0], ds.best.values[0], ds.error_scaled.values[0]):
        log.info("eps %g: %s, best %.4g +- %.2g (scaled), chi2 %.4g there, %.4g at the reproduction value", e, status, best,
                 err, float(ds.chi2_best.sel(eps=e)[0]), float(ds.chi2_default.sel(eps=e)[0]))
    log.info("%.0f CPU-s", ds.attrs["cpu_seconds"])
    write_dataset(ds, snakemake.output[0], config=job, history="snakemake rule calibration_fit",  # noqa: F821
                  title=f"granflow GITT calibration of {job['name']} against the simulated grains")
else:
    from granflow.studies.calibration import assemble

    ds = assemble([read_dataset(p) for p in snakemake.input])  # noqa: F821
    write_dataset(ds, snakemake.output[0], config=job, history="snakemake rule calibration_data")  # noqa: F821
    log.info("wrote %s (%.0f CPU-s of fits)", snakemake.output[0], ds.attrs["cpu_seconds"])  # noqa: F821
