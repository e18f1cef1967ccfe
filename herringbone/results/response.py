"""Forced-response results over a mesh-frequency sweep, backed by :class:`xarray.Dataset`.

Dimensions ``mesh_frequency`` (Hz), ``harmonic`` (order l) and ``mesh`` (``sp1L`` ...),
with mesh coordinates ``kind``, ``planet`` and ``side``. Every analysis (LTI, gyroscopic,
time-varying) returns this layout, so comparisons and plots treat them alike.

Conventions: dynamic mesh force ``F_j(t) = Re sum_l F_jl exp(i l w_m t)`` (the mean
load ``W`` excluded); ``force_max`` is ``max_t |F_j(t)|`` over one mesh period,
``force_rms`` is the true RMS ``sqrt(sum_l |F_jl|^2 / 2)`` (Sondkar's Eq. 4.15 omits the
1/2; multiply by sqrt(2) to compare), ``dynamic_factor`` is ``1 + force_max / W``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import xarray as xr
from xarray.indexes import PandasIndex

from herringbone.results.base import DatasetResult
from herringbone.results.metadata import metadata_of
from herringbone.results.peaks import peak_records, summarize
from herringbone.results.periodic_max import periodic_extremes

__all__ = ["ResponseResult", "periodic_extremes", "response_dataset", "rms"]


def rms(amplitudes: np.ndarray, axis: int = -2) -> np.ndarray:
    """True RMS of the fluctuating part, ``sqrt(sum_l |X_l|^2 / 2)``.

    Summed as ``sum_l Re^2 + sum_l Im^2``, harmonic by harmonic: no ``|X_l|`` and no
    temporaries of the input's size (the same bits whatever the memory layout).
    """
    a = np.moveaxis(np.asarray(amplitudes), axis, 0)  # (harmonic, ...)
    if not np.iscomplexobj(a):
        return np.sqrt(0.5 * _sum_of_squares(a))
    if a.ndim > 1 and a.strides[-1] == a.itemsize:  # Re, Im interleaved in one real view
        total = _sum_of_squares(a.view(a.real.dtype))
        sums = total[..., 0::2] + total[..., 1::2]
    else:
        sums = _sum_of_squares(a.real)
        sums += _sum_of_squares(a.imag)
    sums *= 0.5
    return np.sqrt(sums, out=sums)[()]  # a scalar for 1-D input


def _sum_of_squares(x: np.ndarray) -> np.ndarray:
    """``sum_h x[h]^2`` accumulated in order of ``h``, shape ``x.shape[1:]``."""
    total = np.zeros(x.shape[1:])
    square = np.empty(x.shape[1:])
    for h in range(x.shape[0]):
        np.multiply(x[h], x[h], out=square)
        total += square
    return total


@lru_cache(maxsize=32)
def _fixed_coordinates(labels: tuple, kind: tuple, planet: tuple, side: tuple,
                       harmonics: tuple) -> xr.Coordinates:
    """The ``harmonic`` and ``mesh`` coordinates (with their indexes) and the mesh's
    ``kind``, ``planet`` and ``side``: the same for every sweep of a gear set, built once."""
    return xr.Coordinates({
        "harmonic": np.asarray(harmonics, dtype=int),
        "mesh": list(labels),
        "kind": ("mesh", np.asarray(kind).astype(str)),
        "planet": ("mesh", np.asarray(planet).astype(int)),
        "side": ("mesh", np.asarray(side).astype(str)),
    })


def _coordinates(meshes, mesh_frequency_hz, harmonics) -> tuple[dict, dict]:
    """Coordinate variables and their indexes: ``mesh_frequency`` (Hz), ``harmonic``,
    ``mesh`` and the mesh's ``kind``, ``planet`` and ``side``."""
    fixed = _fixed_coordinates(
        tuple(meshes.labels), tuple(meshes.kind.tolist()), tuple(meshes.planet.tolist()),
        tuple(meshes.side.tolist()), tuple(int(h) for h in harmonics))
    f = np.asarray(mesh_frequency_hz, dtype=float)
    frequency = PandasIndex(f, "mesh_frequency")
    variables = frequency.create_variables(
        {"mesh_frequency": xr.Variable("mesh_frequency", f, {"units": "Hz"})})
    indexes = {"mesh_frequency": frequency, **fixed.xindexes}
    for name, var in fixed.variables.items():  # values copied: each dataset owns its own
        variables[name] = var.copy(deep=name not in indexes)
    return variables, indexes


def _private_constructor():
    """xarray's internal ``Dataset._construct_direct`` (present from 2024.1 to 2026.9 with the
    same signature), or None."""
    return getattr(xr.Dataset, "_construct_direct", None)


