"""Mechanism of the Bagnold friction: decay times, accumulation strains, the decomposition of mu."""

import math
from dataclasses import replace

import numpy as np
import pytest

from granflow.studies.mechanism import accumulation_strain, decay_time, decompose, mechanism_dataset
from granflow.gitt.rheology import Accuracy

#: a coarse wavenumber grid keeps the Bagnold searches of these layout tests to seconds
COARSE = Accuracy.from_options({"preset": "standard", "grid": (40, 1.0)})[0]


def test_decay_time_of_an_exponential():
    t = np.geomspace(1e-4, 1e3, 400)
    assert decay_time(t, np.exp(-t / 2.5)) == pytest.approx(2.5, rel=1e-3)
    assert math.isnan(decay_time(t, np.ones_like(t)))


def test_accumulation_strain_of_an_exponential_integrand():
    # int_0^g e^{-x} dx = 0.9 at g = ln 10; gammadot = 4 so strain = 4 t
    t = np.linspace(0, 10, 20001)
    strain = 4 * t
    assert accumulation_strain(strain, t, np.exp(-strain)) == pytest.approx(math.log(10), rel=1e-6)
    # gamma e^{-gamma}: 1 - (1 + g) e^{-g} = 0.5 at g = 1.67835
    assert accumulation_strain(strain, t, strain * np.exp(-strain), 0.5) == pytest.approx(1.678347, rel=1e-5)
    assert math.isnan(accumulation_strain(strain, t, 0 * t))


@pytest.fixture(scope="module")
def gas_point():
    return decompose(0.1, 0.85, accuracy=COARSE, rtol=1e-3)


def test_decomposition_adds_up(gas_point):
    r = gas_point
    assert r["converged"]
    assert r["mu_enskog"] + r["mu_kernel"] == pytest.approx(r["mu"], rel=1e-12)
    # the stored pressure is P0 + P1 + P2 of the search's solve; P1, P2 come from a re-solve at Pe_max
    assert r["pressure_0"] * (1 + r["p1_over_p0"] + r["p2_over_p0"]) == pytest.approx(r["pressure"], rel=1e-3)


def test_gas_relaxes_structurally_and_the_stress_within_strain_one(gas_point):
    r = gas_point
    # gas: the low-Pe correlator decays by collisions (t_Gamma ~ a few 1/omega_c), not by shear
    assert 0.1 < r["t_gamma"] < 20 and r["strain_relax"] < 1e-4
    assert r["wi"] == pytest.approx(r["pe_max"] * r["t_gamma"], rel=1e-12)
    assert 0 < r["strain90_tau"] < 1 and 0 < r["strain90_pressure"] < 2


def test_mechanism_dataset_layout():
    ds = mechanism_dataset([0.05], [0.99], accuracy=COARSE, rtol=1e-3)
    assert ds.mu.dims == ("eps", "phi") and bool(ds.converged.all())
    for name in ("mu_enskog", "mu_kernel", "p1_over_p0", "p2_over_p0", "wi", "strain90_tau", "strain90_pressure"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["description"]
        assert np.isfinite(ds[name]).all()


def test_mechanism_reads_the_bagnold_chain_of_the_printed_reconstruction():
    """Given the printed reconstruction of the same grid, the decomposition is the one of its own search, and a
    dataset of other switches or another accuracy is refused."""
    from granflow.gitt.switches import Switches
    from granflow.studies.reconstructions import study

    printed = study(["printed"], [0.2], [0.85], COARSE).sel(reconstruction="printed")
    own = mechanism_dataset([0.2], [0.85], accuracy=COARSE)
    read = mechanism_dataset([0.2], [0.85], accuracy=COARSE, bagnold=printed)
    for var in ("mu", "pe_max", "mu_kernel", "p1_over_p0", "p2_over_p0", "wi", "strain90_tau"):
        np.testing.assert_allclose(read[var].values, own[var].values, rtol=1e-12, err_msg=var)
    assert read.converged.all()
    with pytest.raises(ValueError, match="switches"):
        mechanism_dataset([0.2], [0.85], Switches(kappa=1.5), accuracy=COARSE, bagnold=printed)
    with pytest.raises(ValueError, match="accuracy"):
        mechanism_dataset([0.2], [0.85], accuracy=replace(COARSE, pe_max_rtol=1e-2), bagnold=printed)
