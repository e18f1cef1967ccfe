"""Arrangement checks: which member is held, which is loaded (star, planetary, differential).

The fixed member (``operating.fixed_member``) must be held torsionally by its support: a star
gearbox with a torsionally free carrier, or a planetary one with a free ring, is not the
arrangement the kinematics describe, so it is refused (no silent fallback). A torsionally free
input and output leave the gear train a rigid-body mode (it turns as a whole); that is
consistent (the rigid mode carries no mesh deflection and is kept out of modal sums) and is
said once, as a note.
"""

from __future__ import annotations

from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError

MEMBERS = ("sun", "ring", "carrier")
ARRANGEMENTS = {"carrier": "star", "ring": "planetary", "sun": "solar"}


def output_member(gear_set: GearSet) -> str:
    """The member that is neither fixed nor driven."""
    op = gear_set.operating
    return next(m for m in MEMBERS if m not in (op.fixed_member, op.input_member))


def arrangement(gear_set: GearSet) -> str:
    """``"star"`` (carrier held), ``"planetary"`` (ring held) or ``"solar"`` (sun held)."""
    return ARRANGEMENTS[gear_set.operating.fixed_member]


def torsional_hold(gear_set: GearSet, member: str) -> tuple[bool, str]:
    """Whether ``member``'s support holds it torsionally, and the field that says so.

    An elastic ring is held by its rim supports (``ring.elastic.supports``): their tangential
    stiffness (derived from ``ring.support.torsional`` when left out) and local torsional
    springs; ``ring.support`` itself is then used only for those defaults.
    """
    if member == "ring" and gear_set.ring.model == "elastic":
        s = gear_set.ring.elastic.supports
        tangential = s.tangential if s.tangential is not None else gear_set.ring.support.torsional
        field = ("ring.elastic.supports.tangential" if s.tangential is not None
                 else "ring.support.torsional")
        return tangential > 0 or s.torsional > 0, field
    return getattr(gear_set, member).support.torsional > 0, f"{member}.support.torsional"


def check_arrangement(gear_set: GearSet) -> None:
    """Refuse a fixed member that is not held torsionally.

    Raises
    ------
    ConfigError
        ``<fixed>.support.torsional: ...`` (an elastic ring: the field of its rim supports
        that leaves it free) naming the arrangement and how to hold it.
    """
    fixed = gear_set.operating.fixed_member
    held, field = torsional_hold(gear_set, fixed)
    if not held:
        example = ('"100 N/um"'
                   if field == "ring.elastic.supports.tangential" else '"1e9 N*m/rad"')
        raise ConfigError(
            field,
            f"operating.fixed_member is {fixed!r} ({arrangement(gear_set)} arrangement) but the "
            f"{fixed} is torsionally free: hold it with a stiff torsional support "
            f"(e.g. {field} = {example}) or change operating.fixed_member",
        )


def arrangement_notes(gear_set: GearSet) -> list[str]:
    """One-line notes about a consistent arrangement (empty when there is nothing to say)."""
    op = gear_set.operating
    out = output_member(gear_set)
    free_in = not torsional_hold(gear_set, op.input_member)[0]
    free_out = not torsional_hold(gear_set, out)[0]
    notes = []
    if free_in and free_out:
        notes.append(
            f"{gear_set.name}: the output member ({out}) has no torsional load "
            f"({out}.support.torsional = 0), so the gear train has a rigid-body mode; it is kept "
            "out of modal sums (give the output a torsional load to remove it)"
        )
    if sun_and_ring_float(gear_set):
        notes.append(
            f"{gear_set.name}: the sun and the ring both float radially (sun.support.radial = "
            "ring.support.radial = 0): translating together while the planets turn on their "
            "pins strains no mesh, two more rigid-body modes (a mechanism that cannot carry "
            "torque statically); give one of them a radial support"
        )
    return notes


def sun_and_ring_float(gear_set: GearSet) -> bool:
    """Whether neither the sun nor the ring has a radial support (an elastic ring: its rim
    supports' radial stiffness, which defaults to ``ring.support.radial``)."""
    ring_radial = gear_set.ring.support.radial
    if gear_set.ring.model == "elastic" and gear_set.ring.elastic.supports.radial is not None:
        ring_radial = gear_set.ring.elastic.supports.radial
    return gear_set.sun.support.radial == 0 and ring_radial == 0
