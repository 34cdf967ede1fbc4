"""Figure: the gas-model transitions against the phi scan density (granflow.accuracy_figures.draw_gas_scan)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402

from granflow.accuracy_figures import draw_gas_scan  # noqa: E402
from granflow.plotting import save_figure  # noqa: E402

smk = snakemake  # noqa: F821 (injected by Snakemake)
fig = plt.figure(figsize=(11, 4.5), constrained_layout=True)
draw_gas_scan(fig, xr.load_dataset(smk.input.gas))
save_figure(fig, [smk.output.png, smk.output.pdf])
