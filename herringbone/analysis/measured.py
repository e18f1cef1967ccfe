"""Measured natural modes (CSV) and their pairing with the model's modes.

CSV columns (header row; ``#`` lines are comments):

* ``frequency_hz`` (required);
* ``family`` (optional): ``rotational-axial``, ``translational-tilting``, ``planet`` (the
  names ``herringbone modes`` prints; Sondkar's ``in-phase``, ``sequentially phased``,
  ``counter-phased`` and ``IP``/``SP``/``CP`` are accepted too); empty means unknown;
* ``symmetry`` (optional): ``symmetric`` or ``antisymmetric``;
* energy shares (optional, 0-1): ``U_mesh``, ``U_sup``, ``U_pb``, ``U_conn`` (also spelt
  ``U_support``, ``U_planet_bearing``, ``U_connecting``);
* mode shape at sensor DOFs (optional): ``shape:DOF`` columns, DOF a label of the model's
  DOF map (``sun.M.x``, ``planet2.L.theta_z``), real amplitudes in any common scale.

Pairing is one-to-one (Hungarian assignment, :func:`scipy.optimize.linear_sum_assignment`)
between measured modes and the model's distinct frequencies (a degenerate pair counts once):
a pair needs the same family and symmetry where given, every given energy share within
``energy_tolerance`` and a MAC of at least ``min_mac`` where a shape is given; among the
admissible pairs the cost adds the log frequency ratio, the energy distance and ``1 - MAC``.
So modes pair by what they are, not by their index.

Energy shares that sum to 1 are shares of the total over the categories given: the model's
shares are renormalised over those categories before they are compared. Sondkar's Table 2.4
gives ``U_mesh``, ``U_sup`` and ``U_pb`` summing to 1 because his total (Eq. 2.37) counts
only these three: the connecting structure between the helices is outside it, so a mode with
connecting-structure energy is compared by the split of the rest. Shares that do not sum to
1 are fractions of the model's whole strain energy and are compared as they are.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from herringbone.analysis.modal import clusters
from herringbone.errors import ConfigError

FAMILY_NAMES = {
    **dict.fromkeys(("rotational-axial", "in-phase", "ip"), "rotational-axial"),
    **dict.fromkeys(("translational-tilting", "sequentially phased", "sequentially-phased",
                     "sp"), "translational-tilting"),
    **dict.fromkeys(("planet", "counter-phased", "cp"), "planet"),
}
ENERGY_COLUMNS = {
    "u_mesh": "mesh", "u_sup": "support", "u_support": "support", "u_pb": "planet_bearing",
    "u_planet_bearing": "planet_bearing", "u_conn": "connecting", "u_connecting": "connecting",
}
ENERGY_TOLERANCE = 0.15  # largest admissible difference of one energy share
MIN_MAC = 0.6
COMPLETE_ATOL = 0.02  # given shares summing to 1 within this: shares of their own total
MAX_LOG_RATIO = math.log(2.0)  # a model frequency beyond 2x (or 1/2x) is no partner
BIG = 1e9


@dataclass(frozen=True)
class MeasuredModes:
    """Measured modes, shape (measured,) each; ``None`` entries mean not given."""

    frequency_hz: np.ndarray
    family: tuple[str | None, ...]
    symmetry: tuple[str | None, ...]
    energy: dict[str, np.ndarray] = field(default_factory=dict)  # category -> (measured,)
    shape_dofs: tuple[str, ...] = ()
    shapes: np.ndarray | None = None  # (measured, sensor)
    source: str = ""

    def __len__(self) -> int:
        return len(self.frequency_hz)


def read_measured(source: str | Path) -> MeasuredModes:
    """Read a measured-modes CSV (path or ``example:NAME`` of the bundled data)."""
    text_source = str(source)
    if text_source.startswith("example:"):
        from importlib import resources

        name = text_source[len("example:"):]
        folder = resources.files("herringbone.config") / "examples" / "measured"
        path = folder / f"{name}.csv"
        if not path.is_file():
            raise ConfigError("--measured", f"unknown measured example {name!r}")
        return parse_measured(path.read_text(encoding="utf-8"), text_source)
    from herringbone.files import read_text

    # One line for a missing, binary, non-UTF-8, oversized or non-regular file.
    text = read_text(source, "--measured", "CSV file")
    return parse_measured(text, text_source)


def parse_measured(text: str, origin: str = "measured") -> MeasuredModes:
    """Parse the CSV text of measured modes (see the module docstring)."""
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    table = list(csv.reader(io.StringIO("\n".join(lines))))
    if len(table) < 2:
        raise ConfigError(origin, "no measured modes (need a header and one row at least)")
    header = [h.strip() for h in table[0]]
    if len(set(header)) != len(header):
        raise ConfigError(origin, f"repeated column names in the header: {', '.join(header)}")
    for n, row in enumerate(table[1:], start=1):
        if len(row) != len(header):
            raise ConfigError(f"{origin}: row {n}",
                              f"has {len(row)} values for {len(header)} columns")
    rows = [dict(zip(header, row, strict=True)) for row in table[1:]]
    if "frequency_hz" not in header:
        raise ConfigError(origin, f"needs a frequency_hz column; has {', '.join(header)}")
    known = {"frequency_hz", "family", "symmetry"} | set(ENERGY_COLUMNS)
    for h in header:
        if h.lower() not in known and not h.startswith("shape:"):
            raise ConfigError(f"{origin}: column {h!r}", "unknown column (check the spelling)")
    freq, fam, sym, energy = [], [], [], {}
    shape_dofs = tuple(h[len("shape:"):] for h in header if h.startswith("shape:"))
    shapes = []
    for n, row in enumerate(rows, start=1):
        row = {k.strip(): (v or "").strip() for k, v in row.items() if k is not None}
        where = f"{origin}: row {n}"
        freq.append(_number(row["frequency_hz"], f"{where} frequency_hz", positive=True))
        name = row.get("family", "")
        if name and name.lower() not in FAMILY_NAMES:
            raise ConfigError(f"{where} family", f"unknown family {name!r}; use "
                              "rotational-axial, translational-tilting or planet")
        fam.append(FAMILY_NAMES[name.lower()] if name else None)
        s = row.get("symmetry", "")
        if s and s not in ("symmetric", "antisymmetric"):
            raise ConfigError(f"{where} symmetry",
                              f"expected symmetric or antisymmetric, got {s!r}")
        sym.append(s or None)
        for column, category in ENERGY_COLUMNS.items():
            match = [h for h in row if h.lower() == column]
            if match and row[match[0]] != "":
                value = _number(row[match[0]], f"{where} {match[0]}")
                if not 0 <= value <= 1:
                    raise ConfigError(f"{where} {match[0]}", f"energy share {value} not in [0, 1]")
                energy.setdefault(category, np.full(len(rows), np.nan))[n - 1] = value
        if shape_dofs:
            shapes.append([_number(row[f"shape:{d}"], f"{where} shape:{d}") for d in shape_dofs])
            if not any(shapes[-1]):
                raise ConfigError(f"{where} shape:{shape_dofs[0]}",
                                  "the mode shape is zero at every sensor (no MAC)")
    return MeasuredModes(
        frequency_hz=np.array(freq),
        family=tuple(fam),
        symmetry=tuple(sym),
        energy=energy,
        shape_dofs=shape_dofs,
        shapes=np.array(shapes) if shape_dofs else None,
        source=origin,
    )


def _number(text: str, where: str, positive: bool = False) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(where, f"expected a number, got {text!r}") from None
    if not math.isfinite(value) or (positive and value <= 0):
        raise ConfigError(where, f"must be a finite{' positive' if positive else ''} number")
    return value


@dataclass(frozen=True)
class ModelGroups:
    """The model's distinct elastic frequencies: one entry per (degenerate) cluster."""

    modes: np.ndarray  # (group,) first 0-based mode index of each cluster
    members: tuple[np.ndarray, ...]  # mode indices of each cluster
    frequency_hz: np.ndarray  # (group,)
    family: np.ndarray  # (group,) str
    symmetry: np.ndarray  # (group,) str
    energy: dict[str, np.ndarray]  # category -> (group,), averaged over the cluster
    rank: np.ndarray  # (group,) position within its (family, symmetry) class, by frequency


