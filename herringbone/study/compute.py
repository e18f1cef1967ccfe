"""Compute one case: build its gear set and model, run its analyses, evaluate its metrics.

:func:`compute_case` is what a worker (process pool or Dask) runs. It never raises for a
problem of the case itself: any error (an invalid parameter, a failed analysis, an analysis
module that is not installed) is returned as a failed case with its message, so one bad
case never stops a study.
"""

from __future__ import annotations

import os
import socket
import time
import traceback
import warnings
from dataclasses import dataclass, field
from datetime import UTC, datetime
from functools import cached_property

import numpy as np
import xarray as xr

from herringbone.errors import ArrangementNote, HerringboneError
from herringbone.study.cases import Case, case_gear_set
from herringbone.study.metrics import METRICS
from herringbone.study.schema import Analyses, MetricSpec


class AnalysisUnavailable(HerringboneError):
    """An analysis module the study asks for is not installed or not importable."""


@dataclass(frozen=True)
class CaseTask:
    """Everything a worker needs for one case (picklable, no file access)."""

    case: Case
    base: dict
    analyses: Analyses
    metrics: tuple[MetricSpec, ...]
    study_hash: str = ""
    run_id: str = ""


@dataclass(eq=False)
class CaseContext:
    """A case's model with lazily computed, cached analyses (each run at most once)."""

    gear_set: object
    analyses: Analyses
    curves: dict = field(default_factory=dict)

    @cached_property
    def model(self):
        from herringbone.model.assembly import build_model

        return build_model(self.gear_set)

    @cached_property
    def load_sharing(self):
        """K_gamma of the case (mesh space only; the error-free model is shared by cases)."""
        from herringbone.analysis.load_sharing import k_gamma
        from herringbone.units import to_si

        spec = self.analyses.load_sharing
        if spec is None:
            raise HerringboneError("load_sharing: no [analyses.load_sharing] in the study")
        torque = None if spec.torque is None else to_si(
            spec.torque, "torque", "analyses.load_sharing.torque")
        angle = to_si(spec.angle, "angle", "analyses.load_sharing.angle")
        return k_gamma(self.gear_set, torque, angle)

    @cached_property
    def error_response(self):
        """Error-induced dynamics of the case (the error-free receptances are shared)."""
        from herringbone.analysis.error_response import error_response
        from herringbone.units import to_si

        spec = self.analyses.error_response
        if spec is None:
            raise HerringboneError("error_response: no [analyses.error_response] in the study")
        torque = None if spec.torque is None else to_si(
            spec.torque, "torque", "analyses.error_response.torque")
        result = error_response(self.gear_set, spec.mesh_frequency_hz.array(),
                                mesh_model=spec.mesh_model, sidebands=spec.sidebands,
                                torque=torque)
        ds = result.dataset
        self.curves["error_frequency_hz"] = (("error_frequency",), ds["mesh_frequency"].values)
        self.curves["error_k_gamma_dynamic"] = (("error_frequency",),
                                                ds["k_gamma_dynamic"].values)
        return result

    @cached_property
    def modes(self):
        from herringbone.api import modal_analysis

        modes = modal_analysis(self.model)
        elastic = modes.elastic
        self.curves["modes_frequency_hz"] = (("mode",), modes.frequency_hz[elastic])
        self.curves["modes_family"] = (("mode",), modes.family[elastic].astype(str))
        return modes

    @cached_property
    def response(self):
        from herringbone.analysis.response import forced_response

        spec = self.analyses.response
        if spec is None:
            raise HerringboneError("response: no [analyses.response] in the study")
        result = forced_response(
            self.model,
            spec.mesh_frequency_hz.array(),
            method=spec.method,
            modal=self.modes if spec.method == "modal" else None,
            element_forces=False,
            peaks=False,
        )
        self._keep_response("response", result.dataset)
        return result

    @cached_property
    def campbell(self):
        spec = self.analyses.campbell
        if spec is None:
            raise HerringboneError("campbell: no [analyses.campbell] in the study")
        try:
            from herringbone.analysis.campbell import campbell
        except ImportError as exc:
            raise AnalysisUnavailable(f"campbell analysis unavailable ({exc})") from None
        options = {}
        if spec.max_frequency_hz is not None:
            options["max_frequency_hz"] = spec.max_frequency_hz
        result = campbell(self.model, spec.speed_rpm.array(), modal=self.modes, **options)
        values = result.dataset["frequency_hz"].transpose("speed", "branch").values
        self.curves["campbell_speed_rpm"] = (("speed",), spec.speed_rpm.array())
        self.curves["campbell_frequency_hz"] = (("speed", "branch"), values)
        return result

    @cached_property
    def ntv(self):
        spec = self.analyses.ntv
        if spec is None:
            raise HerringboneError("ntv: no [analyses.ntv] in the study")
        try:
            from herringbone.analysis.ntv import ntv_response
        except ImportError as exc:
            raise AnalysisUnavailable(f"ntv analysis unavailable ({exc})") from None
        from herringbone.units import to_si

        torque = (
            None if spec.torque is None else to_si(spec.torque, "torque", "analyses.ntv.torque")
        )
        result = ntv_response(
            self.model,
            spec.mesh_frequency_hz.array(),
            mesh_model=spec.mesh_model,
            torque=torque,
            method=spec.method,
        )
        self._keep_response("ntv", result.dataset)
        if "separation" in result.dataset:
            sep = result.dataset["separation"].transpose("mesh_frequency", "mesh").values
            self.curves["ntv_separation"] = (("ntv_frequency", "mesh"), sep.astype(np.int8))
        return result

    def _keep_response(self, prefix: str, ds: xr.Dataset) -> None:
        """Keep the per-mesh maximum force curve for plots (small: frequency x mesh)."""
        dim = f"{prefix}_frequency"
        self.curves[f"{prefix}_frequency_hz"] = ((dim,), ds["mesh_frequency"].values)
        self.curves[f"{prefix}_force_max"] = (
            (dim, "mesh"), ds["force_max"].transpose("mesh_frequency", "mesh").values
        )
        self.curves[f"{prefix}_dynamic_factor"] = (
            (dim, "mesh"), ds["dynamic_factor"].transpose("mesh_frequency", "mesh").values
        )
        self.curves.setdefault("mesh", (("mesh",), ds["mesh"].values.astype(str)))
        self.curves.setdefault("mesh_kind", (("mesh",), ds["kind"].values.astype(str)))
        self.curves.setdefault("mesh_side", (("mesh",), ds["side"].values.astype(str)))


