"""Study parameters refused at load in one line naming the parameter (not case by case)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.errors import ConfigError
from herringbone.study.schema import load_study

BASE = {"name": "t", "base": "example:sondkar2012_errors", "seed": 1, "samples": 3,
        "analyses": {"load_sharing": {"torque": "1000 N*m"}}, "metrics": [{"kind": "k_gamma"}]}
PIN = "errors.planets.0.pin_tangential"


def _load(parameter: dict):
    data = dict(BASE, parameters=[parameter])
    if "distribution" not in parameter:
        data.pop("samples")
    return load_study(data)


def _refused(parameter: dict) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        _load(parameter)
    assert "\n" not in str(info.value)
    return info.value


def test_a_plausible_tolerance_band_loads():
    _load({"path": PIN, "distribution": "normal", "nominal": "0 um", "tolerance": "25 um"})


@pytest.mark.parametrize("tolerance", ["25 m", "3 cm", 0.5])
def test_an_implausible_tolerance_is_refused_naming_it(tolerance):
    err = _refused({"path": PIN, "distribution": "normal", "nominal": "0 um",
                    "tolerance": tolerance})
    assert err.field == f"parameters[0] ({PIN}).tolerance" and "plausible" in err.problem


@given(st.sampled_from(["nan um", "inf um", "-inf mm"]),
       st.sampled_from(["tolerance", "std", "nominal"]))
@settings(max_examples=9, deadline=None)
def test_non_finite_band_values_are_refused(value, attr):
    parameter = {"path": PIN, "distribution": "normal", "nominal": "0 um", "tolerance": "5 um"}
    parameter[attr] = value
    err = _refused(parameter)
    assert err.field == f"parameters[0] ({PIN}).{attr}" and "finite" in err.problem


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_non_finite_numbers_are_refused(value):
    _refused({"path": PIN, "distribution": "normal", "nominal": 0.0, "tolerance": value})
    err = _refused({"path": PIN, "values": [1e-6, value]})
    assert err.field == f"parameters[0] ({PIN}).values[1]"


@given(st.floats(min_value=1e-3, max_value=100), st.sampled_from(["normal", "uniform"]),
       st.sampled_from(["tolerance", "std"]))
@settings(max_examples=10, deadline=None)
def test_a_negative_tolerance_names_its_own_field(size, distribution, attr):
    if distribution == "uniform" and attr == "std":
        attr = "tolerance"
    parameter = {"path": PIN, "distribution": distribution, "nominal": "0 um",
                 attr: f"-{size:g} um"}
    err = _refused(parameter)
    assert err.field == f"parameters[0] ({PIN}).{attr}" and ">= 0" in err.problem


@given(st.integers(min_value=4, max_value=40))
@settings(max_examples=6, deadline=None)
def test_a_planet_table_beyond_the_base_is_refused_at_load(index):
    err = _refused({"path": f"errors.planets.{index}.runout", "distribution": "uniform",
                    "low": "0 um", "high": "5 um"})
    assert err.field.endswith(".path") and f"index {index}" in err.problem


@given(st.integers(min_value=5, max_value=99) | st.integers(max_value=0))
@settings(max_examples=6, deadline=None)
def test_a_planet_number_beyond_the_count_is_refused_at_load(planet):
    err = _refused({"path": "errors.planets.0.planet", "values": [1, planet]})
    assert err.field == "parameters[0] (errors.planets.0.planet).values"
    assert "4 planets" in err.problem
