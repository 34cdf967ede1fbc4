"""Snakemake adapter of every figure rule: a scene (params.scene) or a named non-scene figure (params.draw)."""

from granflow.io import check_inputs
from granflow.plotting.figure import render_datasets, render_scene
from granflow.progress import configure_logging

smk = snakemake  # noqa: F821 (injected by the script directive)
configure_logging(smk.log[0], "figure")  # the refusal of a corrupt input reaches the job's log with its traceback
check_inputs(smk.input)  # a corrupt input is named and moved aside: the next run rebuilds it
outputs = [smk.output.png, smk.output.pdf]
if smk.params.get("scene"):
    render_scene(smk.config, smk.params.scene, list(smk.input), outputs, smk.log[0])
else:
    render_datasets(smk.params.draw, dict(smk.input.items()), outputs, smk.log[0])
