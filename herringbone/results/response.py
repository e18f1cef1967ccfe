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

import numpy as np
import xarray as xr

from herringbone.results.base import DatasetResult
from herringbone.results.metadata import metadata_of
from herringbone.results.peaks import peak_records, summarize

# Samples per period, per highest harmonic order. The largest sample lies within
# (2 pi / 16)^2 / 8 ~ 2 % of the true maximum (Bernstein: |x''| <= l_max^2 max|x|).
SAMPLES_PER_HARMONIC = 16
NEWTON_STEPS = 3
DELTA = (2 * np.pi / SAMPLES_PER_HARMONIC) ** 2 / 8  # sampling error bound, relative
CHUNK_VALUES = 1 << 15  # samples per chunk (256 KiB of float64, stays in cache)
STEP_TOL = 1e-4  # l_max |Newton step| below which the Taylor value is exact to ~1e-12


def _waves(re_x: np.ndarray, im_x: np.ndarray, harmonics: np.ndarray, tau: np.ndarray,
           derivatives: bool = True):
    """``x``, ``x'``, ``x''`` at one ``tau`` per series (``x`` alone without ``derivatives``).

    ``re_x``, ``im_x`` (harmonic, series) contiguous; ``tau`` (series,); returns three
    (series,) arrays, or one. ``cos(l tau)``, ``sin(l tau)`` by the angle-addition recurrence.
    """
    c1, s1 = np.cos(tau), np.sin(tau)
    c, s = np.ones_like(tau), np.zeros_like(tau)
    x, dx, ddx = np.zeros_like(tau), np.zeros_like(tau), np.zeros_like(tau)
    order = 0
    for j in np.argsort(harmonics):
        while order < harmonics[j]:
            c, s = c * c1 - s * s1, s * c1 + c * s1
            order += 1
        even = re_x[j] * c - im_x[j] * s
        odd = re_x[j] * s + im_x[j] * c if derivatives else None
        x += even
        if derivatives:
            dx -= order * odd
            ddx -= order**2 * even
    return (x, dx, ddx) if derivatives else x


def _newton(re_x, im_x, harmonics, t0, h, steps=NEWTON_STEPS):
    """Refine ``t0`` (series,) to the nearby maximum of ``|x|`` (within ``h``); returns ``|x|``."""
    t = t0.copy()
    lo, hi = t0 - h, t0 + h
    for _ in range(steps):
        _, dx, ddx = _waves(re_x, im_x, harmonics, t)
        ddx[ddx == 0] = 1.0  # flat: no step (dx is zero there too, or the clip bounds it)
        t -= dx / ddx
        np.minimum(t, hi, out=t)
        np.maximum(t, lo, out=t)
    return np.abs(_waves(re_x, im_x, harmonics, t, derivatives=False))


