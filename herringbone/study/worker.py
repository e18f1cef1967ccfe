"""What a Dask worker runs: one case against the study's shared inputs, and a warm start.

The base gear set, analyses and metrics are the same for every case of a run, so the Dask
executor sends them once (``client.scatter(..., broadcast=True)``: one copy per worker) and
each task carries only its :class:`~herringbone.study.cases.Case` (its overrides, a few
hundred bytes, instead of the whole base gear set). :func:`warm` imports the analysis code,
builds the unit registry and lets xarray load its optional backends once per worker before
the first case (the local pool's fork server does the same in ``_preload``), so no case pays
those seconds of imports.
"""

from __future__ import annotations

import dataclasses

import xarray as xr

from herringbone.study.cases import Case
from herringbone.study.compute import CaseTask, compute_case


def compute_shared(case: Case, shared: CaseTask) -> xr.Dataset:
    """:func:`~herringbone.study.compute.compute_case` of ``case`` with the rest of
    ``shared`` (a task whose ``case`` is unused)."""
    return compute_case(dataclasses.replace(shared, case=case))


def warm() -> bool:
    """Import what the cases use (once per process); True when everything imported."""
    try:
        import herringbone.analysis.load_sharing  # noqa: F401
        import herringbone.analysis.response  # noqa: F401
        import herringbone.api  # noqa: F401
        from herringbone.units import registry
    except ImportError:  # a worker without an optional part: its cases report it
        return False
    registry()
    xr.Dataset({"warm": ("x", [0.0])})
    return True
