"""Warm start for process-pool workers; imported only by the pool's fork server.

Importing it loads the analysis code, builds the unit registry and makes xarray load its
optional array backends (dask.array, ~1 s on first Dataset) once in the server, so every
worker forked from it starts warm instead of repeating ~2 s of imports per worker. It also
makes the fork server end with the driver that started it (``lifeline.die_with_parent``).
"""

import xarray

import herringbone.analysis.response  # noqa: F401
import herringbone.api  # noqa: F401
import herringbone.study.compute  # noqa: F401
import herringbone.study.worker  # noqa: F401
from herringbone.study.lifeline import die_with_parent
from herringbone.units import registry

die_with_parent()
registry()
xarray.Dataset({"warm": ("x", [0.0])})
