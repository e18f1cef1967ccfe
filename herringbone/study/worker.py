"""What a worker runs: one case, encoded for the store; Dask: against shared inputs; warm start.

A worker (process pool or Dask) also encodes its result as the case file's bytes
(:func:`~herringbone.study.case_io.encode_case`: netCDF-3, checked exact), so the driver, the
store's only writer, spends a few milliseconds per case writing bytes instead of encoding
and checking each file itself, which capped the cases per second of any number of workers.

The base gear set, analyses and metrics are the same for every case of a run, so the Dask
executor sends them once (``client.scatter(..., broadcast=True)``: one copy per worker) and
each task carries only its :class:`~herringbone.study.cases.Case` objects (their overrides,
a few hundred bytes each, instead of the whole base gear set), a chunk of them per task
(:func:`compute_chunk`). :func:`warm` imports the analysis code,
builds the unit registry and lets xarray load its optional backends once per worker before
the first case (the local pool's fork server does the same in ``_preload``), so no case pays
those seconds of imports.
"""

from __future__ import annotations

import dataclasses

import xarray as xr

from herringbone.study.case_io import EncodedCase, encode_case
from herringbone.study.cases import Case
from herringbone.study.compute import CaseTask, compute_case


def compute_encoded(task: CaseTask) -> EncodedCase:
    """:func:`~herringbone.study.compute.compute_case`, encoded for the store."""
    return encode_case(compute_case(task))


def compute_shared(case: Case, shared: CaseTask) -> EncodedCase:
    """:func:`compute_encoded` of ``case`` with the rest of ``shared`` (a task whose ``case``
    is unused)."""
    return compute_encoded(dataclasses.replace(shared, case=case))


def compute_chunk(cases: list[Case], shared: CaseTask) -> list[EncodedCase]:
    """:func:`compute_shared` of each case of a chunk, in order, with one BLAS thread.

    One Dask task per chunk of cases instead of per case: the scheduler round trip, the
    task's (de)serialisation and the result gathering are paid once per chunk. The
    BLAS/OpenMP pools are held at one thread whatever the cluster's environment (cases are
    the parallelism; a threaded BLAS oversubscribes the cores).
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return [compute_shared(case, shared) for case in cases]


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
