"""Housing-sensor spectrum results, backed by an :class:`xarray.Dataset`.

Dims ``line`` (one per mesh harmonic ``l`` and carrier sideband ``n``: ``harmonic``,
``sideband``, ``frequency_hz``, ``amplitude_n``, ``phase_rad``) and ``frequency`` (coincident
lines summed: ``spectrum_n``). Attributes name the mesh, carrier and planet-pass frequencies.
"""

from __future__ import annotations

import numpy as np

from herringbone.results.base import DatasetResult

# Lines below this fraction of the strongest are round-off of lines that cancel (e.g. the
# non-planet-pass sidebands of a full 360 deg window, ~1e-11 of the mesh line).
ROUND_OFF = 1e-9


class FixedSensorResult(DatasetResult):
    """Spectrum lines a housing-fixed transducer sees; export and draw like other results."""

    def strongest(self, count: int = 12) -> list[dict]:
        """The ``count`` strongest spectrum frequencies, with their carrier order; lines below
        :data:`ROUND_OFF` of the strongest (round-off of cancelled lines) are left out."""
        ds = self.dataset
        amp = ds["spectrum_n"].values
        f = ds["frequency"].values
        f_c = float(ds.attrs["carrier_frequency_hz"])
        floor = ROUND_OFF * float(np.max(amp, initial=0.0))
        out = []
        for k in np.argsort(-amp, kind="stable")[:count]:
            if not amp[k] > floor:
                break
            out.append(
                {
                    "frequency_hz": float(f[k]),
                    "carrier_order": float(f[k] / f_c),
                    "amplitude_n": float(amp[k]),
                }
            )
        return out

    def to_json_dict(self) -> dict:
        ds = self.dataset
        attrs = {k: (float(v) if isinstance(v, (int, float, np.floating)) else str(v))
                 for k, v in ds.attrs.items()}
        return {
            **attrs,
            "frequency_hz": ds["frequency"].values.tolist(),
            "spectrum_n": ds["spectrum_n"].values.tolist(),
            "lines": [
                {
                    "harmonic": int(ds["harmonic"].values[i]),
                    "sideband": int(ds["sideband"].values[i]),
                    "frequency_hz": float(ds["frequency_hz"].values[i]),
                    "amplitude_n": float(ds["amplitude_n"].values[i]),
                    "phase_rad": float(ds["phase_rad"].values[i]),
                }
                for i in range(ds.sizes["line"])
            ],
        }

    def to_csv(self) -> str:
        ds = self.dataset
        f_c = float(ds.attrs["carrier_frequency_hz"])
        rows = ["frequency_hz,carrier_order,spectrum_n"]
        for f, a in zip(ds["frequency"].values, ds["spectrum_n"].values, strict=True):
            rows.append(f"{f:.6f},{f / f_c:.6g},{a:.6g}")
        return "\n".join(rows) + "\n"

    def table(self, count: int = 12) -> str:
        ds = self.dataset
        a = ds.attrs
        head = (
            f"{a['gear_set']}: housing sensor at {a['sensor_angle_deg']:g} deg, window "
            f"{a['window_deg']:g} deg; input {a['input_speed_rpm']:.6g} rpm, mesh "
            f"{a['mesh_frequency_hz']:.6g} Hz, carrier {a['carrier_frequency_hz']:.6g} Hz, "
            f"planet pass {a['planet_pass_frequency_hz']:.6g} Hz"
        )
        rows = [head, f"{'f (Hz)':>12} {'x f_carrier':>12} {'amplitude (N)':>14}"]
        for line in self.strongest(count):
            rows.append(
                f"{line['frequency_hz']:>12.2f} {line['carrier_order']:>12.3f} "
                f"{line['amplitude_n']:>14.4g}"
            )
        rows.append(f"(lines below {ROUND_OFF:g} of the strongest are round-off, left out)")
        return "\n".join(rows)

    def plot(self, ax=None):
        """Spectrum stems; see :func:`herringbone.plot.fixed_sensor.plot_fixed_sensor`."""
        from herringbone.plot.fixed_sensor import plot_fixed_sensor

        return plot_fixed_sensor(self, ax=ax)
