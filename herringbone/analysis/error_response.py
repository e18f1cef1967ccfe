"""Error-induced dynamics: steady-state response to errors that turn with the members.

An error tied to a member (runout, indexing, roundness; :mod:`herringbone.model.errors`)
is a mesh-space excitation ``e(t) = Re sum_t E_t exp(i mu_t w_m t)`` at the member's rotation
orders ``mu_t = k / Z_m`` (in mesh orders: the sun turns once relative to the carrier every
``Z_s`` mesh cycles, a planet every ``Z_p``, the ring every ``Z_r``). With all meshes in
contact the structure is linear, so each term's response adds to that of the transmission
error (linear superposition):

* ``"lti"`` (constant mesh stiffness): one line per term,
  ``F_t = D (R(mu_t w) D E_t - E_t)``, ``R(W) = V H(W) V^T`` the mesh-space receptance.
* ``"ltv"`` (time-varying mesh stiffness ``k(t) = kbar + Re sum_l K_l exp(i l w_m t)``):
  the stiffness modulates each error line into sidebands ``mu_t + j`` (j = -J..J) around
  every mesh harmonic. The lines of one term couple only among themselves, so each term
  is a small Hill system in mesh space,
  ``U_j + R_j sum_{l != 0} kappa_l U_{j-l} = R_j kappa_j E``,
  ``kappa_0 = kbar``, ``kappa_{+-l} = K_l / 2, conj(K_l) / 2``; contact force
  ``F_j = sum_l kappa_l (U_{j-l} - E delta_{j-l,0})``. The mesh damping is that of the LTI
  model (``a K_mean + b M``: its fluctuation with ``k(t)`` is left out).

Receptances come from the undamped elastic modal basis (exact: the rigid rotation carries no
mesh deflection), gyroscopic terms are left out (the LTI model of the forced response).
The static part is the load sharing with the errors that do not turn (pins, thickness,
apex), solved with contact loss. The dynamic planet load (sun-planet force summed over the
sides) is sampled over the common period of the lines (``lcm`` of the rotation periods, up to
:data:`MAX_WINDOW_CYCLES` mesh cycles); ``contact_loss`` flags where the total mesh force
reaches zero, where superposition stops being valid. ``"ntv"`` solves the periodic steady
state over that common period with tooth separation instead
(:mod:`herringbone.analysis.error_periodic`).
A housing sensor reads the fixed member's support force (x and y).
"""

from __future__ import annotations

import math
import numbers
from collections import OrderedDict
from fractions import Fraction

import numpy as np

from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.load_sharing import static_contact_system
from herringbone.config.errors import Errors
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.limits import MAX_MESH_FREQUENCY_HZ, check_plausible
from herringbone.model.assembly import Model
from herringbone.model.errors import error_harmonics
from herringbone.results.error_response import ErrorResponseResult, error_response_dataset

MODELS = ("lti", "ltv", "ntv")
MAX_WINDOW_CYCLES = 2048  # longest sampled window, mesh cycles
SAMPLES_PER_CYCLE = 24


