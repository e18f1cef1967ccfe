"""Documented maxima and plausible ranges of every input, checked before anything is allocated.

The values here are the ones ``docs/limits.md`` lists; every check raises
:class:`~herringbone.errors.ConfigError` with one line naming the field, the value with its
unit and the allowed range.
"""

from __future__ import annotations

import math
import os

from herringbone.errors import ConfigError

__all__ = [
    "MAX_CAMPBELL_SPEEDS",
    "MAX_HARMONIC",
    "MAX_MESH_FREQUENCY_HZ",
    "MAX_NTV_POINTS",
    "MAX_SPEED_RPM",
    "MAX_STUDY_CASES",
    "MAX_SWEEP_POINTS",
    "MAX_WORKERS",
    "PLAUSIBLE",
    "check_count",
    "check_memory",
    "check_plausible",
]

#: Points of a linear forced-response sweep (``--mesh-freq``, study ``mesh_frequency_hz``).
MAX_SWEEP_POINTS = 100_000
#: Points of a nonlinear time-varying sweep (``ntv --mesh-freq``).
MAX_NTV_POINTS = 10_000
#: Speeds of a Campbell diagram (``--speed-rpm``).
MAX_CAMPBELL_SPEEDS = 10_000
#: Highest mesh frequency, Hz.
MAX_MESH_FREQUENCY_HZ = 1.0e6
#: Highest input speed, rpm.
MAX_SPEED_RPM = 1.0e6
#: Highest harmonic order of a transmission-error or stiffness term (and --max-harmonic).
MAX_HARMONIC = 200
#: Cases of one study (grid product or Monte Carlo samples).
MAX_STUDY_CASES = 100_000
#: Processes of a local study pool (``--workers``).
MAX_WORKERS = 256

#: Plausible magnitude range (SI) of each kind of physical input; zero is allowed where the
#: field allows it (a free support), otherwise ``lo <= |value| <= hi``.
PLAUSIBLE: dict[str, tuple[float, float, str, float]] = {
    # kind: (lo, hi, display unit, SI per display unit)
    "length": (1e-10, 10.0, "mm", 1e-3),
    # manufacturing errors: any size down to zero, at most 10 mm (the error checks then bound
    # them by the normal module)
    "deviation": (0.0, 1e-2, "um", 1e-6),
    "mass": (1e-4, 1e5, "kg", 1.0),
    "inertia": (1e-10, 1e5, "kg*m**2", 1.0),
    "stiffness": (1e2, 1e13, "N/um", 1e6),
    "rotational_stiffness": (1.0, 1e13, "N*m/rad", 1.0),
    "angle": (0.0, 2 * math.pi * (1 + 1e-12), "deg", math.pi / 180),
    "time": (0.0, 1.0, "s", 1.0),
    "frequency": (0.0, 1e7, "1/s", 1.0),
    "angular_speed": (0.0, MAX_SPEED_RPM * math.pi / 30, "rpm", math.pi / 30),
    "torque": (0.0, 1e8, "N*m", 1.0),
    "force": (0.0, 1e9, "N", 1.0),
    "pressure": (1e6, 1e13, "GPa", 1e9),
    "density": (10.0, 1e5, "kg/m**3", 1.0),
}


def _show(value: float, kind: str) -> str:
    _, _, unit, scale = PLAUSIBLE[kind]
    return f"{value / scale:.4g} {unit}"


def check_plausible(value: float, kind: str, field: str, si_unit: str | None = None) -> float:
    """``value`` (SI) if within the plausible range of ``kind``, else one-line error.

    Parameters
    ----------
    value : float
        SI value.
    kind : str
        Key of :data:`PLAUSIBLE`; kinds not listed pass unchecked.
    field : str
        Field or flag name for the message.
    si_unit : str, optional
        Given when the value was a plain number: its SI unit, and the message then says
        how the number was read ("20 means 20 m").
    """
    if kind not in PLAUSIBLE or value == 0:
        return value
    lo, hi, _, _ = PLAUSIBLE[kind]
    if lo <= abs(value) <= hi:
        return value
    if kind == "angle" and si_unit is not None:
        raise ConfigError(
            field, f"{value:g} is read as {value:g} rad ({math.degrees(value):.4g} deg), more than "
            f"one turn: plain numbers are radians; write '{value:g} deg' for degrees",
        )
    span = f"{_show(lo, kind)} to {_show(hi, kind)}" if lo > 0 else f"|x| <= {_show(hi, kind)}"
    hint = ""
    if si_unit is not None:
        hint = f"; plain numbers are SI ({value:g} means {value:g} {si_unit})"
    raise ConfigError(field, f"{_show(value, kind)} is outside the plausible range {span}{hint}")


def check_count(count: int, maximum: int, field: str, what: str = "points") -> int:
    """``count`` if ``1 <= count <= maximum``, else one-line error."""
    if count < 1 or count > maximum:
        raise ConfigError(field, f"{count} {what} requested; allowed are 1 to {maximum}")
    return count


def memory_budget() -> float:
    """Bytes one run may still allocate: half the available memory (the machine is shared),
    and at most what an address-space limit (``ulimit -v``) leaves beyond the process's size."""
    return min(available_memory() / 2, _address_space_left())


def available_memory() -> int:
    """Bytes of memory available to this process now (MemAvailable on Linux), else 4 GiB."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 4 * 2**30


def _address_space_left() -> int | float:
    """``RLIMIT_AS`` less the process's virtual size (VmSize), or inf without a limit."""
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        if soft == resource.RLIM_INFINITY or soft < 0:
            return math.inf
        with open("/proc/self/status") as fh:
            size = next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmSize:"))
        return max(soft - size, 0)
    except (ImportError, OSError, ValueError, IndexError, StopIteration):
        return math.inf


def check_memory(nbytes: float, field: str, what: str = "the run",
                 advice: str = "use fewer points") -> None:
    """Refuse ``what`` if its estimated memory ``nbytes`` exceeds :func:`memory_budget` (half
    the available memory, at most what ``ulimit -v`` leaves), in one line ending in
    ``advice``."""
    budget = memory_budget()
    if nbytes > budget:
        raise ConfigError(
            field,
            f"{what} needs about {nbytes / 2**30:.1f} GiB, more than the memory left to it "
            f"({budget / 2**30:.1f} GiB: half the available memory, at most what ulimit -v "
            f"leaves); {advice}",
        )