def _dataset(data: dict, coords: dict, indexes: dict, attrs: dict) -> xr.Dataset:
    """``xr.Dataset(data, coords)`` from variables whose dimensions agree and prebuilt
    indexes, without xarray's re-validation and alignment (a third of a millisecond a
    sweep); the public constructor where that entry point is missing."""
    construct = _private_constructor()
    if construct is not None:
        dims: dict = {}
        for var in (*coords.values(), *data.values()):
            dims.update(var.sizes)
        try:
            return construct({**coords, **data}, set(coords), dims=dims, attrs=attrs,
                             indexes=indexes)
        except TypeError:  # pragma: no cover - a private signature changed: the public path
            pass
    ds = xr.Dataset(data, coords=xr.Coordinates(coords, indexes=indexes))
    ds.attrs.update(attrs)
    return ds


def response_dataset(
    model,
    mesh_frequency_hz: np.ndarray,
    harmonics: np.ndarray,
    mesh_force: np.ndarray,
    mesh_deflection: np.ndarray,
    static_load: float,
    attrs: dict | None = None,
    mesh_stiffness: np.ndarray | None = None,
) -> xr.Dataset:
    """Assemble the standard response dataset.

    Parameters
    ----------
    mesh_frequency_hz : ndarray, shape (mesh_frequency,)
    harmonics : ndarray of int, shape (harmonic,)
    mesh_force : ndarray of complex, shape (mesh_frequency, harmonic, mesh)
        Dynamic mesh force harmonics ``F_jl``, N.
    mesh_deflection : ndarray of complex, shape (mesh_frequency, harmonic, mesh)
        Dynamic transmission error (mesh deflection ``p = V q - e``) harmonics, m.
    static_load : float
        Mean normal load of one mesh ``W``, N.
    mesh_stiffness : ndarray, shape (mesh,), optional
        Given (linear time-invariant paths, where ``mesh_force = k_j * mesh_deflection``
        with constant ``k_j > 0``): ``dte_max`` is ``force_max / k_j``, exact because
        ``max_t |k_j p_j(t)| = k_j max_t |p_j(t)|``, which halves the periodic-maximum work.
    """
    meshes = model.meshes
    force_max = periodic_extremes(mesh_force, harmonics, axis=1)
    k = None if mesh_stiffness is None else np.asarray(mesh_stiffness, dtype=float)
    if k is not None and (k.shape != force_max.shape[-1:] or not (k > 0).all()):
        k = None  # not a positive constant per mesh: sample the deflection itself
    dte_max = (force_max / k if k is not None
               else periodic_extremes(mesh_deflection, harmonics, axis=1))
    # Variables built directly (attributes included) and one Dataset call: no per-variable
    # DataArray round trips afterwards.
    sweep, per_mesh = ("mesh_frequency", "harmonic", "mesh"), ("mesh_frequency", "mesh")
    data = {
        "mesh_force": xr.Variable(sweep, mesh_force),
        "mesh_deflection": xr.Variable(sweep, mesh_deflection),
        "force_max": xr.Variable(per_mesh, force_max, {
            "units": "N", "long_name": "maximum dynamic mesh force over a period"}),
        "force_rms": xr.Variable(per_mesh, rms(mesh_force, axis=1), {
            "units": "N", "long_name": "RMS dynamic mesh force, sqrt(sum|F_l|^2/2)"}),
        "dynamic_factor": xr.Variable(
            per_mesh,
            1.0 + force_max / static_load if static_load > 0 else np.full_like(force_max, np.nan),
        ),
        "dte_max": xr.Variable(per_mesh, dte_max, {
            "units": "m", "long_name": "maximum dynamic transmission error"}),
    }
    coords, indexes = _coordinates(meshes, mesh_frequency_hz, harmonics)
    ds = _dataset(data, coords, indexes, {
        "gear_set": model.gear_set.name,
        "static_mesh_load_n": float(static_load),
        "rms_convention": "sqrt(sum_l |F_l|^2 / 2) (Sondkar Eq. 4.15 omits the 1/2)",
        **(attrs or {}),
    })
    return ds


