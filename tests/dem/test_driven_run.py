"""The set-up of a driven run: shear rate and driving from the Bagnold reference, strains in collision times."""

import pytest

from granflow.dem.driven_run import DrivenSettings, driven_protocol, driven_state

from synthetic_flow import reference as _reference


def test_driven_state_uses_the_reference_and_refuses_unknown_states():
    settings = DrivenSettings(damping_collisions=30.0)
    pe, gammadot, driving = driven_state(0.3, 0.85, 0.5, _reference(), settings)
    assert pe == pytest.approx(0.05) and driving.bath_temperature > 1.0
    with pytest.raises(KeyError):
        driven_state(0.2, 0.85, 0.5, _reference(), settings)
    options = driven_protocol({"kn": 4e5}, pe, DrivenSettings(transient_collisions=10, sample_collisions=100, chunks=100))
    assert options["sample_strain"] == pytest.approx(5.0) and options["chunk_strain"] == pytest.approx(0.05)
    assert options["transient_strain"] == pytest.approx(0.5) and options["kn"] == 4e5
