"""A tolerance band whose ends the varied field refuses is refused at load, naming the
parameter (it would fail its cases one by one: a uniform 0 +- 10 um runout is negative for
half the draws), and an ``[analyses.load_sharing]`` / ``[analyses.error_response]`` torque or
angle that every case would fail on is one line at load."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.errors import ConfigError
from herringbone.study.schema import load_study

BASE = {"name": "t", "base": "example:sondkar2012_errors", "seed": 1, "samples": 3,
        "analyses": {"load_sharing": {"torque": "1000 N*m"}}, "metrics": [{"kind": "k_gamma"}]}
RUNOUT = "errors.planets.0.runout"
PIN = "errors.planets.0.pin_tangential"


def _load(parameter: dict, **extra):
    return load_study(dict(BASE, parameters=[parameter], **extra))


@given(nominal=st.integers(0, 30), tolerance=st.integers(0, 30),
       distribution=st.sampled_from(["uniform", "normal"]))
@settings(max_examples=12, deadline=None)
def test_a_band_reaching_below_a_non_negative_field_is_refused(nominal, tolerance,
                                                               distribution):
    parameter = {"path": RUNOUT, "distribution": distribution, "nominal": f"{nominal} um",
                 "tolerance": f"{tolerance} um"}
    if nominal - tolerance >= 0:
        _load(parameter)
        return
    with pytest.raises(ConfigError) as info:
        _load(parameter)
    assert info.value.field == f"parameters[0] ({RUNOUT}).tolerance"
    assert "nominal - tolerance" in info.value.problem
    assert "greater than or equal to 0" in info.value.problem
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("band", [
    {"distribution": "uniform", "low": "-1 um", "high": "20 um"},
    {"distribution": "normal", "nominal": "3 um", "std": "2 um"},
])
def test_low_and_three_sigma_ends_are_judged_too(band):
    with pytest.raises(ConfigError) as info:
        _load({"path": RUNOUT, **band})
    assert info.value.field == f"parameters[0] ({RUNOUT}).{'low' if 'low' in band else 'std'}"


@pytest.mark.parametrize("nominal, tolerance, refused", [
    ("1 mm", "1.5 mm", True),      # 2.5 mm > the module: the mesh model holds for small errors
    ("-1 mm", "0.9 mm", True),     # -1.9 mm
    ("1 mm", "0.7 mm", False),     # within +-1.81 mm
])
def test_a_pin_band_past_the_normal_module_is_refused(nominal, tolerance, refused):
    parameter = {"path": PIN, "distribution": "uniform", "nominal": nominal,
                 "tolerance": tolerance}
    if not refused:
        _load(parameter)
        return
    with pytest.raises(ConfigError) as info:
        _load(parameter)
    assert info.value.field == f"parameters[0] ({PIN}).tolerance"
    assert "normal module" in info.value.problem


def test_the_bundled_tolerance_studies_still_load():
    for name in ("example:pin_tolerance", "example:runout_tolerance"):
        load_study(name)


@pytest.mark.parametrize("analysis, key, value, needle", [
    ("load_sharing", "torque", "-5 N*m", "> 0"),
    ("load_sharing", "torque", "100 um", "torque"),
    ("load_sharing", "torque", 1e12, "plausible"),
    ("load_sharing", "angle", "nan deg", "finite"),
    ("load_sharing", "angle", "5 N", "angle"),
    ("error_response", "torque", "0 N*m", "> 0"),
])
def test_a_bad_analysis_torque_or_angle_is_refused_at_load(analysis, key, value, needle):
    analyses = {analysis: {key: value}}
    metric = "k_gamma" if analysis == "load_sharing" else "dynamic_load_factor"
    parameter = {"path": "errors.sun_runout", "distribution": "uniform", "low": "0 um",
                 "high": "10 um"}
    with pytest.raises(ConfigError) as info:
        load_study(dict(BASE, parameters=[parameter], analyses=analyses,
                        metrics=[{"kind": metric}]))
    assert info.value.field == f"analyses.{analysis}.{key}" and needle in info.value.problem


def test_without_a_nominal_the_base_value_is_the_band_centre():
    # The base's planet-1 runout is 0: a +-5 um band about it reaches -5 um.
    with pytest.raises(ConfigError) as info:
        _load({"path": RUNOUT, "distribution": "uniform", "tolerance": "5 um"})
    assert info.value.field == f"parameters[0] ({RUNOUT}).tolerance"
    _load({"path": PIN, "distribution": "uniform", "tolerance": "5 um"})  # signed: fine