def printable(text: str) -> str:
    """``text`` with NUL characters written as ``\\x00`` (netCDF text cannot hold them)."""
    return text.replace("\x00", "\\x00")


def _error_message(exc: BaseException) -> str:
    if isinstance(exc, HerringboneError):
        return printable(str(exc))
    return printable(f"{type(exc).__name__}: {exc}")


def compute_case(task: CaseTask) -> xr.Dataset:
    """Run one case; returns its result dataset (never raises for a case error).

    Returns
    -------
    xarray.Dataset
        One 0-d variable per metric (NaN when failed) plus the kept curves
        (``modes_frequency_hz`` (mode), ``response_force_max`` (response_frequency, mesh) ...);
        attrs ``case``, ``status`` ("ok" or "failed"), ``error``, ``traceback``, ``started``,
        ``finished`` (ISO 8601 UTC), ``elapsed_s`` (wall), ``cpu_s`` (the worker process's
        CPU time for the case), ``host``, ``pid``, ``run_id``, ``study_hash``.
    """
    started = datetime.now(UTC)
    t0, c0 = time.perf_counter(), time.process_time()
    values = {m.label: np.nan for m in task.metrics}
    status, error, trace = "ok", "", ""
    ctx = None
    try:
        # Arrangement notes (the rigid-body note ...) are the base set's: the driver says them
        # once (runner.say_base_notes), not every worker once more.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ArrangementNote)
            gear_set = case_gear_set(task.base, task.case)
            ctx = CaseContext(gear_set, task.analyses)
            for name in task.analyses.enabled():  # every requested analysis, metric or not
                getattr(ctx, name)
            for spec in task.metrics:
                values[spec.label] = float(METRICS[spec.kind].compute(ctx, spec))
    except Exception as exc:  # a failing case is recorded, never raised
        status, error = "failed", _error_message(exc)
        trace = printable("".join(traceback.format_exception(exc)[-6:]))
        values = {m.label: np.nan for m in task.metrics}
    data = {name: ((), value) for name, value in values.items()}
    if ctx is not None and status == "ok":
        data.update({k: v for k, v in ctx.curves.items() if k not in ("mesh",)})
    coords = {}
    if ctx is not None and status == "ok" and "mesh" in ctx.curves:
        coords["mesh"] = ctx.curves["mesh"][1]
        for key in ("mesh_kind", "mesh_side"):
            coords[key] = data.pop(key)
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        case=int(task.case.id),
        status=status,
        error=error,
        traceback=trace,
        started=started.isoformat(),
        finished=datetime.now(UTC).isoformat(),
        elapsed_s=float(time.perf_counter() - t0),
        cpu_s=float(time.process_time() - c0),
        host=socket.gethostname(),
        pid=int(os.getpid()),
        run_id=task.run_id,
        study_hash=task.study_hash,
    )
    if ctx is not None:  # the run metadata of every result, for this case's gear set
        ds.attrs.update({k: v for k, v in case_metadata(ctx.gear_set, task.analyses).items()
                         if k not in ds.attrs})
    return ds


def case_metadata(gear_set, analyses) -> dict:
    """:func:`herringbone.results.metadata.run_metadata` of one study case (or the base)."""
    from herringbone.results.metadata import run_metadata

    return run_metadata(gear_set, analysis="design-study case",
                        method=", ".join(analyses.enabled()) or "none",
                        speed="as each analysis of the study takes it (docs/studies.md)")
