# granflow: reproduce O. Coquand, arXiv:2408.17353, as a Snakemake + xarray pipeline.
# Full reproduction: `snakemake -j2`; one figure: `snakemake results/figures/<scene>.png`.
from pathlib import Path

from snakemake.utils import min_version

from granflow.pipeline.parse_cache import validate_config

min_version("9")


configfile: "config.yaml"


# against the schema (defaults filled); the same config as the last parse is not validated again
validate_config(config, Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml")


wildcard_constraints:
    model="[a-z][a-z0-9_]*",
    scene="[A-Za-z][A-Za-z0-9_]*",


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/kinetic.smk"
include: "workflow/rules/gitt.smk"
include: "workflow/rules/mct.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/liquid_gas.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/dem_flow.smk"
include: "workflow/rules/grains.smk"
include: "workflow/rules/calibration.smk"


rule all:
    default_target: True
    input:
        all_targets(),
        liquid_gas_targets(),
        grains_targets(),
        calibration_targets(),
