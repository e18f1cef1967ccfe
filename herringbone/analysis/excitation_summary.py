"""What the analyses get as mesh excitation, per mesh type, with where it came from.

Data object behind ``herringbone excitation CONFIG`` and the demo section: mean stiffness
(given or ISO 6336-1), contact ratios, static load, stiffness and transmission-error harmonics
of one sun-planet and one ring-planet mesh (unphased: mesh phase ``Gamma_j`` of docs/model.md
section 8 is applied by :mod:`herringbone.analysis.excitation`).
"""

from __future__ import annotations

from dataclasses import dataclass

from herringbone.excitation.gear_set import MESH_TYPES, contact_ratios
from herringbone.excitation.harmonics import Harmonics
from herringbone.excitation.mesh_excitation import MeshTypeExcitation
from herringbone.model.stiffness import mesh_stiffness_details
from herringbone.results.base import strict_json
from herringbone.results.labels import MESH_TYPE_NAMES

__all__ = ["ExcitationSummary", "MeshTypeSummary", "excitation_summary"]

NAMES = MESH_TYPE_NAMES


@dataclass(frozen=True, eq=False)
class MeshTypeSummary:
    """One mesh type: its excitation, mean stiffness record and contact ratios."""

    kind: str
    excitation: MeshTypeExcitation
    mean: object  # herringbone.model.stiffness.MeanMeshStiffness
    eps_alpha: float
    eps_beta: float

    @property
    def name(self) -> str:
        return NAMES[self.kind]


