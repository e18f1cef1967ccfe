"""Campbell diagram: gyroscopic natural frequencies against input speed (Sondkar Ch. 3).

At each input speed ``W`` (rpm of the input member, signed by ``operating.direction``) the
undamped gyroscopic problem ``M q'' + W G1 q' + K q = 0`` is solved (Sec. 3.3: the free
vibration analysis is undamped; ``damped=True`` adds the LTI damping) in the block-diagonal
modal basis of :class:`~herringbone.analysis.complex_modes.ModalBasis`, block by block
(blocks never mix, so branches of different blocks cross freely). By default the branches
are continued in speed (:mod:`herringbone.analysis.campbell_continuation`: perturbation from
the previous speed refined by Rayleigh-quotient iterations, exact solves where branches come
close); ``method="full"`` solves every speed and tracks the modes afterwards with
:func:`~herringbone.analysis.tracking.track` (:mod:`herringbone.analysis.campbell_sweep`).

A degenerate pair at rest (translational-tilting pairs of a symmetric set) is split by first
order perturbation: inside each cluster of equal eigenvalues the basis is rotated to diagonalise
``L^T (dA/dW) R``, the directions along which the pair separates. The branch whose frequency
rises with speed at the first speed of the sweep is labelled ``forward`` (its tilting whirl,
weighted by each body's spin angular momentum, turns with the spin: gyroscopic stiffening),
the falling one ``backward``. Far up the spectrum a branch may later veer with a neighbour.
Branches that do not move (relative change below ``MOVE_RTOL``) and branches of modes that are
single at rest (their shift is second order in speed) are ``none``; a mistuned pair (within
0.1 % at rest, same block) is labelled by its total change
(:func:`~herringbone.analysis.tracking.direction_labels`).

Crossings with the mesh-order lines ``f = l f_m(W)`` (``f_m = Z_s |W_s - W_c| / 2 pi``) are
found by linear interpolation between sweep points; with a turning carrier also those with the
carrier and planet-pass order lines ``l f_c`` and ``l N f_c`` (``crossing_line``), and the
speed ranges of divergence or flutter instability are reported
(:mod:`herringbone.analysis.stability`). The frequencies of a turning carrier are those of
the frame turning with it (:mod:`herringbone.model.rotating_frame`).

The metric of Figs. 3.3 and 3.4 is the
maximum over branches and speeds of ``100 |f(W) - f(W_0)| / f(W_0)``, ``W_0`` the first speed
of the sweep (0 rpm in the dissertation).
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from threadpoolctl import threadpool_limits

from herringbone.analysis.campbell_continuation import continuation_blocks
from herringbone.analysis.campbell_sweep import block_sweep
from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.crossings import find_crossings
from herringbone.analysis.modal import modes_of
from herringbone.analysis.operating_point import operating_marker
from herringbone.analysis.stability import instability_ranges, order_crossings, order_lines
from herringbone.analysis.tracking import direction_labels
from herringbone.errors import ConfigError
from herringbone.results.campbell import CampbellResult, campbell_dataset
from herringbone.results.metadata import run_metadata

MOVE_RTOL = 1e-6  # relative frequency change over the sweep below which a branch is "none"
DEFAULT_SPEED_RPM = np.linspace(0.0, 20_000.0, 21)  # the dissertation's range (Sec. 3.4)
RPM = 2 * np.pi / 60  # rad/s per rpm
METHODS = ("continuation", "full")
FLOATING = {  # Sec. 3.4 / Fig. 3.4: the floating configurations of the inertia studies
    "sun": {"radial": 1e6, "tilting": 5e4},
    "ring": {"radial": 1e7, "tilting": 1e5},
}


def check_speeds(speed_rpm, field: str = "speed_rpm") -> np.ndarray:
    """Campbell speeds as a 1-D float array, or a :class:`ConfigError` naming ``field``."""
    from herringbone.limits import MAX_CAMPBELL_SPEEDS, MAX_SPEED_RPM

    s = np.atleast_1d(np.asarray(speed_rpm, dtype=float))
    if s.ndim != 1 or s.size == 0 or not np.isfinite(s).all():
        raise ConfigError(field, "need a 1-D array of finite speeds, rpm")
    if s.size > MAX_CAMPBELL_SPEEDS:
        raise ConfigError(field, f"at most {MAX_CAMPBELL_SPEEDS} speeds, got {s.size}")
    if np.abs(s).max() > MAX_SPEED_RPM:
        raise ConfigError(
            field, f"speeds must be within +-{MAX_SPEED_RPM:g} rpm, got {np.abs(s).max():g}"
        )
    if s.size > 1 and (np.diff(s) <= 0).any():
        raise ConfigError(field, "speeds must increase strictly (modes are tracked)")
    return s


def _largest_share(names, weight: np.ndarray) -> list:
    """Per branch, the name (of ``names``, one per mode) with the largest summed ``weight``
    (mode, branch); ties go to the name met first."""
    names = np.asarray(names)
    _, first, group = np.unique(names, return_index=True, return_inverse=True)
    order = np.argsort(first)  # groups by first appearance
    sums = np.zeros((first.size, weight.shape[1]))
    np.add.at(sums, np.argsort(order)[group.ravel()], weight)  # in mode order, as a loop
    return names[first[order]][np.argmax(sums, axis=0)].tolist()


def _branch_labels(basis: ModalBasis, index: int, z0: np.ndarray):
    """Family, symmetry, dominant rest mode and tilting energy share of each branch."""
    model = basis.model
    b = basis.blocks[index]
    m = b.size
    om = basis.omega[b]
    weight = np.abs(om[:, None] * z0[:m]) ** 2 + np.abs(z0[m:]) ** 2  # (mode, branch)
    # One rest mode per branch: the two branches of a degenerate pair both lean on whichever
    # member the eigensolver returned first, so an argmax would name that mode twice.
    from scipy.optimize import linear_sum_assignment

    share = weight / np.maximum(weight.sum(axis=0), np.finfo(float).tiny)
    rows, cols = linear_sum_assignment(share, maximize=True)
    dominant = np.argmax(weight, axis=0)
    dominant[cols] = rows
    f_rest = om[dominant]  # within a group of equal rest frequencies: rising in branch order
    for k in range(1, dominant.size):
        for j in range(k, 0, -1):
            same = abs(f_rest[j] - f_rest[j - 1]) <= 1e-6 * abs(f_rest[j])
            if not (same and dominant[j] < dominant[j - 1]):
                break
            dominant[[j - 1, j]] = dominant[[j, j - 1]]
    families = _largest_share(basis.family[b], weight)
    symmetries = _largest_share(basis.symmetry[b], weight)
    q = basis.phi[:, b] @ z0[:m]  # (dof, branch)
    tilt = model.dofs.select(dofs=("theta_x", "theta_y"))
    mq = model.M @ q
    total = np.sum(q.conj() * mq, axis=0).real
    part = np.sum(q[tilt].conj() * (model.M[np.ix_(tilt, tilt)] @ q[tilt]), axis=0).real
    return families, symmetries, basis.mode_index[b][dominant], part / total


def campbell(
    model,
    speed_rpm,
    *,
    max_frequency_hz: float | None = None,
    orders=(1, 2, 3),
    modal=None,
    damped: bool = False,
    progress=None,
    method: str = "continuation",
) -> CampbellResult:
    """Natural frequencies against input speed, tracked, with mesh-order crossings.

    Parameters
    ----------
    model : Model
    speed_rpm : array_like, shape (speed,)
        Input-member speeds, rpm, strictly increasing.
    max_frequency_hz : float, optional
        Keep the branches that come below this frequency somewhere in the sweep.
    orders : sequence of int
        Mesh orders ``l`` of the lines ``l f_m``.
    modal : ModalResult, optional
        Real modes of ``model``.
    damped : bool
        Include the LTI damping (default: undamped, as Sondkar Sec. 3.3).
    progress : callable, optional
        ``progress(done, total)`` after each (symmetry block, speed) eigenproblem.
    method : {"continuation", "full"}
        ``"continuation"``: the undamped branches are continued in speed
        (:mod:`herringbone.analysis.campbell_continuation`; damped, or a divergence with a
        turning carrier, solves per speed); ``"full"``: one block eigensolve per speed and
        MAC tracking afterwards (the reference).

    Returns
    -------
    CampbellResult
        Dataset with dims (speed, branch), branches sorted by frequency at the first speed.

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> result = campbell(model, [0, 10000, 20000], max_frequency_hz=5000)
    >>> result.dataset["frequency_hz"].dims
    ('speed', 'branch')
    """
    speeds = check_speeds(speed_rpm)
    orders = tuple(int(o) for o in orders)
    if any(o < 1 for o in orders):
        raise ConfigError("orders", f"mesh orders must be positive integers, got {orders}")
    if method not in METHODS:
        raise ConfigError("method", f"unknown method {method!r}; choose one of "
                          f"{', '.join(METHODS)}")
    if max_frequency_hz is not None and not max_frequency_hz > 0:
        raise ConfigError("max_frequency_hz", f"must be positive, got {max_frequency_hz!r}")
    modal = modes_of(model, modal)
    damping = None
    if damped:
        damping = model.damping_matrix(modal)
    basis = ModalBasis(model, modal, damping)
    sign = 1.0 if model.gear_set.operating.direction == "ccw" else -1.0
    w = sign * speeds * RPM
    parts = {k: [] for k in ("frequency", "damping", "slope", "min_mac")}
    labels = {k: [] for k in ("family", "symmetry", "mode", "tilt", "block")}
    total, done = len(basis.blocks) * w.size, [0]

    def step():
        done[0] += 1
        progress(done[0], total)

    on_step = step if progress is not None else None
    # Many small eigenproblems: one BLAS thread is several times faster on few cores.
    with threadpool_limits(limits=1, user_api="blas"):
        sweeps = [None] * len(basis.blocks)
        if method == "continuation":
            sweeps = continuation_blocks(basis, w, on_step)
        sweeps = [s if s is not None else block_sweep(basis, i, w, on_step)
                  for i, s in enumerate(sweeps)]
    for i, sweep in enumerate(sweeps):
        labels["block"].append(np.full(basis.blocks[i].size, i))
        for k in parts:
            parts[k].append(sweep[k])
        fam, sym, mode, tilt = _branch_labels(basis, i, sweep["z0"])
        labels["family"] += fam
        labels["symmetry"] += sym
        labels["mode"].append(mode)
        labels["tilt"].append(tilt)
    freq = np.hstack(parts["frequency"])
    marker = operating_marker(model, speeds, parts["frequency"], lambda i, n: block_sweep(
        basis, i, np.array([sign * n * RPM]))["frequency"][0])
    arrays = {
        "frequency": freq,
        "damping": np.hstack(parts["damping"]),
        "slope": np.hstack(parts["slope"]) * sign * RPM / (2 * np.pi),  # Hz per rpm
    }
    per_branch = {
        "family": np.array(labels["family"], dtype=str),
        "symmetry": np.array(labels["symmetry"], dtype=str),
        "mode": np.concatenate(labels["mode"]),
        "tilt": np.concatenate(labels["tilt"]),
        "min_mac": np.concatenate(parts["min_mac"]),
        "block": np.concatenate(labels["block"]),
    }
    # Overdamped modes (damped=True, real eigenvalues) have no natural frequency: left out.
    # Undamped, a branch reaching zero frequency is a divergence instability: kept.
    oscillatory = np.ones(freq.shape[1], bool)
    if damped:
        oscillatory = (freq > 1e-9 * freq.max()).all(axis=0)
    keep = np.argsort(freq[0], kind="stable")
    keep = keep[oscillatory[keep]]
    if max_frequency_hz is not None:
        keep = keep[freq[:, keep].min(axis=0) <= max_frequency_hz]
    arrays = {k: v[:, keep] for k, v in arrays.items()}
    per_branch = {k: v[keep] for k, v in per_branch.items()}
    f = arrays["frequency"]
    multiplicity = basis.modal.dataset["multiplicity"].values[per_branch["mode"] - 1]
    direction = direction_labels(
        f, arrays["slope"], speeds, per_branch["block"], multiplicity, move_rtol=MOVE_RTOL
    )
    mesh_per_rpm = model.kinematics.mesh / 60.0  # Hz of mesh frequency per input rpm
    crossings = [dict(c, line="mesh") for c in find_crossings(speeds, f, mesh_per_rpm, orders)]
    crossings += order_crossings(model, speeds, f, orders)  # turning carrier
    crossings.sort(key=lambda c: (c["speed_rpm"], c["line"], c["order"], c["branch"]))
    unstable = instability_ranges(speeds, f, arrays["damping"])
    lines = order_lines(model)
    attrs = {
        "analysis": "gyroscopic Campbell diagram",
        "gear_set": model.gear_set.name,
        "input_member": model.gear_set.operating.input_member,
        "fixed_member": model.gear_set.operating.fixed_member,
        "direction": model.gear_set.operating.direction,
        "damped": int(damped),
        "mesh_hz_per_rpm": float(mesh_per_rpm),
        "carrier_hz_per_rpm": float(lines.get("carrier", 0.0)),
        "planet_pass_hz_per_rpm": float(lines.get("planet_pass", 0.0)),
        "planets": int(model.gear_set.planets.count),
        "max_frequency_hz": float(max_frequency_hz) if max_frequency_hz else 0.0,
        "blocks": len(basis.blocks),
        "overdamped_modes": int((~oscillatory).sum()),
        **run_metadata(
            model, analysis="gyroscopic Campbell diagram",
            method="complex modes in the real modal basis, " + (
                "continuation in speed" if method == "continuation" else "MAC tracking"),
            speed=f"{speeds[0]:g}-{speeds[-1]:g} rpm of the input member ({speeds.size} speeds)",
            damping=None if damped else "undamped",
        ),
    }
    ds = campbell_dataset(speeds, orders, arrays, per_branch, direction, crossings,
                          mesh_per_rpm, attrs)
    # Turning carrier: which line each crossing is on, and the unstable speed ranges.
    ds["crossing_line"] = ("crossing", np.array([c["line"] for c in crossings], dtype=str))
    ds["instability_start_rpm"] = ("instability", [u["start_rpm"] for u in unstable])
    ds["instability_stop_rpm"] = ("instability", [u["stop_rpm"] for u in unstable])
    ds["instability_kind"] = ("instability", np.array([u["kind"] for u in unstable], str))
    excited = _excitable_crossings(model, crossings, per_branch["family"], per_branch["symmetry"])
    if marker is not None:  # operating.input_speed: the marker of the figure and the JSON
        ds.attrs["operating_speed_rpm"] = marker[0]
        ds["operating_frequency_hz"] = ("branch", marker[1][keep])
    ds["crossing_excitable"] = ("crossing", excited)
    ds["crossing_excitable"].attrs["long_name"] = (
        "the selection rules let this mesh order drive this branch's family and symmetry"
    )
    return CampbellResult(ds)


def _excitable_crossings(model, crossings, family, symmetry) -> np.ndarray:
    """Boolean (crossing,): may mesh order l drive the crossed branch (selection rules)?

    The planet and left-right phase pattern of mesh order l is the same for every
    mesh-periodic source (transmission error or stiffness fluctuation), so the rule is taken
    with the gear set's stagger whatever the amplitude of that harmonic.
    """
    from herringbone.analysis.selection_rules import excitable, selection_rules

    mesh = [c for c in crossings if c.get("line", "mesh") == "mesh"]
    orders = sorted({c["order"] for c in mesh})
    rules = selection_rules(model.gear_set, harmonics=orders, geometry=model.geometry) if (
        orders) else None
    allowed = {o: rules.allowed(o, include_zero_amplitude=True) for o in orders}
    # Only the mesh-order lines have selection rules; carrier and planet-pass crossings of a
    # turning carrier are kept (not filtered).
    return np.array(
        [excitable(allowed[c["order"]], family[c["branch"]], symmetry[c["branch"]])
         if c.get("line", "mesh") == "mesh" else True for c in crossings],
        dtype=bool,
    )


def max_percentage_change(
    model,
    speed_rpm=DEFAULT_SPEED_RPM,
    *,
    max_frequency_hz: float | None = None,
    modal=None,
) -> float:
    """Maximum percentage change of any natural frequency over the speed range (Fig. 3.3).

    ``max_b max_W 100 |f_b(W) - f_b(W_0)| / f_b(W_0)`` over the branches below
    ``max_frequency_hz`` (all when None), ``W_0`` the first speed.
    """
    result = campbell(
        model, speed_rpm, max_frequency_hz=max_frequency_hz, orders=(1,), modal=modal
    )
    return result.max_percentage_change()


def sensitivity(
    gear_set,
    parameter: str,
    values,
    *,
    base: dict | None = None,
    speed_rpm=DEFAULT_SPEED_RPM,
    max_frequency_hz: float | None = None,
) -> xr.Dataset:
    """Maximum percentage change against one gear-set parameter (Figs. 3.3, 3.4).

    Parameters
    ----------
    gear_set : GearSet
    parameter : str
        Dotted field, e.g. ``"sun.support.tilting"`` (N m/rad) or ``"ring.polar_inertia"``
        (kg m^2), SI values.
    values : array_like, shape (value,)
    base : dict, optional
        Overrides applied first (TOML-shaped, SI), e.g. a floating configuration.
    speed_rpm, max_frequency_hz
        As :func:`max_percentage_change`.

    Returns
    -------
    xarray.Dataset
        ``max_change_percent`` over dim ``value``.
    """
    from herringbone.config.io import deep_merge, parse_gear_set
    from herringbone.config.overrides import apply_overrides
    from herringbone.model.assembly import build_model

    values = np.atleast_1d(np.asarray(values, dtype=float))
    data = deep_merge(gear_set.model_dump(), base or {})
    out = []
    for v in values:
        model = build_model(parse_gear_set(apply_overrides(data, {parameter: float(v)})))
        out.append(
            max_percentage_change(model, speed_rpm, max_frequency_hz=max_frequency_hz)
        )
    ds = xr.Dataset(
        {"max_change_percent": ("value", np.array(out))},
        coords={"value": values},
        attrs={
            "parameter": parameter,
            "base": str(base or {}),
            "speed_rpm_max": float(np.max(speed_rpm)),
        },
    )
    return ds


def tilting_support_sensitivity(gear_set, member: str, stiffness, **kwargs) -> xr.Dataset:
    """Fig. 3.3: max % change against the tilting support stiffness of ``sun`` or ``ring``.

    ``stiffness`` in N m/rad (the figure spans 0-5 N m/urad = 0-5e6 N m/rad).
    """
    if member not in ("sun", "ring"):
        raise ConfigError("member", f"expected 'sun' or 'ring', got {member!r}")
    return sensitivity(gear_set, f"{member}.support.tilting", stiffness, **kwargs)


def polar_inertia_sensitivity(
    gear_set, member: str, inertia, *, floating: bool = True, **kwargs
) -> xr.Dataset:
    """Fig. 3.4: max % change against the polar inertia of ``sun`` or ``ring`` (kg m^2).

    With ``floating`` (as published) the member is first made floating: sun
    ``k = 1e6 N/m, k_theta = 5e4 N m/rad``, ring ``1e7 N/m, 1e5 N m/rad``.
    """
    if member not in ("sun", "ring"):
        raise ConfigError("member", f"expected 'sun' or 'ring', got {member!r}")
    base = {member: {"support": FLOATING[member]}} if floating else None
    return sensitivity(gear_set, f"{member}.polar_inertia", inertia, base=base, **kwargs)
