"""The simulated grains in the reproduction figures: points of the versioned reference at the figure's eps."""

from matplotlib.figure import Figure

from granflow.dem.reference import load
from granflow.plotting.grains import draw_grain_transitions, draw_grains


def test_grains_are_drawn_at_the_reference_eps_only():
    ax = Figure().subplots()
    assert draw_grains(ax, 0.85, "mu") and not draw_grains(ax, 0.95, "mu")     # never the nearest other eps
    drawn = sum(len(c.lines[0].get_xdata()) for c in ax.containers)
    ref = load().sel(eps=0.85)
    assert drawn == int(ref["mu"].notnull().sum())
    labels = ax.get_legend_handles_labels()[1]
    assert labels[0] == "simulated grains (DEM)"


def test_pe_max_and_transitions():
    ax = Figure().subplots()
    assert draw_grains(ax, 0.99, "pe_max", phi_range=(0.0, 0.3))
    assert all(x <= 0.3 + 1e-9 for c in ax.containers for x in c.lines[0].get_xdata())
    draw_grain_transitions(ax)                       # draws only the interior extrema; never raises