class ResponseResult(DatasetResult):
    """A response dataset: :meth:`table`, :meth:`to_json`, :meth:`to_csv`, :meth:`save` /
    :meth:`load` (netCDF), :meth:`plot` (plot module)."""

    def to_json_dict(self) -> dict:
        ds = self.dataset
        out = {
            "metadata": metadata_of(ds),
            "mesh_frequency_hz": ds["mesh_frequency"].values.tolist(),
            "meshes": [str(m) for m in ds["mesh"].values],
            "force_max_n": ds["force_max"].values.tolist(),
            "force_rms_n": ds["force_rms"].values.tolist(),
            "dynamic_factor": ds["dynamic_factor"].values.tolist(),
        }
        if "peak_fields" in ds.attrs:
            out["peaks"] = peak_records(ds)
        for key in ("operating_speed_rpm", "operating_mesh_frequency_hz"):  # if set
            if key in ds.attrs:
                out[key] = float(ds.attrs[key])
        return out

    def to_csv(self) -> str:
        """Long table: one row per (mesh frequency, mesh)."""
        ds = self.dataset
        lines = ["mesh_frequency_hz,mesh,force_max_n,force_rms_n,dynamic_factor,dte_max_m"]
        for i, f in enumerate(ds["mesh_frequency"].values):
            for j, m in enumerate(ds["mesh"].values):
                lines.append(
                    f"{f:.6g},{m},{ds['force_max'].values[i, j]:.6g},"
                    f"{ds['force_rms'].values[i, j]:.6g},{ds['dynamic_factor'].values[i, j]:.6g},"
                    f"{ds['dte_max'].values[i, j]:.6g}"
                )
        return "\n".join(lines) + "\n"

    def table(self) -> str:
        """Summary per mesh over the sweep, then the resonance peaks (one row per resonance)."""
        ds = self.dataset
        f = ds["mesh_frequency"].values
        stagger = ds.attrs.get("stagger_deg", float("nan"))
        lines = [
            f"{ds.attrs.get('gear_set', '')}: {ds.attrs.get('analysis', 'forced response')}, "
            f"method {ds.attrs.get('method', '?')}, stagger {stagger:g} deg, "
            f"{f.size} mesh frequencies {f.min():g}-{f.max():g} Hz",
            f"static mesh load W = {ds.attrs.get('static_mesh_load_n', float('nan')):.1f} N; "
            f"RMS = {ds.attrs.get('rms_convention', 'sqrt(sum |F_l|^2 / 2)')}",
            "",
            f"{'mesh':<6} {'max F (N)':>10} {'at f_m (Hz)':>12} {'max K_D':>8} "
            f"{'max F_rms (N)':>14}",
        ]
        fmax, frms, kd = (ds[v].values for v in ("force_max", "force_rms", "dynamic_factor"))
        for j, mesh in enumerate(ds["mesh"].values):
            i = int(np.argmax(fmax[:, j]))
            lines.append(
                f"{mesh!s:<6} {fmax[i, j]:>10.1f} {f[i]:>12.1f} {_kd(kd[:, j], 8)} "
                f"{frms[:, j].max():>14.1f}"
            )
        peaks = summarize(peak_records(ds))
        lines += ["", "resonance peaks (reference meshes of planet 1)"]
        if not peaks:
            lines.append("  none found")
        else:
            lines.append(
                f"{'f_m (Hz)':>9} {'l':>2} {'mode (Hz)':>10}  {'family':<22} {'(Sondkar)':<20} "
                f"{'symmetry':<13} {'max F (N)':>9} {'K_D':>6}  meshes"
            )
            for p in peaks:
                nan = float("nan")
                lines.append(
                    f"{p['mesh_frequency_hz']:>9.1f} {p.get('harmonic', '-')!s:>2} "
                    f"{p.get('mode_frequency_hz', nan):>10.1f}  {p.get('family', '-'):<22} "
                    f"{p.get('dissertation_name', '-'):<20} {p.get('symmetry', '-'):<13} "
                    f"{p.get('force_max_n', nan):>9.1f} "
                    f"{_kd(np.array([p.get('dynamic_factor', nan)], dtype=float), 6)}  "
                    f"{' '.join(p['meshes'])}"
                )
        return "\n".join(lines) + "\n"

    def element_forces_table(self) -> str:
        """Static, dynamic and peak planet-bearing and support loads per element and component
        (:mod:`herringbone.results.element_force`)."""
        from herringbone.results.element_force import element_force_table

        return element_force_table(self._with_elements())

    def element_forces_csv(self) -> str:
        """One row per (mesh frequency, element, component): static, dynamic, peak."""
        from herringbone.results.element_force import element_force_csv

        return element_force_csv(self._with_elements())

    def element_forces_json_dict(self) -> dict:
        """``metadata``, ``mesh_frequency_hz`` and one ``rows`` entry per element component."""
        from herringbone.results.element_force import element_force_json

        return element_force_json(self._with_elements())

    def _with_elements(self):
        if "element_force" not in self.dataset:
            from herringbone.errors import ConfigError

            raise ConfigError("--element-forces", "this result holds no element forces")
        return self.dataset

    def plot(self, title: str | None = None):
        """Figure of force and dynamic factor against mesh frequency (see plot module)."""
        from herringbone.plot.response import plot_response

        return plot_response(self, title)


def _kd(values: np.ndarray, width: int) -> str:
    """The largest dynamic factor, or '-' where it is undefined throughout (no static mesh
    load: ``operating.input_torque = 0``)."""
    finite = values[np.isfinite(values)]
    return f"{finite.max():>{width}.3f}" if finite.size else f"{'-':>{width}}"
