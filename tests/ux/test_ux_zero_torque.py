"""No static mesh load (input_torque = 0): K_D is undefined, and the table says so."""

from __future__ import annotations

import re
import warnings

import herringbone as hb
from herringbone.analysis.response import forced_response
from herringbone.errors import ArrangementNote


def _model_at(tmp_path, name: str, torque: str):
    """The example as a user's file ``name`` with ``operating.input_torque = torque``."""
    path = tmp_path / f"{name}.toml"
    path.write_text(f'extends = "example:sondkar2012"\nname = "{name}"\n'
                    f'[operating]\ninput_torque = "{torque}"\n')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ArrangementNote)
        return hb.build_model(hb.load_gear_set(path))


def test_response_table_without_torque_has_no_nan(tmp_path):
    """The table printed 'nan' for every K_D, after an 'All-NaN slice' RuntimeWarning."""
    model = _model_at(tmp_path, "free", "0 N*m")
    result = forced_response(model, [500.0, 1300.0, 2000.0])
    assert not result.dataset["dynamic_factor"].notnull().any()  # the premise
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        table = result.table()
    assert not re.search(r"\bnan\b", table, re.IGNORECASE), table
    rows = [line.split() for line in table.splitlines() if line.startswith(("sp1L", "rp1L"))]
    assert rows and all(row[3] == "-" for row in rows)  # the max K_D column
    assert float(rows[0][1]) > 0  # the dynamic forces are still there


def test_element_load_table_says_how_a_negative_torque_is_read(tmp_path):
    """At -T the static loads are those of +T (drive flanks): the table says so."""
    from herringbone.results.element_force import element_force_table

    model = _model_at(tmp_path, "reverse", "-500 N*m")
    result = forced_response(model, [500.0, 1300.0])
    table = element_force_table(result.dataset)
    assert "negative torque" in table
    assert "negative torque" not in element_force_table(
        forced_response(hb.build_model(hb.load_gear_set("example:sondkar2012")),
                        [500.0, 1300.0]).dataset)
