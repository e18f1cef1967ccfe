"""scripts/search_table_2_3.py: its objective counts what `calibrate` reports.

The global search over the unknown parameters (docs/validation.md) maximises a soft count of
the Table 2.3 modes paired within 3 %. These tests check that its count and residuals are the
ones ``herringbone calibrate`` reports on the shipped calibrated example, and that its
parametrisation of the unknowns contains the shipped examples (their scaled coordinates give
back their frequencies).
"""

import importlib.util
import warnings
from pathlib import Path

import numpy as np
import pytest

from herringbone.analysis.calibration import calibrate
from herringbone.analysis.measured import read_measured
from herringbone.analysis.parameters import with_values
from herringbone.config.io import load_gear_set

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "search_table_2_3.py"


@pytest.fixture(scope="module")
def search():
    spec = importlib.util.spec_from_file_location("search_table_2_3", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def table(search):
    return read_measured(search.MEASURED)


def test_objective_counts_the_pairing_calibrate_reports(search, table):
    gear_set = load_gear_set("example:sondkar2012_calibrated")
    value = gear_set.sun.polar_inertia
    # Narrow bounds (+-0.1 %): calibrate hardly moves the model; the script's objective is
    # evaluated at the very point calibrate reports on.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = calibrate(gear_set, table, {"sun.polar_inertia": (value * 0.999,
                                                                   value * 1.001)},
                           max_evaluations=2)
        r = search.residuals(with_values(gear_set, {"sun.polar_inertia": result.value[0]}),
                             table)
        shipped = search.residuals(gear_set, table)
    assert search.count_within(shipped) == search.count_within(r)
    paired = np.flatnonzero(np.isfinite(r))
    assert list(paired) == list(result.paired_measured)
    np.testing.assert_allclose(100 * r[paired], result.residual_percent, atol=1e-5)
    reported = int(np.sum(np.abs(result.residual_percent) <= 3.0))
    assert search.count_within(r) == reported
    # The soft count is at most the number paired and close to the exact count.
    assert reported - 1 < search.soft_count(r) <= len(paired)


def test_soft_count_limits(search):
    r = np.array([0.0, np.nan, 0.5, -0.03])
    assert search.count_within(r) == 2  # 0 and -3 % (the bound counts)
    assert search.soft_count(r) == pytest.approx(1 + 0 + (1 - np.tanh(1.0)), abs=1e-9)


def test_search_space_contains_the_shipped_examples(search, table):
    base = load_gear_set(search.BASE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in ("example:sondkar2012", "example:sondkar2012_calibrated"):
            gear_set = load_gear_set(name)
            u = search.scaled(base, gear_set)
            assert np.all((u >= 0) & (u <= 1)), name
            rebuilt = with_values(base, search.values_at(base, u))
            np.testing.assert_allclose(search.residuals(rebuilt, table),
                                       search.residuals(gear_set, table), atol=1e-9)