def _refine(re_x, im_x, harmonics, t0, h, start=None):
    """``max |x|`` near ``t0`` (series,), within ``h``; returns that ``|x|``.

    One Newton step from ``start`` (default ``t0``, e.g. a parabola's vertex), then at ``t``
    with next Newton step ``s = -x'/x''`` the stationary value
    ``x + x' s / 2 = x - x'^2 / (2 x'')``, exact to ``O(x^(3) s^3)``: below ``STEP_TOL^3`` of
    ``sum_l |X_l|`` where ``l_max |s| < STEP_TOL`` (round-off). The other series get the full
    Newton steps of :func:`_newton` from ``t0``.
    """
    t = (t0 if start is None else start).copy()
    _, dx, ddx = _waves(re_x, im_x, harmonics, t)
    ddx[ddx == 0] = 1.0
    t -= dx / ddx
    np.clip(t, t0 - h, t0 + h, out=t)
    x, dx, ddx = _waves(re_x, im_x, harmonics, t)
    top = max(int(np.max(harmonics)), 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        step = -dx / ddx
        done = (top * np.abs(step) < STEP_TOL) & (np.abs(t + step - t0) <= h)
    best = np.abs(np.where(done, x + 0.5 * dx * step, x))
    rest = np.flatnonzero(~done)
    if rest.size:
        best[rest] = _newton(re_x[:, rest], im_x[:, rest], harmonics, t0[rest], h)
    return best


def _vertex(y_left, y_mid, y_right):
    """Offset of the parabola vertex through three equally spaced samples, in spacings.

    ``y_mid`` is the largest of the three, so the offset lies in [-1/2, 1/2].
    """
    curvature = y_left - 2.0 * y_mid + y_right
    step = np.zeros_like(y_mid)
    np.divide(0.5 * (y_left - y_right), curvature, out=step, where=curvature < 0)
    return np.clip(step, -0.5, 0.5, out=step)


def periodic_extremes(amplitudes: np.ndarray, harmonics: np.ndarray, axis: int = -2):
    """Max of ``|Re sum_l X_l exp(i l tau)|`` over one period.

    Parameters
    ----------
    amplitudes : ndarray of complex, harmonics along ``axis``.
    harmonics : ndarray of int, shape (harmonic,)

    Returns
    -------
    ndarray
        ``amplitudes`` with ``axis`` reduced. The waveform is sampled at ``16 l_max`` points
        per period (one real BLAS product); the largest sample's parabola through its two
        neighbours starts Newton steps on ``x'(tau) = 0`` (clipped to one sample spacing),
        and the largest sample at least a quarter of the shortest wave away from it (the
        competing lobe) is refined too where a Bernstein bound on the sampling error lets
        it win. The result is never below the sampled maximum and is the true maximum to
        round-off (checked against dense sampling), unless a third lobe comes within the
        sampling error (~2 %) of the top.
    """
    harmonics = np.asarray(harmonics)
    x = np.moveaxis(np.asarray(amplitudes, dtype=complex), axis, -1)
    shape = x.shape[:-1]
    x = np.ascontiguousarray(x.reshape(-1, x.shape[-1]))
    if x.shape[0] == 0 or harmonics.size == 0:
        return np.zeros(shape)
    top = max(int(np.max(harmonics)), 1)
    n = SAMPLES_PER_HARMONIC * top
    h = 2 * np.pi / n
    tau = h * np.arange(n)
    arg = np.outer(harmonics, tau)  # (harmonic, time)
    # Rows interleaved (cos, -sin) per harmonic to match the (re, im) pairs of the complex
    # layout, so the (series, 2 harmonic) real view of ``x`` needs no copy.
    basis = np.stack([np.cos(arg), -np.sin(arg)], axis=1).reshape(-1, n)  # (2 harmonic, time)
    pairs = x.view(float)  # (series, 2 harmonic)
    first = np.empty(x.shape[0], dtype=int)
    second = np.empty(x.shape[0], dtype=int)
    sampled = np.empty(x.shape[0])
    runner_up = np.empty(x.shape[0])
    offset = np.empty(x.shape[0])
    # Samples closer than a quarter wave of the top harmonic belong to the same lobe:
    # ``outside[i]`` is 1 at the samples of another lobe than sample i's, 0 on its own.
    gap = SAMPLES_PER_HARMONIC // 4
    lag = np.arange(n)[:, None] - np.arange(n)[None, :]
    outside = (np.abs((lag + n // 2) % n - n // 2) > gap).astype(float)  # (time, time)
    # Chunks keep the (series, time) samples in cache (large fresh arrays cost page faults).
    chunk = max(1, CHUNK_VALUES // n)
    buffer = np.empty((min(chunk, x.shape[0]), n))
    for lo in range(0, x.shape[0], chunk):
        part = pairs[lo : lo + chunk]
        # One real product with inner size 2 L is several times faster than a complex one.
        wave = buffer[: part.shape[0]]
        np.matmul(part, basis, out=wave)
        np.abs(wave, out=wave)  # (series, time)
        i1 = np.argmax(wave, axis=1)
        # Gathers by flat index (np.take on 1-D is several times cheaper than 2-D indexing).
        flat, base = wave.reshape(-1), n * np.arange(wave.shape[0])
        top_value = flat.take(base + i1)
        sampled[lo : lo + chunk] = top_value
        offset[lo : lo + chunk] = _vertex(
            flat.take(base + (i1 - 1) % n), top_value, flat.take(base + (i1 + 1) % n)
        )
        others = outside.take(i1, axis=0)  # (series, time); |x| >= 0: zeros hide the 1st lobe
        np.multiply(others, wave, out=others)
        i2 = np.argmax(others, axis=1)
        first[lo : lo + chunk], second[lo : lo + chunk] = i1, i2
        runner_up[lo : lo + chunk] = others.reshape(-1).take(base + i2)
    re_x, im_x = np.ascontiguousarray(x.real.T), np.ascontiguousarray(x.imag.T)
    # The parabola's vertex starts within ~1e-3 rad of the top: after one Newton step the
    # next is ~1e-7 rad, small enough for the Taylor value (two waveform evaluations, not
    # four); the few others get full Newton steps from the sample.
    t0 = tau[first]
    best = np.maximum(sampled, _refine(re_x, im_x, harmonics, t0, h, t0 + h * offset))
    # The competing lobe needs refining only where it could win: a lobe of maximum M2 has a
    # sample within h / 2 of its top, at least M2 - DELTA max|x| (Bernstein), and
    # max|x| <= sampled / (1 - DELTA).
    bound = runner_up + DELTA * sampled / (1 - DELTA)
    need = np.flatnonzero(bound >= best)
    if need.size:
        best[need] = np.maximum(
            best[need],
            _refine(re_x[:, need], im_x[:, need], harmonics, tau[second[need]], h),
        )
    return best.reshape(shape)


def rms(amplitudes: np.ndarray, axis: int = -2) -> np.ndarray:
    """True RMS of the fluctuating part, ``sqrt(sum_l |X_l|^2 / 2)``."""
    return np.sqrt(0.5 * np.sum(np.abs(amplitudes) ** 2, axis=axis))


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
    data = {
        "mesh_force": (("mesh_frequency", "harmonic", "mesh"), mesh_force),
        "mesh_deflection": (("mesh_frequency", "harmonic", "mesh"), mesh_deflection),
        "force_max": (("mesh_frequency", "mesh"), force_max),
        "force_rms": (("mesh_frequency", "mesh"), rms(mesh_force, axis=1)),
        "dynamic_factor": (
            ("mesh_frequency", "mesh"),
            1.0 + force_max / static_load if static_load > 0 else np.full_like(force_max, np.nan),
        ),
        "dte_max": (("mesh_frequency", "mesh"), dte_max),
    }
    coords = {
        "mesh_frequency": np.asarray(mesh_frequency_hz, dtype=float),
        "harmonic": np.asarray(harmonics, dtype=int),
        "mesh": list(meshes.labels),
        "kind": ("mesh", meshes.kind.astype(str)),
        "planet": ("mesh", meshes.planet.astype(int)),
        "side": ("mesh", meshes.side.astype(str)),
    }
    ds = xr.Dataset(data, coords=coords)
    ds["mesh_frequency"].attrs["units"] = "Hz"
    ds["force_max"].attrs.update(units="N", long_name="maximum dynamic mesh force over a period")
    ds["force_rms"].attrs.update(units="N", long_name="RMS dynamic mesh force, sqrt(sum|F_l|^2/2)")
    ds["dte_max"].attrs.update(units="m", long_name="maximum dynamic transmission error")
    ds.attrs.update(
        {
            "gear_set": model.gear_set.name,
            "static_mesh_load_n": float(static_load),
            "rms_convention": "sqrt(sum_l |F_l|^2 / 2) (Sondkar Eq. 4.15 omits the 1/2)",
        }
    )
    ds.attrs.update(attrs or {})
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
