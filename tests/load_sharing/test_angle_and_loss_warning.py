"""A non-finite position ``angle`` is one line naming ``angle`` (it was reported as an
unresolvable torque), and ``error-response --mesh-model lti|ltv`` warns in one line where a
mesh force reaches zero (the superposition does not hold there)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herringbone.analysis.load_sharing import k_gamma, load_sharing
from herringbone.cli import main
from herringbone.config.io import load_gear_set
from herringbone.errors import ConfigError

RUNOUT = "example:sondkar2012_runout"


@given(st.sampled_from([math.nan, math.inf, -math.inf, "abc", None]),
       st.sampled_from(["load_sharing", "k_gamma"]))
@settings(max_examples=10, deadline=None)
def test_a_bad_angle_names_angle(angle, api):
    gear_set = load_gear_set(RUNOUT)
    with pytest.raises(ConfigError) as info:
        if api == "load_sharing":
            load_sharing(gear_set, [1000.0], angle=angle)
        else:
            k_gamma(gear_set, 1000.0, angle)
    assert info.value.field == "angle"


def test_a_finite_angle_still_turns_the_runouts():
    gear_set = load_gear_set(RUNOUT)
    assert k_gamma(gear_set, 1000.0, 0.3) != pytest.approx(k_gamma(gear_set, 1000.0, 0.0),
                                                           rel=1e-6)


def test_contact_loss_in_the_superposition_is_a_warning_line(capsys):
    model = "lti"  # ltv needs a load case at the torque (the bundled ones: 667 N m and up)
    # 10 um runouts at 1 N m: the runout deflections dwarf the static ones, teeth separate.
    assert main(["error-response", RUNOUT, "--torque", "1", "--mesh-model", model]) == 0
    err = capsys.readouterr().err
    warnings = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "contact_loss" in warnings[0] and "ntv" in warnings[0]
    assert main(["error-response", RUNOUT, "--mesh-model", model]) == 0  # 2000 N m: in contact
    assert "warning:" not in capsys.readouterr().err


def test_the_ntv_table_marks_points_that_did_not_converge():
    from herringbone.analysis.error_response import error_response
    from herringbone.results.error_response import ErrorResponseResult

    ds = error_response(load_gear_set(RUNOUT), [1000.0, 2000.0]).dataset
    assert "converged" not in ds.data_vars and "converged" not in error_response_table(ds)
    ds = ds.assign(converged=("mesh_frequency", [True, False]),
                   method=("mesh_frequency", ["harmonic balance", "time integration"]),
                   separation_fraction=(("mesh_frequency", "mesh"),
                                        np.outer([0.0, 0.217], np.ones(ds.sizes["mesh"]))))
    rows = ErrorResponseResult(ds).table().splitlines()
    assert rows[1].split()[-4:] == ["converged", "open", "(%)", "method"]
    assert rows[2].split()[-4:] == ["yes", "0.0", "harmonic", "balance"]
    assert rows[3].split()[-4:] == ["NO", "21.7", "time", "integration"]
    assert rows[-1].startswith("# converged NO") and "not a solution" in rows[-1]


def error_response_table(ds) -> str:
    from herringbone.results.error_response import ErrorResponseResult

    return ErrorResponseResult(ds).table()
