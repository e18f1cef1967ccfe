"""Forced response with gyroscopic effects (Sondkar Sec. 3.3, Eq. 3.16; Figs. 3.5, 3.6).

``M q'' + (C + W G1) q' + K(W) q = V^T diag(k) e(t)`` where the input speed follows the mesh
frequency of each sweep point, ``W = +-2 pi f_m / (Z_s |W_s - W_c|)`` per unit input speed
(signed by ``operating.direction``), and ``C`` is the damping of the LTI analysis
(:meth:`herringbone.model.assembly.Model.damping_matrix`), so at zero speed the result is the LTI
response. Harmonic ``l`` is solved at ``Omega_l = l 2 pi f_m`` with the same ``W``. With a
turning carrier ``G1`` holds the carrier-frame Coriolis terms and ``K(W) = K + W^2 K2`` its
centripetal and tilt terms (:mod:`herringbone.model.rotating_frame`); held, ``K(W) = K``.

* ``method="modal"``: complex modal summation (Eq. 3.16). In the state space
  ``r' = A r + B F`` with right and left eigenvectors ``L^T R = I``,
  ``r = sum_v R_v (L_v^T B F) / (i Omega - lambda_v)``. It is evaluated in the undamped
  modal basis (:class:`~herringbone.analysis.complex_modes.ModalBasis`, an exact change of
  basis since the rigid-body modes decouple and carry no mesh deflection), block by block,
  one eigen-solution per sweep point.
* ``method="direct"``: ``(K - Omega^2 M + i Omega (C + W G1)) Q = F`` per sweep point and
  harmonic (:func:`herringbone.analysis.response.direct_solve`).

The results use the layout of the LTI :func:`~herringbone.analysis.response.forced_response`.
"""

from __future__ import annotations

import numpy as np

from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.modal import modes_of
from herringbone.analysis.response import (
    _check_frequencies,
    check_method,
    check_sweep_memory,
    direct_solve,
    sweep_dataset,
)
from herringbone.errors import ConfigError
from herringbone.results.response import ResponseResult


def input_speed(model, mesh_frequency_hz) -> np.ndarray:
    """Input-member speed (rad/s, signed by ``operating.direction``) at each mesh frequency."""
    return model.input_speed(mesh_frequency_hz)


def modal_gyroscopic_solve(basis: ModalBasis, f, speeds, harmonics, E, rows=None, progress=None):
    """Complex modal summation over a sweep (Eq. 3.16).

    Parameters
    ----------
    basis : ModalBasis
        With the damping of the model.
    f : ndarray, shape (mesh_frequency,)
    speeds : ndarray, shape (mesh_frequency,)
        Input speed at each sweep point, rad/s.
    harmonics : ndarray of int, shape (harmonic,)
    E : ndarray of complex, shape (harmonic, mesh)
    rows : ndarray, shape (row, dof), optional
    progress : callable, optional
        ``progress(done, total)`` after each sweep point.

    Returns
    -------
    deflection : ndarray of complex, shape (mesh_frequency, harmonic, mesh)
    extra : ndarray of complex, shape (mesh_frequency, harmonic, row)
    """
    model = basis.model
    k = model.meshes.stiffness
    phi_v = model.V @ basis.phi  # (mesh, mode)
    forcing = (k * E) @ phi_v  # modal forces Phi^T V^T diag(k) E_l, (harmonic, mode)
    big_w = 2 * np.pi * np.multiply.outer(f, harmonics)  # (freq, harm)
    eta = np.zeros((f.size, harmonics.size, basis.phi.shape[1]), dtype=complex)
    for i, w in enumerate(speeds):
        for j, b in enumerate(basis.blocks):
            m = b.size
            lam, right, left = basis.block_eig(j, w)
            # L^T B F: B = [0; I] in z = [eta; eta'] coordinates (M^-1 is I in the modal basis).
            coef = left[m:].T @ forcing[:, b].T  # (2m, harm)
            den = 1j * big_w[i][None, :] - lam[:, None]
            eta[i][:, b] = (right[:m] @ (coef / den)).T
        if progress is not None:
            progress(i + 1, f.size)
    flat = eta.reshape(-1, eta.shape[-1])
    shape = big_w.shape + (-1,)
    deflection = (flat @ phi_v.T.astype(complex)).reshape(shape) - E
    if rows is None:
        return deflection, np.zeros(big_w.shape + (0,), dtype=complex)
    extra = (flat @ (rows @ basis.phi).T.astype(complex)).reshape(shape)
    return deflection, extra


