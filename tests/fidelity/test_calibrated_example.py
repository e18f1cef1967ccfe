"""The shipped calibrated example against Table 2.3 (docs/validation.md)."""

import pytest

from herringbone.analysis.calibration import calibrate
from herringbone.analysis.measured import comparison, read_measured
from herringbone.analysis.modal import modal_analysis
from herringbone.config.io import load_gear_set
from herringbone.model.assembly import build_model

TABLE = "example:sondkar2012_table_2_3"


def _rows(name):
    modal = modal_analysis(build_model(load_gear_set(f"example:{name}")))
    return comparison(read_measured(TABLE), modal)


def test_calibrated_example_pairs_the_lowest_published_mode():
    default, calibrated = _rows("sondkar2012"), _rows("sondkar2012_calibrated")
    # Table 2.3 mode 1 (0.987 kHz, in-phase, U_pb 0.93): +59 % before, within 3 % after.
    assert default[0]["residual_percent"] > 50
    assert abs(calibrated[0]["residual_percent"]) < 3
    assert calibrated[0]["energy"]["planet_bearing"] > 0.85
    # The support-dominated pairs Table 2.1 fixes do not move.
    for i in (1, 3):
        assert calibrated[i]["model_hz"] == pytest.approx(default[i]["model_hz"], rel=1e-3)


@pytest.mark.slow
def test_shipped_value_is_the_least_squares_optimum():
    gear_set = load_gear_set("example:sondkar2012_calibrated")
    result = calibrate(gear_set, read_measured(TABLE), {"sun.polar_inertia": (0.002, 0.05)})
    # The TOML keeps 4 digits of the fitted value.
    assert result.value[0] == pytest.approx(gear_set.sun.polar_inertia, rel=1e-3)
    # With the scatter estimated from the residuals of all paired modes (the model's misfit
    # of modes this inertia hardly moves) its relative uncertainty is above the 25 %
    # threshold; with the published frequencies taken as good to 1 % it is well determined.
    rel = result.relative_uncertainty[0]
    assert bool(result.identifiable[0]) == (rel <= 0.25)
    given = calibrate(gear_set, read_measured(TABLE), {"sun.polar_inertia": (0.002, 0.05)},
                      uncertainty_percent=1.0)
    assert given.relative_uncertainty[0] < 0.25 and bool(given.identifiable[0])