class MeshReceptance:
    """``R(W) = V H(W) V^T`` and the DOF transfer ``H(W) V^T`` in the elastic modal basis.

    ``H(W) = (K - W^2 M + i W C)^-1`` restricted to the elastic modes (``V`` annihilates the
    rigid rotation, so no mesh-space force excites it). Negative ``W`` gives the conjugate.
    """

    def __init__(self, model: Model):
        basis = ModalBasis(model, damping=model.damping_matrix())
        self.phi = basis.phi
        self.omega2 = basis.omega ** 2
        self.c = basis.c
        self.vphi = model.V @ basis.phi  # (mesh, mode)

    def _inverse(self, w: float) -> np.ndarray:
        a = np.diag(self.omega2 - w * w) + 1j * w * self.c
        return np.linalg.solve(a, self.vphi.T.astype(complex))  # (mode, mesh)

    def batch(self, w: np.ndarray, rows: np.ndarray, chunk: int = 1024):
        """``R(W)`` (freq, mesh, mesh) and ``rows H(W) V^T`` (freq, row, mesh) at ``w`` (freq,).

        ``rows`` (row, dof): output operator (e.g. the housing sensor's springs).
        """
        w = np.asarray(w, dtype=float)
        n_mesh = self.vphi.shape[0]
        r = np.empty((w.size, n_mesh, n_mesh), dtype=complex)
        t = np.empty((w.size, rows.shape[0], n_mesh), dtype=complex)
        rphi = rows @ self.phi
        off = self.c - np.diag(np.diag(self.c))
        diagonal = np.abs(off).max(initial=0.0) <= 1e-12 * np.abs(self.c).max(initial=1e-300)
        if not diagonal:
            chunk = max(1, chunk // 8)
        for lo in range(0, w.size, chunk):
            ww = w[lo:lo + chunk, None]
            if diagonal:  # proportional or modal damping: A is diagonal in the modal basis
                x = (self.vphi.T[None] / (self.omega2 - ww**2 + 1j * ww * np.diag(self.c))
                     [:, :, None])  # (freq, mode, mesh)
            else:
                a = (np.diag(self.omega2)[None] - (ww**2)[:, :, None] * np.eye(self.omega2.size)
                     + 1j * ww[:, :, None] * self.c[None])
                x = np.linalg.solve(a, np.broadcast_to(self.vphi.T.astype(complex),
                                                       (ww.shape[0],) + self.vphi.T.shape))
            r[lo:lo + chunk] = self.vphi[None] @ x
            t[lo:lo + chunk] = rphi[None] @ x
        return r, t

    def mesh_and_dofs(self, w: float):
        """``R(W)`` (mesh, mesh) and ``H(W) V^T`` (dof, mesh)."""
        x = self._inverse(w)
        return self.vphi @ x, self.phi @ x


def _mesh_orders(model: Model, source: str, order: float) -> Fraction:
    """Exact mesh order ``k / Z_m`` of an error term."""
    gs = model.gear_set
    teeth = gs.ring.teeth if source.startswith("ring") else (
        gs.planet.teeth if source.startswith("planet") else gs.sun.teeth)
    # order is k Z_s / Z_m (per sun turn): the mesh order is order / Z_s = k / Z_m
    k = round(order * teeth / gs.sun.teeth)
    return Fraction(k, teeth)


def _stiffness_kappa(model: Model, stagger, torque) -> dict[int, np.ndarray]:
    """``kappa_l`` (mesh,) for l != 0 from the phased stiffness harmonics.

    Raises
    ------
    ConfigError
        If ``k(t)`` of a mesh falls to zero or below over a mesh cycle (harmonic amplitudes
        larger than the mean stiffness), naming the stiffness table (``model.mesh_excitation``
        refuses it).
    """
    excitation = model.mesh_excitation(torque=torque, stagger=stagger)
    try:
        ks = excitation.stiffness_fluctuation()
    except ConfigError as exc:
        raise ConfigError("mesh_model", "the time-varying stiffness needs mesh-stiffness "
                          f"harmonics ({exc})") from None
    out: dict[int, np.ndarray] = {}
    for order, amp in zip(ks.harmonics, ks.amplitudes, strict=True):
        out[int(order)] = amp / 2
        out[-int(order)] = np.conj(amp) / 2
    return out


def _solve_term(rec, w_mesh, mu, E, k, kappa, offsets, springs):
    """Lines (offset,) of one error term: contact forces (offset, mesh), sensor (offset, 2).

    Mesh-space force on the structure ``n = kbar u - k(t) (u - e)``, ``U_j = R_j N_j``.
    """
    n_mesh, n = E.size, len(offsets)
    blocks = [rec.mesh_and_dofs((mu + j) * w_mesh) for j in offsets]
    index = {j: i for i, j in enumerate(offsets)}
    weights = {0: k, **kappa}  # kappa_0 = kbar
    big = np.eye(n * n_mesh, dtype=complex)
    rhs = np.zeros(n * n_mesh, dtype=complex)
    for i, j in enumerate(offsets):
        r = blocks[i][0]
        rows = slice(i * n_mesh, (i + 1) * n_mesh)
        for shift, kap in kappa.items():
            if j - shift in index:
                c = index[j - shift]
                big[rows, c * n_mesh:(c + 1) * n_mesh] += r * kap[None, :]
        if j in weights:
            rhs[rows] = r @ (weights[j] * E)
    u = np.linalg.solve(big, rhs).reshape(n, n_mesh)
    force = np.empty((n, n_mesh), dtype=complex)
    sensor = np.empty((n, springs.shape[0]), dtype=complex)
    for i, j in enumerate(offsets):
        drive = weights[j] * E if j in weights else np.zeros(n_mesh, dtype=complex)
        for shift, kap in kappa.items():
            if j - shift in index:
                drive = drive - kap * u[index[j - shift]]
        force[i] = k * u[i] - drive  # F_j = kbar U_j - N_j
        sensor[i] = springs @ (blocks[i][1] @ drive)
    return force, sensor


def _sensor_rows(model: Model) -> tuple[np.ndarray, str]:
    """Force rows (2, dof) of the fixed member's translational support (x, y)."""
    fixed = model.gear_set.operating.fixed_member
    rows = np.zeros((2, model.dofs.size))
    found = False
    unit = np.column_stack([model.member_motion(fixed, x, np.zeros(3)) for x in np.eye(3)[:2]])
    for e in model.elements:
        if e.category == "support" and e.member == fixed and e.group == "translational":
            # Each spring's force along its own direction (an elastic ring's are local).
            rows[:, e.dofs] += (e.B @ unit[e.dofs]).T @ (e.k[:, None] * e.B)
            found = True
    if not found:
        raise ConfigError(f"{fixed}.support.radial",
                          "the fixed member has no radial support: no housing sensor")
    return rows, fixed


class _DynamicSystem:
    """Error-independent part of the error response of one design (cached like the static
    contact system: tolerance samples of one design share it)."""

    def __init__(self, model: Model):
        self.model = model
        self.receptance = MeshReceptance(model)
        self.springs, self.fixed = _sensor_rows(model)


_CACHE: OrderedDict[str, _DynamicSystem] = OrderedDict()
_CACHE_SIZE = 4


def _dynamic_system(gear_set: GearSet) -> _DynamicSystem:
    key = gear_set.model_dump_json(exclude={"errors"})
    if key not in _CACHE:
        _CACHE[key] = _DynamicSystem(static_contact_system(gear_set).model)
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(key)
    return _CACHE[key]


def error_response(
    model: Model | GearSet,
    mesh_frequency_hz,
    *,
    mesh_model: str = "lti",
    sidebands: int = 2,
    torque: float | None = None,
    stagger: float | None = None,
    errors: Errors | None = None,
    harmonics: int | None = None,
    progress=None,
) -> ErrorResponseResult:
    """Steady-state response to the errors of ``model.gear_set`` that turn with the members.

    Parameters
    ----------
    model : Model or GearSet
    mesh_frequency_hz : array_like, shape (mesh_frequency,)
        Mesh frequencies (> 0), Hz.
    mesh_model : {"lti", "ltv", "ntv"}
        Constant mesh stiffness, or the time-varying stiffness of the excitation (sidebands),
        or ``"ntv"``: the time-varying stiffness with tooth separation, solved for the
        periodic steady state over the common period of the members' rotations
        (:mod:`herringbone.analysis.error_periodic`).
    sidebands : int
        ``J``: lines ``mu_t + j``, ``|j| <= J`` (``"ltv"`` only).
    harmonics : int, optional
        ``H``: mesh harmonics of the ``"ntv"`` solve (default
        :data:`~herringbone.analysis.error_periodic.DEFAULT_HARMONICS`).
    progress : callable, optional
        ``progress(done, total)`` after each mesh frequency (``"ntv"``).
    torque : float, optional
        Input torque for the static load and the stiffness load case, N m (default: the
        operating torque).
    stagger : float, optional
        Right-to-left stagger of the stiffness harmonics, rad (default: the config's).
    errors : Errors, optional
        Errors to use instead of the gear set's.

    Returns
    -------
    ErrorResponseResult
        Dims mesh_frequency, line, mesh, planet, direction
        (see :mod:`herringbone.results.error_response`).
    """
    if mesh_model not in MODELS:
        raise ConfigError("mesh_model", f"expected one of {', '.join(MODELS)}, got {mesh_model!r}")
    if not isinstance(sidebands, int) or not 0 <= sidebands <= 12:
        raise ConfigError("sidebands", f"must be an integer 0..12, got {sidebands!r}")
    f = np.atleast_1d(np.asarray(mesh_frequency_hz, dtype=float))
    if f.ndim != 1 or f.size == 0 or not np.isfinite(f).all() or (f <= 0).any():
        raise ConfigError("mesh_frequency_hz", "mesh frequencies must be finite and > 0 Hz")
    if f.max() > MAX_MESH_FREQUENCY_HZ:
        raise ConfigError("mesh_frequency_hz",
                          f"{f.max():g} Hz is above the limit {MAX_MESH_FREQUENCY_HZ:g} Hz")
    gs = model.gear_set if isinstance(model, Model) else model
    t_in = gs.operating.input_torque if torque is None else float(torque)
    if not (np.isfinite(t_in) and t_in > 0):
        raise ConfigError("torque", f"the input torque must be > 0 N m, got {t_in!r}")
    check_plausible(t_in, "torque", "torque")
    system = static_contact_system(gs)
    model = system.model
    h = error_harmonics(model, gs.errors if errors is None else errors)
    if h.order.size == 0:
        raise ConfigError("errors", "no error turns with a member (runout, indexing, "
                          "roundness): nothing to excite; see load-sharing for the static errors")
    dyn = _dynamic_system(gs)
    static = system.solve(t_in, h.mean, dofs=False).mesh_force
    k = model.meshes.stiffness
    kappa = _stiffness_kappa(model, stagger, t_in) if mesh_model != "lti" else {}
    if mesh_model == "ntv":
        return _ntv(model, system, dyn, h, kappa, f, t_in, harmonics, static, progress, gs)
    offsets = list(range(-sidebands, sidebands + 1)) if kappa else [0]
    springs, fixed, rec = dyn.springs, dyn.fixed, dyn.receptance
    mu = [_mesh_orders(model, s, o) for s, o in zip(h.source, h.order, strict=True)]
    # Lines: folded exact frequencies (mesh orders) shared by the whole sweep.
    keys = sorted({abs(m + j) for m in mu for j in offsets})
    line_index = {key: i for i, key in enumerate(keys)}
    n_f, n_l, n_mesh = f.size, len(keys), k.size
    force = np.zeros((n_f, n_l, n_mesh), dtype=complex)
    sensor = np.zeros((n_f, n_l, 2), dtype=complex)
    with np.errstate(all="ignore"):  # an overflow is refused below, in one line
        for a, freq in enumerate(f):
            w = 2 * np.pi * freq
            for m, E in zip(mu, h.amplitude, strict=True):
                lines, sens = _solve_term(rec, w, float(m), E, k, kappa, offsets, springs)
                for j, line, s in zip(offsets, lines, sens, strict=True):
                    order = m + j
                    fold = (lambda x: x) if order >= 0 else np.conj
                    force[a, line_index[abs(order)]] += fold(line)
                    sensor[a, line_index[abs(order)]] += fold(s)
    bad = ~(np.isfinite(force).all(axis=(1, 2)) & np.isfinite(sensor).all(axis=(1, 2)))
    if bad.any():  # e.g. W^2 overflowing: no answer rather than NaN lines
        raise ConfigError("mesh_frequency_hz", f"the response at {f[bad][0]:g} Hz is not "
                          "finite: mesh frequency out of range")
    period = math.lcm(*[key.denominator for key in keys])
    window = min(period, MAX_WINDOW_CYCLES)
    orders = np.array([float(key) for key in keys])
    return ErrorResponseResult(error_response_dataset(
        f, orders, force, sensor, static, system.planet_rows, model.meshes.labels,
        window=window, samples_per_cycle=SAMPLES_PER_CYCLE,
        attrs={"mesh_model": mesh_model, "sidebands": int(sidebands) if kappa else 0,
               "torque_nm": float(t_in), "common_period_mesh_cycles": int(period),
               "window_mesh_cycles": int(window), "sensor_member": fixed,
               "gear_set": gs.name, "sources": ", ".join(sorted(set(h.source)))},
    ))


def _ntv(model, system, dyn, h, kappa, f, torque, harmonics, static, progress, gs):
    """The ``"ntv"`` model (:mod:`herringbone.analysis.error_ntv`)."""
    from herringbone.analysis.error_ntv import ntv_result, periodic_problem, solve_sweep
    from herringbone.analysis.error_periodic import DEFAULT_HARMONICS

    count = DEFAULT_HARMONICS if harmonics is None else harmonics
    if isinstance(count, bool) or not isinstance(count, numbers.Integral) \
            or not 1 <= count <= 32:
        raise ConfigError("harmonics", f"must be an integer 1..32, got {harmonics!r}")
    count = int(count)  # numpy integers too
    mu = [_mesh_orders(model, s, o) for s, o in zip(h.source, h.order, strict=True)]
    problem = periodic_problem(model, system, h, mu, kappa, torque, count)
    with np.errstate(all="ignore"):
        states, sensors, methods, periodicity = solve_sweep(problem, dyn.receptance,
                                                            dyn.springs, f, progress)
    if not all(np.isfinite(s.deflection).all() for s in states):
        raise ConfigError("mesh_frequency_hz", "the periodic solve did not stay finite: "
                          "mesh frequency or errors out of range")
    return ntv_result(f, states, sensors, problem, static, system.planet_rows,
                      model.meshes.labels,
                      {"mesh_model": "ntv", "sidebands": 0, "torque_nm": float(torque),
                       "common_period_mesh_cycles": int(problem.period),
                       "window_mesh_cycles": int(problem.period), "sensor_member": dyn.fixed,
                       "gear_set": gs.name, "sources": ", ".join(sorted(set(h.source)))},
                      methods, periodicity)
