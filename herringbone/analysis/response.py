"""Linear time-invariant forced response to phased transmission errors (docs/model.md section 9).

For harmonic l at mesh frequency ``w`` (``W = l w``) the TE force is
``F_l = V^T diag(k) E_l`` and the response ``Q_l = H(W) F_l``; the mesh deflection is
``p_l = V Q_l - E_l`` (dynamic transmission error) and the mesh force ``F_jl = k_j p_jl``.
Everything is computed in mesh space through ``V``:

* ``method="modal"`` (modal summation, Sondkar Eq. 2.27): with ``Phi = V Q`` (mesh x mode,
  elastic modes only) the modal forces are ``P_l = Phi^T (k * E_l)``, the modal responses
  ``eta_lv = P_lv / (w_v^2 - W^2 + 2 i zeta_v w_v W)`` and ``p_l = Phi eta_l - E_l``. The whole
  sweep is one broadcast over (mesh_frequency, harmonic, mode).
* ``method="direct"``: ``(K - W^2 M + i W C) Q_l = F_l`` per frequency and harmonic, with
  ``C = a K + b M`` (proportional damping) or, for modal damping, the equivalent
  ``C = M Q diag(2 zeta w) Q^T M`` over the elastic modes, so both methods use the same
  damping. At ``W = 0`` the singular ``K`` of a set with a rigid-body mode is deflated
  (``K + M R R^T M``), which returns the elastic (M-orthogonal) static solution.

Rigid-body modes carry no mesh deflection (``V r = 0``) so the TE never excites them; they
are left out of the modal sum.
"""

from __future__ import annotations

import warnings

import numpy as np

from herringbone.analysis.excitation import transmission_error
from herringbone.analysis.frf import dof_dynamic_stiffness
from herringbone.analysis.modal import PerModel, modes_of
from herringbone.errors import ArrangementNote, ConfigError
from herringbone.geometry import sun_ring_phase
from herringbone.model.assembly import Model
from herringbone.model.element_forces import ELEMENT_CATEGORIES
from herringbone.model.element_layout import element_rows
from herringbone.model.loads import dynamic_factor_load
from herringbone.results.metadata import run_metadata
from herringbone.results.peaks import set_peaks
from herringbone.results.response import ResponseResult, response_dataset

METHODS = ("modal", "direct")
# Modal forces below this fraction of a harmonic's largest are round-off (forbidden modes).
PRUNE_RTOL = 1e-13
# Mesh frequencies per block of the modal products (the temporaries, ~0.5 MB, in cache).
FREQUENCY_BLOCK = 256


# Compatibility aliases (moved to the model; use the Model methods in new code).
def modal_damping_ratio(model: Model, omega: np.ndarray) -> np.ndarray:
    """Alias of :meth:`Model.modal_damping_ratio` (moved to :mod:`herringbone.model.damping`)."""
    return model.modal_damping_ratio(omega)


def damping_matrix(model: Model, modal=None) -> np.ndarray:
    """Alias of :meth:`Model.damping_matrix` (moved to :mod:`herringbone.model.damping`)."""
    return model.damping_matrix(modal)


def element_springs(model: Model, categories=ELEMENT_CATEGORIES):
    """Alias of :meth:`Model.element_springs`."""
    return model.element_springs(categories)


def element_operator(model: Model, springs) -> np.ndarray:
    """Alias of :meth:`Model.element_operator`."""
    return model.element_operator(springs)


def check_method(method: str) -> None:
    """Refuse a ``method`` other than those of :data:`METHODS`."""
    if method not in METHODS:
        raise ConfigError(
            "method", f"unknown method {method!r}; choose one of {', '.join(METHODS)}"
        )


def _check_frequencies(mesh_frequency_hz) -> np.ndarray:
    from herringbone.limits import MAX_MESH_FREQUENCY_HZ, MAX_SWEEP_POINTS, check_count

    try:
        f = np.atleast_1d(np.asarray(mesh_frequency_hz, dtype=float))
    except (TypeError, ValueError):
        raise ConfigError("mesh_frequency", "need an array of frequencies in Hz") from None
    if f.ndim != 1 or f.size == 0 or not np.isfinite(f).all() or (f < 0).any():
        raise ConfigError("mesh_frequency", "need a 1-D array of finite frequencies >= 0 Hz")
    check_count(f.size, MAX_SWEEP_POINTS, "mesh_frequency", "mesh frequencies")
    if f.max() > MAX_MESH_FREQUENCY_HZ:
        raise ConfigError(
            "mesh_frequency", f"{f.max():g} Hz is above the limit {MAX_MESH_FREQUENCY_HZ:g} Hz"
        )
    return f


