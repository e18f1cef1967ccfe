"""``--element-forces``: the planet-bearing and support loads of a response result.

Shared by ``herringbone response`` and ``herringbone ntv``: a table (static load, largest
dynamic amplitude over the sweep and where, peak load and where), CSV (one row per mesh
frequency, element and component) or JSON (``metadata``, ``mesh_frequency_hz``, ``rows`` with
the keys of :func:`herringbone.results.element_force.element_force_rows`); netCDF writes the
whole result (``element_force``, ``element_force_static``, ``element_force_peak``).
"""

from __future__ import annotations

from pathlib import Path

from herringbone.cli.common import Format, emit
from herringbone.results.base import strict_json

HELP = ("Print the planet-bearing and support loads (static, dynamic, peak per element and "
        "component) instead of the mesh forces")


def write_element_forces(result, fmt: Format, out: Path | None) -> None:
    """Write ``result``'s element loads in ``fmt`` to ``out`` (or standard output)."""
    if fmt is Format.table:
        emit(result.element_forces_table(), out)
    elif fmt is Format.json:
        emit(strict_json(result.element_forces_json_dict(), indent=1), out)
    elif fmt is Format.csv:
        emit(result.element_forces_csv(), out)
    else:
        result.save(out)