def model_groups(modal) -> ModelGroups:
    """Collapse a :class:`~herringbone.results.modal.ModalResult` into distinct frequencies."""
    ds = modal.dataset
    omega2 = ds["omega"].values ** 2
    # Plain arrays once: indexing the dataset inside the loops costs more than the pairing.
    all_family, all_symmetry = ds["family"].values, ds["symmetry"].values
    all_energy = ds["energy"].values  # (mode, category)
    elastic = np.flatnonzero(modal.elastic)
    members = []
    for g in clusters(omega2[elastic]):
        idx = elastic[g]
        # A cluster may hold coincident modes of different classes: split by class.
        keys = [(all_family[i], all_symmetry[i]) for i in idx]
        for key in dict.fromkeys(keys):
            members.append(np.array([i for i, k in zip(idx, keys, strict=True) if k == key]))
    members.sort(key=lambda m: m[0])
    first = np.array([m[0] for m in members])
    energy = {str(c): np.array([all_energy[m, j].mean() for m in members])
              for j, c in enumerate(ds["category"].values)}
    family = all_family[first].astype(str)
    symmetry = all_symmetry[first].astype(str)
    rank = np.zeros(len(first), dtype=int)
    seen: dict[tuple, int] = {}
    for g, key in enumerate(zip(family, symmetry, strict=True)):
        rank[g] = seen.get(key, 0)
        seen[key] = rank[g] + 1
    return ModelGroups(first, tuple(members), ds["frequency_hz"].values[first], family,
                       symmetry, energy, rank)


