"""A long separated point shows its time integration period by period: ``progress.note``."""

from __future__ import annotations

import re

from herringbone.analysis.error_response import error_response
from tests.conftest import variant


class _Recorder:
    """A progress object like the CLI's bar: ``(done, total)`` calls and ``note(text)``."""

    def __init__(self):
        self.calls, self.notes = [], []

    def __call__(self, done, total):
        self.calls.append((done, total))

    def note(self, text):
        self.notes.append(text)


def test_separated_point_notes_each_integrated_period():
    gs = variant({"operating": {"input_torque": "667 N*m"},
                  "errors": {"planets": [{"planet": 1, "runout": "110 um"}]}})
    rec = _Recorder()
    ds = error_response(gs, [1000.0], mesh_model="ntv", progress=rec).dataset
    assert str(ds["method"].values[0]) == "time integration"
    periods = [int(m.group(1)) for t in rec.notes if t
               for m in [re.search(r"point 1/1 integrating: period (\d+), periodicity ", t)] if m]
    assert periods == list(range(1, len(periods) + 1)) and len(periods) >= 2
    assert rec.notes[-1] is None  # cleared once the point is done
    assert rec.calls == [(1, 1)]
    plain = []  # a plain (done, total) callable still works
    error_response(gs, [1000.0], mesh_model="ntv", progress=lambda d, t: plain.append(d))
    assert plain == [1]
