"""Figure: the accuracy study's error against wall time (granflow.accuracy_figures.draw_pareto)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402

from granflow.accuracy_figures import draw_pareto  # noqa: E402
from granflow.plotting import save_figure  # noqa: E402

smk = snakemake  # noqa: F821 (injected by Snakemake)
fig = plt.figure(figsize=(15, 5), constrained_layout=True)
draw_pareto(fig, xr.load_dataset(smk.input.study), xr.load_dataset(smk.input.presets))
save_figure(fig, [smk.output.png, smk.output.pdf])