def _energy_distance(measured: MeasuredModes, i: int, groups: ModelGroups, g: int) -> float:
    """Largest difference of an energy share. Given shares that sum to 1 are shares of the
    total over the given categories (Sondkar's Eq. 2.37 leaves the connecting structure
    out): the model's shares are renormalised over the same categories first."""
    given = {c: v[i] for c, v in measured.energy.items() if np.isfinite(v[i])}
    if not given:
        return 0.0
    model = {c: float(groups.energy[c][g]) for c in given}
    if abs(sum(given.values()) - 1.0) <= COMPLETE_ATOL:
        total = sum(model.values())
        if total <= 0.0:  # the model mode stores nothing in the given categories
            return 1.0
        model = {c: v / total for c, v in model.items()}
    return max(abs(model[c] - share) for c, share in given.items())


def _subspace_mac(measured: np.ndarray, basis: np.ndarray) -> float:
    """Largest MAC of a measured vector with any vector of a model subspace (sensor rows)."""
    q, _ = np.linalg.qr(basis)
    norm = float(measured @ measured)
    if norm == 0:
        return 0.0
    return float(np.sum((q.T @ measured) ** 2) / norm)


def pair_modes(measured: MeasuredModes, modal, groups: ModelGroups | None = None,
               energy_tolerance: float = ENERGY_TOLERANCE, min_mac: float = MIN_MAC):
    """One-to-one pairing of measured modes with model groups.

    Returns
    -------
    pairs : dict
        measured index (0-based) -> group index into ``groups``; unpaired measured modes
        are absent.
    groups : ModelGroups
    cost : ndarray, shape (measured, group)
    """
    from scipy.optimize import linear_sum_assignment

    groups = groups if groups is not None else model_groups(modal)
    n_meas, n_group = len(measured), len(groups.modes)
    cost = np.full((n_meas, n_group), BIG)
    sensor = None
    if measured.shapes is not None:
        labels = list(modal.dataset["dof"].values)
        missing = [d for d in measured.shape_dofs if d not in labels]
        if missing:
            raise ConfigError(f"{measured.source}: shape:{missing[0]}", "no such model DOF")
        sensor = [labels.index(d) for d in measured.shape_dofs]
    for i in range(n_meas):
        for g in range(n_group):
            if measured.family[i] is not None and measured.family[i] != groups.family[g]:
                continue
            if measured.symmetry[i] is not None and measured.symmetry[i] != groups.symmetry[g]:
                continue
            log_ratio = abs(math.log(groups.frequency_hz[g] / measured.frequency_hz[i]))
            if log_ratio > MAX_LOG_RATIO:
                continue
            distance = _energy_distance(measured, i, groups, g)
            if distance > energy_tolerance:
                continue
            c = log_ratio / 0.05 + distance / 0.1
            if sensor is not None:
                mac = _subspace_mac(measured.shapes[i], modal.shapes[sensor][:, groups.members[g]])
                if mac < min_mac:
                    continue
                c += (1.0 - mac) / 0.2
            cost[i, g] = c
    rows, cols = linear_sum_assignment(cost)
    pairs = {int(i): int(g) for i, g in zip(rows, cols, strict=True) if cost[i, g] < BIG}
    return pairs, groups, cost


def comparison(measured: MeasuredModes, modal) -> list[dict]:
    """Each measured mode beside its paired model mode (``None`` fields when unpaired)."""
    pairs, groups, _ = pair_modes(measured, modal)
    rows = []
    for i in range(len(measured)):
        row = {"measured_index": i, "measured_hz": float(measured.frequency_hz[i]),
               "family": measured.family[i], "mode": None, "model_hz": None,
               "model_symmetry": None, "residual_percent": None, "energy": None}
        if i in pairs:
            g = pairs[i]
            row.update(mode=int(groups.modes[g]) + 1, model_hz=float(groups.frequency_hz[g]),
                       model_symmetry=str(groups.symmetry[g]),
                       residual_percent=100 * float(groups.frequency_hz[g]
                                                    / measured.frequency_hz[i] - 1),
                       energy={c: float(v[g]) for c, v in groups.energy.items()})
        rows.append(row)
    return rows
