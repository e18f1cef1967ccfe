"""Arrangement checks: the fixed member held, the rigid-body note, one-line CLI errors."""

from __future__ import annotations

import warnings

import pytest

from herringbone.cli import main
from herringbone.config.arrangement import arrangement, arrangement_notes, output_member
from herringbone.errors import ArrangementNote, ConfigError
from herringbone.model.assembly import build_model
from tests.conftest import variant


@pytest.mark.parametrize("fixed", ["carrier", "ring", "sun"])
def test_fixed_member_must_be_held(fixed):
    inputs = {"carrier": "sun", "ring": "sun", "sun": "carrier"}
    data = {
        "operating": {"fixed_member": fixed, "input_member": inputs[fixed]},
        fixed: {"support": {"torsional": 0}},
    }
    with pytest.raises(ConfigError, match=rf"^{fixed}\.support\.torsional: .*torsionally free"):
        variant(data)
    data[fixed]["support"]["torsional"] = 1e9
    gear_set = variant(data)
    assert arrangement(gear_set) == {"carrier": "star", "ring": "planetary", "sun": "solar"}[fixed]


def test_planetary_with_free_carrier_is_consistent():
    """Ring held, carrier free (output), sun free (input): accepted, with the rigid-mode note."""
    gear_set = variant({
        "name": "planetary-note-test",
        "operating": {"fixed_member": "ring"},
        "ring": {"support": {"torsional": 1e9}},
        "carrier": {"support": {"torsional": 0}},
    })
    assert output_member(gear_set) == "carrier"
    (note,) = arrangement_notes(gear_set)
    assert "carrier.support.torsional = 0" in note and "rigid-body mode" in note
    with pytest.warns(ArrangementNote, match="rigid-body mode"):
        build_model(gear_set)
    with warnings.catch_warnings():  # said once per process
        warnings.simplefilter("error", ArrangementNote)
        build_model(gear_set)


def test_loaded_output_has_no_note():
    gear_set = variant({"ring": {"support": {"torsional": 1e7}}})
    assert arrangement_notes(gear_set) == []


def test_floating_sun_and_ring_note_matches_the_rigid_modes():
    """Sun and ring both radially free: the note says two more rigid-body modes, and the model
    has them (three with the free output's rotation; two with a loaded output)."""
    from herringbone.analysis.ntv.operator import rigid_modes

    for torsional, count in ((0.0, 3), (1e7, 2)):
        gear_set = variant({"sun": {"support": {"radial": 0}},
                            "ring": {"support": {"radial": 0, "torsional": torsional}}})
        notes = [n for n in arrangement_notes(gear_set) if "float radially" in n]
        assert len(notes) == 1 and "two more rigid-body modes" in notes[0]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ArrangementNote)
            assert rigid_modes(build_model(gear_set)).shape[1] == count
    held = variant({"sun": {"support": {"radial": 0}}})
    assert not [n for n in arrangement_notes(held) if "float radially" in n]


def test_cli_star_with_free_carrier_one_line(tmp_path, capsys):
    path = tmp_path / "free.toml"
    path.write_text('extends = "example:sondkar2012"\n[carrier.support]\ntorsional = 0\n')
    assert main(["modes", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: carrier.support.torsional: ")