def gyroscopic_sweep(
    model,
    mesh_frequency_hz,
    speeds,
    *,
    method: str = "modal",
    stagger: float | None = None,
    modal=None,
    peaks: bool = True,
    progress=None,
) -> ResponseResult:
    """Gyroscopic forced response with the input speed of each sweep point given.

    :func:`gyroscopic_response` calls this with the kinematic speeds; any other ``speeds``
    (e.g. zeros: the LTI limit, or a fixed operating speed) can be studied here.

    Parameters
    ----------
    model : Model
    mesh_frequency_hz : array_like, shape (mesh_frequency,)
    speeds : array_like, shape (mesh_frequency,) or scalar
        Input-member speed, rad/s (signed).
    method, stagger, modal
        As :func:`gyroscopic_response`.
    peaks : bool
        Label resonance peaks (attributed to the real modes at rest).
    progress : callable, optional
        ``progress(done, total)`` after each sweep point.
    """
    check_method(method)
    f = _check_frequencies(mesh_frequency_hz)
    speeds = np.broadcast_to(np.asarray(speeds, dtype=float), f.shape)
    if not np.isfinite(speeds).all():
        raise ConfigError("input_speed", "speeds must be finite")
    te = transmission_error(model, stagger=stagger)
    check_sweep_memory(model, f.size, te.harmonics.size)
    modes = modes_of(model, modal)
    springs = model.element_springs()
    from herringbone.model.element_layout import element_rows

    rows = element_rows(model, springs)[1] if springs else None  # summed per slot
    c = model.damping_matrix(modes)
    if method == "modal":
        basis = ModalBasis(model, modes, c)
        deflection, extra = modal_gyroscopic_solve(
            basis, f, speeds, te.harmonics, te.amplitudes, rows, progress
        )
    else:
        g1 = model.G(1.0)
        rigid = modes.shapes[:, ~modes.elastic]
        parts = []
        for i, w in enumerate(speeds):
            parts.append(direct_solve(
                model, f[i : i + 1], te.harmonics, te.amplitudes, c + w * g1, rows, rigid,
                stiffness=model.K_speed(w),
            ))
            if progress is not None:
                progress(i + 1, f.size)
        deflection = np.concatenate([p[0] for p in parts])
        extra = np.concatenate([p[1] for p in parts])
    ds = sweep_dataset(
        model, f, te, deflection, springs, extra, method=method, stagger=stagger,
        analysis="linear time-invariant with gyroscopic effects", modes=modes if peaks else None,
        attrs={"gyroscopic": 1, **_operating_attrs(model)},
        variables={"input_speed_rpm": ("mesh_frequency", speeds * 60 / (2 * np.pi))},
    )
    return ResponseResult(ds)


def _operating_attrs(model) -> dict:
    """Metadata of ``operating.input_speed`` (rpm, and the mesh frequency it runs at), if set.

    The sweep still takes each point's speed from its mesh frequency; this records where on
    the sweep the operating point lies.
    """
    speed = model.gear_set.operating.input_speed
    if speed is None:
        return {}
    rpm = float(speed * 30 / np.pi)
    return {"operating_speed_rpm": rpm,
            "operating_mesh_frequency_hz": float(model.kinematics.mesh * rpm / 60.0)}


def gyroscopic_response(
    model,
    mesh_frequency_hz,
    *,
    method: str = "modal",
    stagger: float | None = None,
    modal=None,
    progress=None,
) -> ResponseResult:
    """Steady-state response to the phased transmission errors with gyroscopic moments.

    The input speed of each sweep point follows its mesh frequency through the kinematics
    (``W = 2 pi f_m / (Z_s |W_s - W_c|)`` per unit input speed; stationary carrier:
    ``W_s = 2 pi f_m / Z_s``), and every spinning member turns at its kinematic speed.

    Parameters
    ----------
    model : Model
    mesh_frequency_hz : array_like, shape (mesh_frequency,)
        Mesh frequencies, Hz.
    method : {"modal", "direct"}
        Complex modal summation (Eq. 3.16) or a direct solve, same damping as the LTI model.
    stagger : float, str or pint.Quantity, optional
        Left-right stagger (plain numbers rad, or ``"90 deg"``); overrides
        ``gear_set.excitation.stagger``.
    modal : ModalResult, optional
        Real modes of ``model``.
    progress : callable, optional
        ``progress(done, total)`` after each sweep point (e.g. a progress bar).

    Returns
    -------
    ResponseResult
        The LTI layout (dims mesh_frequency, harmonic, mesh) plus ``input_speed_rpm``.

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> result = gyroscopic_response(model, [500.0, 1000.0])
    >>> result.dataset["force_max"].shape
    (2, 16)
    """
    from herringbone.units import optional_si

    f = _check_frequencies(mesh_frequency_hz)
    stagger = optional_si(stagger, "angle", "stagger")
    return gyroscopic_sweep(
        model, f, input_speed(model, f), method=method, stagger=stagger, modal=modal,
        progress=progress,
    )