@dataclass(frozen=True, eq=False)
class ExcitationSummary:
    """Excitation of every mesh type of a model.

    Attributes
    ----------
    name : str
        Gear-set name.
    table_path : str
        Config table the excitation comes from (``excitation`` or a load case).
    torque : float
        Input torque (N m) of the static load.
    meshes : dict of str to MeshTypeSummary
        Keyed ``"sp"``, ``"rp"``.
    """

    name: str
    table_path: str
    torque: float
    meshes: dict[str, MeshTypeSummary]

    # ------------------------------------------------------------------ export
    def to_json_dict(self) -> dict:
        """Plain-JSON dict (SI units; the keys name the units in lower case, as every other
        command's JSON: ``torque_nm``, ``static_load_n``, ``mean_stiffness_n_per_m``)."""

        def harmonics(series: Harmonics, unit: str) -> list[dict]:
            return [
                {"harmonic": i + 1, f"amplitude_{unit}": float(a), "phase_rad": float(p)}
                for i, (a, p) in enumerate(zip(series.amplitudes, series.phases, strict=True))
            ]

        out = {"gear_set": self.name, "excitation": self.table_path,
               "torque_nm": self.torque, "mesh_types": {}}
        for m in self.meshes.values():
            iso = m.mean.iso
            out["mesh_types"][m.name] = {
                "mean_stiffness_n_per_m": m.mean.value,
                "mean_stiffness_source": m.mean.source,
                "mean_stiffness_field": m.mean.field,
                "iso6336": {
                    "c_prime_n_per_mm_um": iso.c_prime_iso,
                    "c_gamma_alpha_n_per_mm_um": iso.c_gamma_alpha_iso,
                    "load_factor": iso.load_factor,
                    "transverse_n_per_m": iso.mesh_stiffness,
                    "normal_n_per_m": iso.mesh_stiffness_normal,
                },
                "eps_alpha": m.eps_alpha,
                "eps_beta": m.eps_beta,
                "static_load_n": m.excitation.static_load,
                "stiffness_source": m.excitation.stiffness_source,
                "stiffness_csv_mean_n_per_m": m.excitation.csv_mean,
                "stiffness_harmonics": harmonics(m.excitation.stiffness, "n_per_m"),
                "transmission_error_source": m.excitation.te_source,
                "transmission_error_harmonics": harmonics(m.excitation.transmission_error, "m"),
            }
        return out

    def to_json(self) -> str:
        return strict_json(self.to_json_dict(), indent=2)

    def to_csv(self) -> str:
        """Long table: one row per (mesh type, quantity, harmonic), SI units."""
        lines = ["mesh_type,quantity,harmonic,amplitude,phase_rad,source"]
        for m in self.meshes.values():
            e = m.excitation
            for quantity, series, source in (("stiffness_N_per_m", e.stiffness,
                                              e.stiffness_source),
                                             ("transmission_error_m", e.transmission_error,
                                              e.te_source)):
                for order, (a, ph) in enumerate(zip(series.amplitudes, series.phases,
                                                    strict=True), start=1):
                    lines.append(f"{m.name},{quantity},{order},{a:.9g},{ph:.9g},\"{source}\"")
        return "\n".join(lines) + "\n"

    def _repr_html_(self) -> str:
        import html

        return f"<pre>{html.escape(self.table())}</pre>"

    def table(self) -> str:
        """Human-readable text: per mesh type, then the harmonics side by side."""
        kinds = list(self.meshes)
        lines = [f"Mesh excitation of {self.name} ({self.table_path}; static load at "
                 f"{self.torque:g} N m input torque)", ""]
        head = f"{'':34s}" + "".join(f"{NAMES[k]:>18s}" for k in kinds)
        rows = [
            ("mean stiffness (N/um)", lambda m: f"{m.mean.value / 1e6:.2f}"),
            ("  obtained", lambda m: m.mean.source),
            ("  ISO 6336-1, normal (N/um)",
             lambda m: f"{m.mean.iso.mesh_stiffness_normal / 1e6:.2f}"),
            ("  ISO 6336-1, transverse (N/um)",
             lambda m: f"{m.mean.iso.mesh_stiffness / 1e6:.2f}"),
            ("  ISO c' (N/(mm um))", lambda m: f"{m.mean.iso.c_prime_iso:.3f}"),
            ("  ISO c_gamma_alpha (N/(mm um))", lambda m: f"{m.mean.iso.c_gamma_alpha_iso:.3f}"),
            ("profile contact ratio eps_alpha", lambda m: f"{m.eps_alpha:.4f}"),
            ("face contact ratio eps_beta", lambda m: f"{m.eps_beta:.4f}"),
            ("static mesh load W (N)", lambda m: f"{m.excitation.static_load:.1f}"),
        ]
        lines.append(head)
        for label, cell in rows:
            lines.append(f"{label:34s}" + "".join(f"{cell(self.meshes[k]):>18s}" for k in kinds))
        lines.append("")
        for k in kinds:
            e = self.meshes[k].excitation
            lines.append(f"{NAMES[k]} stiffness harmonics: {e.stiffness_source}")
            if e.csv_mean is not None:
                lines.append(f"  (the CSV waveform's mean, {e.csv_mean / 1e6:.2f} N/um, is not "
                             "used: the mean is the one above)")
            lines.append(f"{NAMES[k]} transmission error: {e.te_source}")
        for title, attr, unit, scale in (
            ("stiffness harmonics", "stiffness", "N/um", 1e-6),
            ("transmission-error harmonics", "transmission_error", "um", 1e6),
        ):
            lines += ["", f"{title} ({unit}, rad): amp_l cos(l tau + phase_l)"]
            lines.append(f"{'l':>3s}" + "".join(f"{NAMES[k] + ' amp':>20s}{'phase':>9s}"
                                                  for k in kinds))
            series = {k: getattr(self.meshes[k].excitation, attr) for k in kinds}
            n = max(s.n_harmonics for s in series.values())
            if n == 0:
                lines.append("  (none)")
            for order in range(1, n + 1):
                cells = []
                for k in kinds:
                    s = series[k].truncated(n)
                    cells.append(f"{scale * s.amplitudes[order - 1]:20.4f}"
                                 f"{s.phases[order - 1]:9.3f}")
                lines.append(f"{order:3d}" + "".join(cells))
        return "\n".join(lines)

    def plot(self):
        """k(t) and TE(t) over one mesh cycle and their harmonic amplitudes (a Figure)."""
        from herringbone.excitation.plot import plot_excitation

        stiffness = {m.name: m.excitation.stiffness for m in self.meshes.values()}
        te = {m.name: m.excitation.transmission_error for m in self.meshes.values()}
        return plot_excitation(stiffness=stiffness, transmission_error=te, n_cycles=1.0,
                               title=f"{self.name}: mesh excitation ({self.table_path}, "
                                     f"{self.torque:g} N m)")


def excitation_summary(model, torque: float | None = None) -> ExcitationSummary:
    """Excitation per mesh type as the analyses use it.

    Parameters
    ----------
    model : herringbone.model.assembly.Model
    torque : float or None
        Input torque, N m: selects a load case where the config has them, and sets the static
        load; None: the base excitation at the operating torque.

    Returns
    -------
    ExcitationSummary

    Examples
    --------
    >>> from herringbone.api import build_model, load_gear_set
    >>> s = excitation_summary(build_model(load_gear_set("example:sondkar2012")), torque=1000.0)
    >>> s.table_path, round(float(s.meshes["sp"].excitation.stiffness.amplitudes[0]) / 1e6, 2)
    ('excitation.load_cases.1', 32.08)
    """
    from herringbone.units import optional_si

    excitation = model.mesh_excitation(torque=optional_si(torque, "torque", "torque"))
    details = mesh_stiffness_details(model.gear_set, model.geometry)
    ratios = contact_ratios(model.geometry)
    meshes = {kind: MeshTypeSummary(kind, excitation.mesh_types[kind], details[kind],
                                    *ratios[kind])
              for kind in MESH_TYPES}
    return ExcitationSummary(model.gear_set.name, excitation.table, excitation.torque, meshes)