def _modal_constants(model: Model, modal):
    """``(phi, q, omega, zeta)`` of the elastic modes, cached on ``modal`` for ``model``.

    ``phi = V Q`` (mesh, mode), the shapes ``Q`` (dof, mode), ``omega`` (mode,) rad/s and the
    damping ratios ``zeta`` (mode,) are the same for every sweep of the same model and modes
    (both immutable).
    """
    cached = modal.__dict__.get("_modal_sum_constants")
    if cached is not None and cached.model() is model:
        return cached.value
    keep = modal.elastic
    q = modal.shapes[:, keep]
    omega = modal.dataset["omega"].values[keep]
    value = (model.V @ q, q, omega, model.modal_damping_ratio(omega))
    modal.__dict__["_modal_sum_constants"] = PerModel(model, value)
    return value


def modal_solve(model: Model, modal, mesh_frequency_hz, harmonics, E, rows=None, out=None):
    """Modal summation over the elastic modes, vectorised over the sweep.

    Parameters
    ----------
    mesh_frequency_hz : ndarray, shape (mesh_frequency,)
    harmonics : ndarray of int, shape (harmonic,)
    E : ndarray of complex, shape (harmonic, mesh)
        Phased transmission-error harmonics, m.
    rows : ndarray, shape (row, dof), optional
        Extra output operators (e.g. stacked element springs ``diag(k) B``).
    out : ndarray of complex, shape (harmonic, mesh_frequency, mesh), optional
        Where the deflections are written (C-contiguous), e.g. part of a larger buffer.

    Returns
    -------
    deflection : ndarray of complex, shape (mesh_frequency, harmonic, mesh)
        ``p = V q - E``, m. Laid out (harmonic, mesh_frequency, mesh) in memory (a
        transposed view of ``out`` when given), so each harmonic's block is contiguous.
    extra : ndarray of complex, shape (mesh_frequency, harmonic, row)
        ``rows @ q`` (empty when ``rows`` is None), laid out like ``deflection``.

    Notes
    -----
    Per harmonic, modes whose modal force is below :data:`PRUNE_RTOL` of the largest are
    skipped: those are the families and parities the selection rules forbid (their modal
    force is round-off), so the sum is the same to round-off and several times cheaper.
    The frequencies run in blocks of :data:`FREQUENCY_BLOCK`: the temporaries stay in cache
    and are reused, and each product is written straight into its place in the output.
    """
    phi, q, omega, zeta = _modal_constants(model, modal)
    forcing = (model.meshes.stiffness * E) @ phi  # modal forces (harmonic, mode)
    n_mesh = phi.shape[0]
    # Mesh deflections and extra rows from the same products: one (mode, mesh + row) operator.
    ops = phi if rows is None else np.vstack([phi, rows @ q])
    n_out = ops.shape[0]
    f = np.asarray(mesh_frequency_hz, dtype=float)
    n_f, n_h = f.size, len(harmonics)
    fused = n_out == n_mesh
    shape = (n_h, n_f, n_mesh)
    if out is not None and (out.shape != shape or out.dtype != complex
                            or not out.flags.c_contiguous):
        raise ValueError(f"out must be a C-contiguous complex array of shape {shape}")
    deflection = np.empty(shape, dtype=complex) if out is None else out
    extra = np.empty((n_h, n_f, n_out - n_mesh), dtype=complex)
    # Blocks of nearly equal size: a last block of one row would take BLAS's matrix-vector
    # path, whose sums round differently from the matrix product's.
    n_blocks = -(-n_f // FREQUENCY_BLOCK)
    edges = [n_f * j // n_blocks for j in range(n_blocks + 1)]
    block = max(np.diff(edges), default=0)
    product = None if fused else np.empty((block, n_out), dtype=complex)
    for i, order in enumerate(harmonics):
        size = np.abs(forcing[i])
        live = size > PRUNE_RTOL * max(float(size.max()), 1e-300)
        n_live = int(live.sum())
        wv, zv = omega[live], zeta[live]
        # eta = P / d, d = w_v^2 - W^2 + 2 i zeta w_v W: with 1 / d = A - i B
        # (A = Re d / |d|^2, B = Im d / |d|^2) the per-mode P folds into the operator, so one
        # real product [A B] @ weights gives the (re, im) pairs of Phi eta (complex layout).
        wv2, cv = wv**2, 2 * zv * wv
        p_re, p_im = forcing[i, live].real[:, None], forcing[i, live].imag[:, None]
        op = ops[:, live].T  # (live mode, mesh + row), real
        weights = np.empty((2 * n_live, n_out, 2))  # rows (A, B); columns (re, im) pairs
        weights[:n_live, :, 0] = p_re * op
        weights[:n_live, :, 1] = p_im * op
        weights[n_live:, :, 0] = p_im * op
        weights[n_live:, :, 1] = -p_re * op
        weights = weights.reshape(2 * n_live, 2 * n_out)
        big_w = 2 * np.pi * order * f
        # d = (Re d, Im d) = [[w_v^2, -1, 0], [0, 0, 2 zeta_v w_v]] @ [1, W^2, W]: one real
        # product with a single rounding per entry (the other terms are exact: products by
        # 1, -1 and 0), so the same bits as w_v^2 - W^2 and (2 zeta_v w_v) W, twice as fast
        # as the broadcast ufuncs.
        terms = np.zeros((2, n_live, 3))
        terms[0, :, 0], terms[0, :, 1], terms[1, :, 2] = wv2, -1.0, cv
        terms = terms.reshape(2 * n_live, 3)
        powers = np.stack([np.ones_like(big_w), big_w**2, big_w])  # (3, mesh_frequency)
        # Mode-major temporaries (long inner loops over the block's frequencies): d, turned
        # in place into [A B] (2 live mode, frequency); its squares; 1 / |d|^2.
        d, square = np.empty((2, n_live, block)), np.empty((2, n_live, block))
        g = np.empty((n_live, block))
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            m = hi - lo
            dm, sm, gm = d[..., :m], square[..., :m], g[:, :m]
            np.matmul(terms, powers[:, lo:hi], out=dm.reshape(2 * n_live, m))
            np.multiply(dm, dm, out=sm)
            np.add(sm[0], sm[1], out=gm)
            np.reciprocal(gm, out=gm)
            dm *= gm
            abm = dm.reshape(2 * n_live, m).T  # (frequency, 2 live mode), a view
            if fused:  # mesh deflections alone: the product lands in place, E subtracted
                dst = deflection[i, lo:lo + m]
                np.matmul(abm, weights, out=dst.view(float))
                dst -= E[i]
            else:
                np.matmul(abm, weights, out=product[:m].view(float))
                np.subtract(product[:m, :n_mesh], E[i], out=deflection[i, lo:lo + m])
                extra[i, lo:lo + m] = product[:m, n_mesh:]
    return deflection.transpose(1, 0, 2), extra.transpose(1, 0, 2)


def direct_solve(
    model: Model, mesh_frequency_hz, harmonics, E, damping, rows=None, rigid=None, stiffness=None
):
    """Direct frequency-domain solve of ``(K - W^2 M + i W C) Q = V^T diag(k) E``.

    ``rigid`` (dof, n_rigid), mass-normalised rigid-body modes, deflates ``K`` at ``W = 0``.
    ``stiffness`` replaces ``model.K`` (e.g. ``model.K_speed(W)`` of a turning carrier).
    Same returns as :func:`modal_solve`.
    """
    K, M, V = (model.K if stiffness is None else stiffness), model.M, model.V
    force = (model.meshes.stiffness * E) @ V  # (harmonic, dof) = (V^T diag(k) E_l)^T
    big_w = 2 * np.pi * np.multiply.outer(mesh_frequency_hz, harmonics)  # (freq, harm)
    flat_w = big_w.ravel()
    flat_f = np.broadcast_to(force, big_w.shape + force.shape[-1:]).reshape(-1, force.shape[-1])
    k_static = model.deflated_stiffness(rigid) if rigid is not None else K
    q = np.empty(flat_f.shape, dtype=complex)
    # One 2-D solve per (frequency, harmonic): numpy's stacked (batched) solve is ~25 times
    # slower than this loop for 126 x 126 complex systems (measured, OpenBLAS 0.3.31).
    for n, (w, rhs) in enumerate(zip(flat_w, flat_f, strict=True)):
        a = dof_dynamic_stiffness(K, M, damping, w, k_static)
        q[n] = np.linalg.solve(a, rhs)
    q = q.reshape(big_w.shape + (-1,))
    deflection = q @ V.T - E
    extra = q @ rows.T if rows is not None else np.zeros(q.shape[:2] + (0,))
    return deflection, extra


# Said once per gear set and process (a study repeats the same model).
_TURNING_SAID: set[str] = set()


def _note_turning_carrier(model: Model) -> dict:
    """Warn (once) that the LTI response of a turning carrier omits the carrier-frame terms.

    Returns the dataset attribute that records it (empty with the carrier held).
    """
    if not model.turning_carrier:
        return {}
    name = model.gear_set.name
    if name not in _TURNING_SAID:
        _TURNING_SAID.add(name)
        warnings.warn(
            f"{name}: the carrier turns, and the linear time-invariant response leaves out the "
            "carrier-frame Coriolis, centripetal and tilt terms (it is their zero-speed limit); "
            "the gyroscopic response (--gyroscopic, gyroscopic_response) includes them",
            ArrangementNote,
            stacklevel=3,
        )
    return {"carrier_frame_terms": "omitted (zero-speed limit)"}


def _sweep_pair(n_harmonics: int, n_frequencies: int, n_meshes: int):
    """Buffers for a sweep's deflections and mesh forces, views of one allocation.

    Returns ``out`` (harmonic, mesh_frequency, mesh), C-contiguous, for :func:`modal_solve`,
    and the mesh-force array (mesh_frequency, harmonic, mesh) laid out like its result.
    One block of twice the size instead of two: glibc raises its trim threshold to twice the
    largest block it has unmapped, so a loop of sweeps reuses the heap instead of returning
    it to the system and taking every page again as a fault (~1,000 a 2000-point sweep,
    about 1 ms).
    """
    pair = np.empty((2, n_harmonics, n_frequencies, n_meshes), dtype=complex)
    return pair[0], pair[1].transpose(1, 0, 2)


def check_sweep_memory(model: Model, n_frequencies: int, n_harmonics: int) -> None:
    """Refuse a sweep whose complex (frequency, harmonic, DOF) arrays will not fit in memory.

    A few complex arrays of that shape are alive at once (receptance, response, mesh and
    element forces): four are counted.
    """
    from herringbone.limits import check_memory

    n = n_frequencies * max(n_harmonics, 1) * (model.dofs.size + 2 * model.V.shape[0])
    check_memory(4 * 16 * n, "mesh_frequency", f"a sweep of {n_frequencies} mesh frequencies")


def forced_response(
    model: Model,
    mesh_frequency_hz,
    *,
    method: str = "modal",
    stagger: float | None = None,
    modal=None,
    element_forces: bool = True,
    peaks: bool = True,
) -> ResponseResult:
    """Steady-state LTI response to the phased transmission errors over a mesh-frequency sweep.

    Parameters
    ----------
    model : Model
    mesh_frequency_hz : array_like, shape (mesh_frequency,)
        Mesh frequencies ``w_m / 2 pi``, Hz (0 gives the static solution).
    method : {"modal", "direct"}
        Modal summation over the elastic modes, or a direct solve per frequency and
        harmonic with the same damping.
    stagger : float, str or pint.Quantity, optional
        Left-right stagger ``Gamma_stg`` (plain numbers rad, or ``"90 deg"``); overrides
        ``gear_set.excitation.stagger``.
    modal : ModalResult, optional
        Precomputed modes of ``model`` (computed when needed and not given).
    element_forces : bool
        Also compute planet-bearing and support dynamic forces (``k B q``).
    peaks : bool
        Find and label resonance peaks (the dataset's ``peak`` dimension).

    Returns
    -------
    ResponseResult
        Dataset with dims (mesh_frequency, harmonic, mesh): ``mesh_force``,
        ``mesh_deflection`` (complex harmonics), ``force_max``, ``force_rms``,
        ``dynamic_factor``, ``dte_max`` and ``element_force`` (mesh_frequency, element,
        component) with its static and peak loads (:mod:`herringbone.results.element_force`).

    Examples
    --------
    >>> from herringbone.config import load_gear_set
    >>> from herringbone.model.assembly import build_model
    >>> model = build_model(load_gear_set("example:sondkar2012"))
    >>> result = forced_response(model, [500.0, 1000.0])
    >>> result.dataset["force_max"].shape
    (2, 16)
    """
    from herringbone.units import optional_si

    check_method(method)
    f = _check_frequencies(mesh_frequency_hz)
    turning = _note_turning_carrier(model)
    stagger = optional_si(stagger, "angle", "stagger")
    te = transmission_error(model, stagger=stagger)
    check_sweep_memory(model, f.size, te.harmonics.size)
    springs = model.element_springs() if element_forces else []
    rows = element_rows(model, springs)[1] if springs else None  # summed per slot
    need_modes = method == "modal" or peaks or model.gear_set.damping.model == "modal"
    modes = modes_of(model, modal) if need_modes or (f == 0).any() else None
    mesh_force = None
    if method == "modal":
        # Deflections and mesh forces in one allocation (see _sweep_pair).
        out, mesh_force = _sweep_pair(te.harmonics.size, f.size, model.V.shape[0])
        deflection, extra = modal_solve(model, modes, f, te.harmonics, te.amplitudes, rows, out)
        np.multiply(model.meshes.stiffness, deflection, out=mesh_force)
    else:
        rigid = modes.shapes[:, ~modes.elastic] if modes is not None else None
        c = model.damping_matrix(modes)
        deflection, extra = direct_solve(model, f, te.harmonics, te.amplitudes, c, rows, rigid)
    ds = sweep_dataset(
        model, f, te, deflection, springs, extra, method=method, stagger=stagger,
        analysis="linear time-invariant", modes=modes if peaks else None, attrs=turning,
        mesh_force=mesh_force,
    )
    return ResponseResult(ds)


def _with_element_forces(ds, model, springs, extra, harmonics):
    """``ds`` with ``element_force`` (dynamic), ``element_force_static`` and the exact peak."""
    from herringbone.analysis.element_loads import periodic_element_forces, static_element_forces
    from herringbone.results.element_force import add_element_forces

    layout, rows = element_rows(model, springs)
    static = static_element_forces(model, rows)
    dynamic, peak = periodic_element_forces(extra, harmonics, static)
    return add_element_forces(ds, layout, dynamic, static, peak)


def sweep_dataset(model: Model, f, te, deflection, springs, extra, *, method, stagger, analysis,
                  modes=None, attrs=None, variables=None, mesh_force=None):
    """The response dataset of a linear sweep: mesh and element forces, attributes, peaks.

    Parameters
    ----------
    f : ndarray, shape (mesh_frequency,)
    te : PhasedExcitation
        The transmission error that drove the sweep.
    deflection : ndarray of complex, shape (mesh_frequency, harmonic, mesh)
    springs, extra
        Element springs and their stacked force harmonics (``element_operator`` rows).
    modes : ModalResult, optional
        Given: resonance peaks are labelled with these modes (``peak`` dimension).
    attrs, variables : dict, optional
        Further attributes, and data variables added before the peaks are labelled.
    mesh_force : ndarray of complex, shape (mesh_frequency, harmonic, mesh), optional
        ``k * deflection`` where the caller has it already (computed here otherwise).
    """
    used_stagger = model.gear_set.excitation.stagger if stagger is None else float(stagger)
    ds = response_dataset(
        model,
        f,
        te.harmonics,
        mesh_force=model.meshes.stiffness * deflection if mesh_force is None else mesh_force,
        mesh_deflection=deflection,
        static_load=dynamic_factor_load(model.gear_set, model.geometry),
        mesh_stiffness=model.meshes.stiffness,
        attrs={
            "analysis": analysis,
            "method": method,
            "stagger_rad": used_stagger,
            "stagger_deg": float(np.degrees(used_stagger)),
            "dynamic_factor_load": model.gear_set.conventions.dynamic_factor_load,
            "mesh_helix_angle": model.gear_set.conventions.mesh_helix_angle,
            "sun_ring_phase_rad": sun_ring_phase(model.gear_set, model.geometry),
            "sun_ring_phase_source": (
                "given" if model.gear_set.excitation.sun_ring_phase is not None else "derived"
            ),
            "equally_spaced": int(model.geometry.equally_spaced),
            **run_metadata(
                model, analysis=analysis, method=method, stagger=used_stagger,
                speed=("the input speed follows each mesh frequency (input_speed_rpm)"
                       if (attrs or {}).get("gyroscopic") else
                       "no gyroscopic terms: speed enters through the mesh frequency only"),
            ),
            **(attrs or {}),
        },
    )
    if springs:
        ds = _with_element_forces(ds, model, springs, extra, te.harmonics)
    for name, value in (variables or {}).items():
        ds[name] = value
    if modes is not None:
        from herringbone.analysis.peaks import label_peaks

        set_peaks(ds, label_peaks(ds, model, modes, te.amplitudes, te.harmonics))
    return ds
