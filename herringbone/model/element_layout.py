"""Where each row of the stacked element operator lands in the labelled ``element_force`` array.

The planet-bearing and support springs (:func:`herringbone.model.element_forces.element_springs`)
are stacked row by row into one ``(row, dof)`` operator. A person reads them per *element*
(``support sun``, ``bearing p1 L``, ``support ring s3`` for the supports of an elastic ring)
and per *component* in that element's frame:

=========  =================================  ====================================
component  supports of sun, ring, carrier     planet bearings, elastic-ring supports
=========  =================================  ====================================
``F_1``    ``F_x`` (N), fixed x               ``F_r`` (N), radial (outward)
``F_2``    ``F_y`` (N), fixed y               ``F_t`` (N), tangential
``F_z``    ``F_z`` (N), axial                 ``F_z`` (N), axial
``M_1``    ``M_x`` (N m), about x             ``M_r`` (N m), about the radial axis
``M_2``    ``M_y`` (N m), about y             ``M_t`` (N m), about the tangential axis
``M_z``    ``M_z`` (N m), torsional           ``M_z`` (N m), torsional
=========  =================================  ====================================

A component without a spring (a planet bearing has no torsional stiffness) is absent: its
row of the layout is never written and the result holds NaN there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["COMPONENTS", "COMPONENT_UNITS", "ElementLayout", "element_layout", "element_rows"]

COMPONENTS = ("F_1", "F_2", "F_z", "M_1", "M_2", "M_z")
COMPONENT_UNITS = ("N", "N", "N", "N m", "N m", "N m")
_FIXED = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")
_LOCAL = ("F_r", "F_t", "F_z", "M_r", "M_t", "M_z")
# Component slots of each spring group, in the spring's row order.
_GROUP_SLOTS = {"translational": (0, 1), "axial": (2,), "tilting": (3, 4), "torsional": (5,)}


@dataclass(frozen=True)
class ElementLayout:
    """Element names, the (element, component) slots, and which slot each operator row feeds.

    Parallel springs on one slot (the supports of an elastic ring averaged over a turning
    carrier's rim turns put several rows on each rim node and direction) add: their forces are
    summed (:meth:`combine`) before any maximum is taken.

    Attributes
    ----------
    names : tuple of str, shape (element,)
    frames : tuple of str, shape (element,)
        ``"fixed x, y"`` or ``"radial, tangential"``.
    element : ndarray of int, shape (slot,)
    component : ndarray of int, shape (slot,)
    row_slot : ndarray of int, shape (row,)
        The slot of every stacked operator row.
    """

    names: tuple
    frames: tuple
    element: np.ndarray
    component: np.ndarray
    row_slot: np.ndarray

    def combine(self, rows: np.ndarray) -> np.ndarray:
        """Stacked operator rows (row, dof) summed per slot, (slot, dof)."""
        out = np.zeros((self.element.size,) + rows.shape[1:], dtype=rows.dtype)
        np.add.at(out, self.row_slot, rows)
        return out

    def component_names(self) -> np.ndarray:
        """Component names in each element's frame, shape (element, component)."""
        return np.array([list(_FIXED if f.startswith("fixed") else _LOCAL) for f in self.frames])

    def scatter(self, rows: np.ndarray, fill: float = np.nan) -> np.ndarray:
        """``(..., slot)`` values to ``(..., element, component)``, ``fill`` where absent."""
        rows = np.asarray(rows)
        out = np.full(rows.shape[:-1] + (len(self.names), len(COMPONENTS)), fill,
                      dtype=np.result_type(rows.dtype, np.float64))
        out[..., self.element, self.component] = rows
        return out


def _element_name(spring) -> tuple[str, str]:
    if spring.category == "planet_bearing":  # planet2.L.bearing.tilting -> bearing p2 L
        parts = spring.label.split(".")
        side = f" {parts[1]}" if len(parts) == 4 else ""
        return f"bearing p{spring.member.removeprefix('planet')}{side}", "radial, tangential"
    return f"support {spring.member}", "fixed x, y"


def _ring_rows(ring, spring) -> list[tuple[str, int]]:
    """(support-node element name, slot) of each row of an elastic-ring support spring."""
    rows = next(b for label, _, b, _ in ring.supports if label == spring.label)
    nodes = sorted({int(np.flatnonzero(b)[0]) // 6 for *_, bb, _ in ring.supports for b in bb})
    out = []
    for row in rows:
        node = int(np.flatnonzero(row)[0]) // 6
        local = row[6 * node : 6 * node + 6]
        angle = ring.nodes[node].angle
        radial = np.array([np.cos(angle), np.sin(angle)])
        slots = _GROUP_SLOTS[spring.group]
        vector = local[:2] if spring.group == "translational" else local[3:5]
        slot = slots[0] if len(slots) == 1 or abs(vector @ radial) > 0.5 else slots[1]
        out.append((f"support ring s{nodes.index(node) + 1}", slot))
    return out


def element_layout(model, springs) -> ElementLayout:
    """The layout of ``model``'s ``springs`` as stacked by ``element_operator``."""
    names: list[str] = []
    frames: list[str] = []
    slot_of: dict[tuple[int, int], int] = {}  # (element, component) -> slot
    row_slot = []

    def place(name, frame, component):
        if name not in names:
            names.append(name)
            frames.append(frame)
        key = (names.index(name), component)
        row_slot.append(slot_of.setdefault(key, len(slot_of)))

    for spring in springs:
        ring = getattr(model, "ring", None)
        if spring.member == "ring" and ring is not None and spring.category == "support":
            for name, slot in _ring_rows(ring, spring):
                place(name, "radial, tangential", slot)
            continue
        name, frame = _element_name(spring)
        slots = _GROUP_SLOTS[spring.group]
        if len(slots) != len(spring.k):
            raise ValueError(f"{spring.label}: {len(spring.k)} rows for group {spring.group!r}")
        for slot in slots:
            place(name, frame, slot)
    keys = sorted(slot_of, key=slot_of.get)
    return ElementLayout(tuple(names), tuple(frames), np.array([e for e, _ in keys], dtype=int),
                         np.array([c for _, c in keys], dtype=int),
                         np.array(row_slot, dtype=int))


def element_rows(model, springs) -> tuple[ElementLayout, np.ndarray]:
    """The layout of ``springs`` and their force operator per slot, (slot, dof): the rows
    ``diag(k) B`` of :meth:`Model.element_operator`, parallel springs summed."""
    layout = element_layout(model, springs)
    return layout, layout.combine(model.element_operator(springs))
