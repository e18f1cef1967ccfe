"""The rigid-body note of a study's base set is said once, not once more per worker."""

from __future__ import annotations

import warnings

from herringbone.errors import ArrangementNote
from herringbone.model import assembly
from herringbone.study.cases import expand_cases
from herringbone.study.compute import CaseTask, compute_case
from herringbone.study.runner import say_base_notes
from herringbone.study.schema import load_study


def _notes(call) -> list[str]:
    assembly._NOTES_SAID.clear()  # a fresh worker process has said nothing yet
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        call()
    return [str(w.message) for w in caught if issubclass(w.category, ArrangementNote)]


def test_cases_are_quiet_and_the_driver_says_the_base_note_once(tiny_path):
    study = load_study(tiny_path)
    base = study.base_data()
    case = expand_cases(study)[0]
    task = CaseTask(case, base, study.analyses, tuple(study.metrics), "hash", "run")
    results = []
    assert _notes(lambda: results.append(compute_case(task))) == []
    assert results[0].attrs["status"] == "ok"
    said = _notes(lambda: say_base_notes(base))
    assert len(said) == 1 and "rigid-body mode" in said[0]
