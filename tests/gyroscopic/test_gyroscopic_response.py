"""Gyroscopic forced response: modal summation = direct solve; zero speed = LTI."""

from __future__ import annotations

import numpy as np
import pytest

from herringbone.analysis.gyroscopic_response import (
    gyroscopic_response,
    gyroscopic_sweep,
    input_speed,
)
from herringbone.analysis.response import forced_response
from herringbone.errors import ConfigError

# Includes the static point, resonance regions of moving pairs (2.35 kHz, 9.2 kHz / 2 and 3
# for the harmonics) and the top of the published range.
FREQUENCIES = np.array([0.0, 784.0, 1175.8, 2351.7, 3066.0, 4600.0, 9199.4, 10_000.0])


@pytest.fixture(scope="module")
def gyro_modal(sondkar_model, sondkar_modes):
    return gyroscopic_response(sondkar_model, FREQUENCIES, modal=sondkar_modes)


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_modal_summation_equals_direct_solve(gyro_modal, sondkar_model, sondkar_modes):
    direct = gyroscopic_response(
        sondkar_model, FREQUENCIES, method="direct", modal=sondkar_modes
    )
    a, b = gyro_modal.dataset, direct.dataset
    assert _rel(a["mesh_force"].values, b["mesh_force"].values) < 1e-8
    assert _rel(a["mesh_deflection"].values, b["mesh_deflection"].values) < 1e-8
    # Element forces, on the scale of the largest of them and of the mesh forces: those zero
    # by symmetry (e.g. sun axial, stagger 0) are round-off (~1e-12 of that scale) in both.
    floor = np.abs(b["force_max"].values).max()
    x, y = a["element_force"].values, b["element_force"].values  # (freq, element, component)
    scale = np.maximum(np.nan_to_num(np.abs(y)).max(axis=0), floor)
    assert (np.isfinite(x) == np.isfinite(y)).all()
    assert np.nanmax(np.abs(x - y) / scale) < 1e-8


@pytest.mark.parametrize("method", ["modal", "direct"])
def test_zero_speed_equals_lti(sondkar_model, sondkar_modes, method):
    lti = forced_response(sondkar_model, FREQUENCIES, method=method, modal=sondkar_modes)
    gyro = gyroscopic_sweep(sondkar_model, FREQUENCIES, 0.0, method=method, modal=sondkar_modes)
    for name in ("mesh_force", "mesh_deflection", "force_max", "dynamic_factor"):
        assert _rel(gyro.dataset[name].values, lti.dataset[name].values) < 1e-10, name
    assert set(lti.dataset.data_vars) <= set(gyro.dataset.data_vars)


def test_speeds_follow_the_mesh_frequency(gyro_modal, sondkar_model):
    """Stationary carrier: f_m = Z_s n_s / 60."""
    rpm = gyro_modal.dataset["input_speed_rpm"].values
    assert np.allclose(rpm, FREQUENCIES * 60 / sondkar_model.gear_set.sun.teeth, rtol=1e-12)
    assert np.allclose(input_speed(sondkar_model, 891.0) * 60 / (2 * np.pi), 1137.4, rtol=1e-4)


def test_gyroscopic_effect_is_small_but_real(gyro_modal, sondkar_model, sondkar_modes):
    """Sondkar Sec. 3.4: the gyroscopic moments change the forced response little."""
    lti = forced_response(sondkar_model, FREQUENCIES, modal=sondkar_modes, peaks=False)
    a, b = gyro_modal.dataset["force_max"].values, lti.dataset["force_max"].values
    assert a[0] == pytest.approx(b[0], rel=1e-10)  # rest: identical
    diff = np.abs(a - b).max() / np.abs(b).max()
    assert 1e-8 < diff < 0.2


def test_unknown_method_is_a_config_error(sondkar_model, sondkar_modes):
    with pytest.raises(ConfigError, match="method"):
        gyroscopic_response(sondkar_model, [100.0], method="nope", modal=sondkar_modes)
