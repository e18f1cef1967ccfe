"""Continuation in speed of the undamped Campbell branches of one block (``method="continuation"``).

Undamped, each symmetry block is ``y' = S(W) y`` with ``S = [[0, L^T], [-L, -W g]]`` real
skew-symmetric, ``K(W) = Omega^2 + W^2 k2 = L L^T`` (``L = Omega`` with the carrier held) and
``y = [L^T eta; eta']``. ``H = i S`` is Hermitian: the positive-frequency branches are the
eigenvectors ``x_k`` with ``H x_k = -omega_k x_k``; their conjugates carry ``+omega_k``.

The first speed is a full block solve
(:func:`~herringbone.analysis.campbell_sweep.solve_speed`, degenerate pairs split as in the
reference). At every later speed the branch vectors ``X`` of the previous three speeds are
extrapolated quadratically (in ``x`` itself: ``L^T(W)`` is smooth in ``W``, so no change of
frame per speed), orthonormalised (unit columns, then one Newton-Schulz step) and refined
by perturbation iterations in their own basis, all in real arithmetic: with
``B = X^H H X`` and ``N = X^T H X`` (coupling to the conjugates) the first-order corrections
``x_k += sum_j B_jk / (mu_k - mu_j) x_j + N_jk / (mu_k - omega_j) conj(x_j)`` converge
quadratically, and the eigenvalue is the Rayleigh quotient plus its second-order term.
A step is accepted when that second-order term is below ``EIG_RTOL`` and the vector
correction below ``VEC_TOL``. This is a Rayleigh-quotient (inverse-iteration-like)
refinement done for all branches at once with matrix products instead of one factorisation
per branch.

Gap test: where a coupling is not small against its frequency gap
(``|B_jk| > GAP_RATIO |omega_j - omega_k|``), the branches come close (a crossing or a
veering inside the block): that cluster is solved exactly in its subspace (Rayleigh-Ritz,
a small Hermitian eigensolve) and its vectors are assigned to its branches with the cost of
:func:`~herringbone.analysis.tracking.track` (``1 - MAC`` plus the relative miss of the linear
frequency predictor). A step that does not converge in ``MAX_ITER`` iterations is solved in
full and assigned the same way. Exactly degenerate pairs that do not split (couplings at
round-off, ``COUPLING_FLOOR``) keep their vectors, as the tracker's cluster alignment does.

The slopes (``eta = eta' / (i omega)`` of each eigenvector with a turning carrier, so no
solve with ``L^T``) and the MAC of consecutive speeds are taken per speed on the stacked
blocks, while they are in cache. All blocks are advanced together: each is padded to the
largest block with decoupled modes above its spectrum (exact eigenvectors, zero couplings,
dropped from the results) and the iterations run on stacked arrays, so the Python overhead
is paid once per speed.

A turning carrier whose ``K(W)`` is not positive definite somewhere in the sweep (divergence)
and the damped problem are not Hermitian: such blocks come back ``None`` and the caller uses
the per-speed solve for them.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.sparse.csgraph import connected_components

from herringbone.analysis.campbell_sweep import branch_arrays, rest_derivative, solve_speed
from herringbone.analysis.complex_modes import ModalBasis
from herringbone.analysis.tracking import FREQUENCY_WEIGHT, mac

GAP_RATIO = 0.1  # coupling / frequency gap above which two branches are "close"
COUPLING_FLOOR = 1e-13  # couplings below this times the largest frequency are round-off
EIG_RTOL = 1e-9  # accepted second-order eigenvalue term, relative to the frequency (the
#                   third-order rest is about VEC_TOL times smaller)
VEC_TOL = 1e-4  # accepted first-order vector correction (the result is then ~VEC_TOL^2)
MAX_ITER = 8
ORTHO_TOL = 1e-13  # accepted departure from orthonormality (relative round-off of B)


def _swap(a: np.ndarray) -> np.ndarray:
    return np.swapaxes(a, -1, -2)


def _diagonal(a: np.ndarray) -> np.ndarray:
    """Writable view of the diagonals (..., k) of a C-contiguous (..., k, k) array."""
    if not a.flags.c_contiguous:  # reshape would copy
        raise ValueError("a C-contiguous array is needed")
    k = a.shape[-1]
    return a.reshape(a.shape[:-2] + (k * k,))[..., :: k + 1]


def _real(x: np.ndarray) -> np.ndarray:
    """``[Re x, Im x]`` along the last axis."""
    return np.concatenate([x.real, x.imag], axis=-1)


def _complex(ab: np.ndarray) -> np.ndarray:
    m = ab.shape[-1] // 2
    return ab[..., :m] + 1j * ab[..., m:]


class _Stack:
    """The blocks ``indices`` padded to one size ``M`` and stacked (block first).

    ``x = [L^T eta; eta']`` of each block in rows ``[0, M)`` and ``[M, 2 M)``; the padding
    modes sit above the block's spectrum, uncoupled.
    """

    def __init__(self, basis: ModalBasis, indices: list[int], factors: list):
        self.indices = indices
        self.sizes = [basis.blocks[i].size for i in indices]
        nb, size = len(indices), max(self.sizes)
        self.size = size
        self.om = np.empty((nb, size))
        self.g = np.zeros((nb, size, size))
        self.k2 = k2 = np.zeros((nb, size, size))
        for j, i in enumerate(indices):
            b = basis.blocks[i]
            m = b.size
            self.om[j, :m] = basis.omega[b]
            self.om[j, m:] = basis.omega[b].max() * (1.5 + 0.01 * np.arange(size - m))
            self.g[j, :m, :m] = basis.g[np.ix_(b, b)]
            k2[j, :m, :m] = basis.k2[np.ix_(b, b)]
        self.lt = None
        if basis.turning:  # L^T(W) at every speed, (step, block, M, M)
            self.lt = np.zeros((factors[0].shape[0], nb, size, size))
            for j, f in enumerate(factors):
                m = self.sizes[j]
                self.lt[:, j, :m, :m] = f
                self.lt[:, j, np.arange(m, size), np.arange(m, size)] = self.om[j, m:]
        self.skew = np.zeros((nb, 2 * size, 2 * size))  # S(W), see operator
        if self.lt is None:
            k = np.arange(size)
            self.skew[:, k, size + k], self.skew[:, size + k, k] = self.om, -self.om

    def frame(self, s: int, j=slice(None)):
        """``L^T`` of speed index ``s`` (blocks ``j``), or None with the carrier held."""
        return None if self.lt is None else self.lt[s, j]

    def operator(self, w: float, s: int) -> np.ndarray:
        """``S(W)`` (block, 2 M, 2 M) of speed index ``s``, in a buffer reused across speeds."""
        n = self.size
        if self.lt is not None:
            self.skew[:, :n, n:] = self.lt[s]
            np.negative(_swap(self.lt[s]), out=self.skew[:, n:, :n])
        np.multiply(self.g, -w, out=self.skew[:, n:, n:])
        return self.skew

    def to_x(self, y: np.ndarray, lt) -> np.ndarray:
        """Rest energy coordinates ``[Omega eta; eta']`` (block, 2 M, k) to ``x``."""
        if lt is None:
            return y
        n = self.size
        return np.concatenate([lt @ (y[:, :n] / self.om[:, :, None]), y[:, n:]], axis=1)

    def to_rest(self, x: np.ndarray, lt, j=slice(None)) -> np.ndarray:
        """``x`` (block, 2 M, k) to unit vectors in the rest energy coordinates."""
        if lt is not None:
            n = self.size
            top = self.om[j, :, None] * np.linalg.solve(lt, x[:, :n])
            x = np.concatenate([top, x[:, n:]], axis=1)
        return x / np.linalg.norm(x, axis=1, keepdims=True)

    def pad(self, j: int, y: np.ndarray) -> np.ndarray:
        """Block ``j``'s (2 m, m) rest vectors into (2 M, M), the padding modes' own added."""
        n, m = self.size, self.sizes[j]
        out = np.zeros((2 * n, n), dtype=complex)
        out[:m, :m], out[n:n + m, :m] = y[:m], y[m:]
        k = np.arange(m, n)
        out[k, k], out[n + k, k] = 1 / np.sqrt(2), 1j / np.sqrt(2)  # S y = i omega y
        return out

    def unpad(self, j: int, y: np.ndarray) -> np.ndarray:
        """(..., 2 M, M) to block ``j``'s (..., 2 m, m)."""
        n, m = self.size, self.sizes[j]
        return np.concatenate([y[..., :m, :m], y[..., n:n + m, :m]], axis=-2)


def _orthonormal(ab: np.ndarray) -> np.ndarray:
    """Make ``[x, conj(x)]`` orthonormal (``x^H x = I``, ``x^T x = 0``), ``ab = [Re x, Im x]``.

    That is ``sqrt 2 ab`` orthogonal. Newton-Schulz steps ``ab (3/2 - ab^T ab)`` (products
    only; each squares the error) when ``ab`` is nearly so, else Cholesky QR (order kept).
    """
    m = ab.shape[-1] // 2
    eye = np.eye(2 * m)
    eye15 = 1.5 * eye
    gram = _swap(ab) @ ab
    d = gram.diagonal(axis1=-2, axis2=-1)
    scale = 1.0 / np.sqrt(d[..., :m] + d[..., m:])  # 1 / |x_k|: unit columns first
    scale = np.concatenate([scale, scale], axis=-1)
    gram *= scale[..., :, None]
    gram *= scale[..., None, :]
    # step = 3/2 - gram of the unit columns; its departure from 1 is -(2 gram - 1) / 2.
    step = np.subtract(eye15, gram, out=gram)
    dev = step - eye
    err = 2.0 * max(dev.max(), -dev.min())
    if err > 1e-2:
        ab = ab * scale[..., None, :]
        return ab @ np.linalg.inv(_swap(np.linalg.cholesky(3.0 * eye - 2.0 * step)))
    if err <= ORTHO_TOL:
        return ab * scale[..., None, :]
    ab = ab @ (scale[..., :, None] * step)  # unit columns and one step in one product
    err = err * err  # the step leaves about 3/4 err^2
    while err > ORTHO_TOL:
        ab = ab @ (eye15 - _swap(ab) @ ab)
        err = err * err
    return ab


def _assign(prev_rest, new_rest, f_new, f_pred) -> np.ndarray:
    """Column of ``new`` for each previous branch: the cost of ``track``."""
    scale = np.maximum(np.abs(f_pred), 1e-300)[:, None]
    cost = (1.0 - mac(prev_rest, new_rest)) + FREQUENCY_WEIGHT * np.abs(
        f_new[None, :] - f_pred[:, None]) / scale
    rows, cols = linear_sum_assignment(cost)
    return cols[np.argsort(rows)]


def _solve_close(st: _Stack, s: int, ab, b, close, prev_x, f_pred):
    """Rayleigh-Ritz on each cluster of close branches, assigned as the tracker does.

    ``ab``, ``prev_x`` (the previous speed's ``x``) real pairs ``[Re, Im]``; ``b`` complex
    ``x^H H x`` (block, M, M).
    """
    x, prev = _complex(ab), st.to_rest(_complex(prev_x), st.frame(s - 1))
    for j in np.flatnonzero(close.any(axis=(1, 2))):
        cj = close[j]
        _, label = connected_components(cj | cj.T, directed=False)
        for lab in np.unique(label[cj.any(axis=0) | cj.any(axis=1)]):
            c = np.flatnonzero(label == lab)
            val, vec = np.linalg.eigh(b[j][np.ix_(c, c)])
            new = x[j][:, c] @ vec
            rest = st.to_rest(new[None], st.frame(s, slice(j, j + 1)), slice(j, j + 1))[0]
            pick = _assign(prev[j][:, c], rest, -val / (2 * np.pi), f_pred[j, c])
            x[j][:, c] = new[:, pick]
    return _orthonormal(_real(x))


def _refine(st: _Stack, s: int, w: float, ab, prev_x, f_pred):
    """Perturbation iterations at one speed from orthonormal ``ab = [Re x, Im x]``.

    All in real arithmetic (the complex ``B = x^H H x`` and ``N = x^T H x`` by their real
    and imaginary parts). Returns (omega (block, M), ab (block, 2 M, 2 M), whether close
    clusters were solved) or None when not converged.
    """
    n = st.size
    op = st.operator(w, s)
    rot = np.empty((len(st.indices), 2 * n, 2 * n))
    resolved = False
    with np.errstate(divide="ignore"):  # an exact degenerate pair coupled: gap 0, "close"
        for _ in range(MAX_ITER):
            t = _swap(ab) @ (op @ ab)  # [a b]^T S [a b], (block, 2 M, 2 M), skew
            taa, tab, tba, tbb = t[:, :n, :n], t[:, :n, n:], t[:, n:, :n], t[:, n:, n:]
            # B = x^H H x (H = i S, x = a + i b): Re B = tba - tab, Im B = taa + tbb; the
            # coupling to the conjugates N = x^T H x: Re N = -(tab + tba), Im N = taa - tbb.
            # t is skew, so mu = diag(Re B) = 2 diag(tba) and diag(Im B) = 0.
            br, bi = tba - tab, taa + tbb
            mu = 2.0 * tba.diagonal(axis1=1, axis2=2)
            floor = COUPLING_FLOOR * np.abs(mu).max(axis=1)[:, None, None]
            off2 = br * br
            off2 += bi * bi
            _diagonal(off2)[...] = 0.0
            # 1 / (mu_k - mu_j) at (j, k) where the coupling is above round-off, else 0.
            gap = mu[:, None, :] - mu[:, :, None]
            np.putmask(gap, off2 <= floor * floor, np.inf)
            inv_gap = np.divide(1.0, gap, out=gap)
            c2 = off2 * inv_gap
            c2 *= inv_gap  # |C_jk|^2, C = B_jk / (mu_k - mu_j)
            if c2.max() > GAP_RATIO**2:  # branches come close: solve each cluster in its subspace
                b = br + 1j * bi
                _diagonal(b)[...] = mu
                ab = _solve_close(st, s, ab, b, c2 > GAP_RATIO**2, prev_x, f_pred)
                resolved = True
                continue
            inv_conj = mu[:, None, :] + mu[:, :, None]
            inv_conj = np.divide(1.0, inv_conj, out=inv_conj)  # 1 / (mu_k - omega_j)
            nr, ni = tab + tba, taa - tbb  # -Re N, Im N
            n2 = nr * nr
            n2 += ni * ni
            n2 *= inv_conj  # |N_jk|^2 / (mu_k - omega_j)
            # Accepted: small vector correction, then small second-order eigenvalue term.
            done = max(c2.max(), (n2 * inv_conj).max()) <= VEC_TOL**2
            if done:
                off2 *= inv_gap
                off2 += n2
                second = np.sum(off2, axis=1)
                done = (np.abs(second) <= EIG_RTOL * np.abs(mu)).all()
            # x <- x (I + C) + conj(x) D, C = B / gap, D = N_jk / (mu_k - omega_j), in real form.
            cr, ci = br * inv_gap, bi * inv_gap
            dr, di = nr * inv_conj, ni * inv_conj  # -Re D, Im D
            _diagonal(cr)[...] = 1.0
            np.subtract(cr, dr, out=rot[:, :n, :n])
            np.add(ci, di, out=rot[:, :n, n:])
            np.subtract(di, ci, out=rot[:, n:, :n])
            np.add(cr, dr, out=rot[:, n:, n:])
            ab = ab @ rot
            if done:
                # Vectors orthonormal to ~step^2; the next speed's predictor is made orthonormal.
                return -(mu + second), ab, resolved
            ab = _orthonormal(ab)
    return None


def _continue_phase(prev: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``y`` with each column's phase turned to the previous one's (the predictor needs a
    continuous phase); both ``[Re, Im]`` pairs (block, rows, 2 k)."""
    m = y.shape[-1] // 2
    pa, pb, ya, yb = prev[..., :m], prev[..., m:], y[..., :m], y[..., m:]
    re = np.sum(pa * ya + pb * yb, axis=-2)  # prev^H y, (block, k)
    im = np.sum(pa * yb - pb * ya, axis=-2)
    size = np.hypot(re, im)
    safe = size > 0
    cos = np.where(safe, re / np.where(safe, size, 1.0), 1.0)[..., None, :]
    sin = np.where(safe, -im / np.where(safe, size, 1.0), 0.0)[..., None, :]
    return np.concatenate([cos * ya - sin * yb, sin * ya + cos * yb], axis=-1)


def _extrapolation(known: np.ndarray, at: float) -> np.ndarray:
    """Lagrange weights (k,) of the values at the speeds ``known`` (k <= 3) for speed ``at``."""
    c = np.ones(known.size)
    for i in range(known.size):
        for j in range(known.size):
            if j != i:
                c[i] *= (at - known[j]) / (known[i] - known[j])
    return c


def _observe(st: _Stack, w: float, omega, x):
    """Slopes ``d omega / dW`` (block, M) of the converged ``x`` (block, 2 M, 2 M) at
    ``omega`` (block, M), in real arithmetic, and the rest vectors for :func:`_mac`.

    The rest vectors ``y`` (block, 2 M, 2 M), ``[Re | Im]`` columns as ``x``, are not
    normalised: their squared norms (block, M) come with them. With the carrier held ``y``
    is ``x`` itself (not copied).
    """
    n = st.size
    re, im = x[:, n:, :n], x[:, n:, n:]  # eta' = x_bot, rows by branch
    if st.lt is None:  # -2 u^T g v of y_2 = u + i v (g skew) over |y|^2, as the reference
        y = x
        norm2 = _fold(np.sum(x * x, axis=1))
        slope = -2 * np.sum(re * (st.g @ im), axis=1) / norm2
    else:  # eta = eta' / (i omega) of an eigenvector (no solve with L^T)
        om2 = np.concatenate([omega, omega], axis=1)[:, None, :]
        eta = np.concatenate([im, -re], axis=2) / om2  # [Re eta | Im eta]
        eg = 2 * np.sum(eta[:, :, :n] * (st.g @ eta[:, :, n:]), axis=1)  # eta^H g eta = i eg
        ek = _fold(np.sum(eta * (st.k2 @ eta), axis=1))  # eta^H k2 eta (k2 symmetric)
        e2 = _fold(np.sum(eta * eta, axis=1))
        # d omega / dW = (2 W ek - omega eg) / (2 omega e2 + W eg), from
        # eta^H (-omega^2 + i omega W g + K(W)) eta = 0 differentiated in W.
        slope = (2 * w * ek - omega * eg) / (2 * omega * e2 + w * eg)
        y = np.concatenate([st.om[:, :, None] * eta, x[:, n:]], axis=1)  # [Omega eta; eta']
        norm2 = _fold(np.sum(y * y, axis=1))
    return slope, (y, norm2)


def _mac(a, b) -> np.ndarray:
    """``|a_k^H b_k|^2 / (|a_k|^2 |b_k|^2)`` (block, M) of vectors from :func:`_observe`."""
    (a, na), (b, nb) = a, b
    n = a.shape[2] // 2
    aa, ab, ba, bb = a[:, :, :n], a[:, :, n:], b[:, :, :n], b[:, :, n:]
    re = _fold(np.sum(a * b, axis=1))
    im = np.sum(aa * bb - ab * ba, axis=1)
    return (re * re + im * im) / (na * nb)


def _fold(v: np.ndarray) -> np.ndarray:
    """(..., 2 k) sums over ``[Re | Im]`` columns to (..., k)."""
    k = v.shape[-1] // 2
    return v[..., :k] + v[..., k:]


def _factor(basis: ModalBasis, index: int, speeds: np.ndarray):
    """``L^T(W)`` (step, m, m) of ``K(W) = Omega^2 + W^2 k2 = L L^T`` of block ``index``;
    None where ``K(W)`` is not positive definite somewhere; True with the carrier held."""
    if not basis.turning:
        return True
    b = basis.blocks[index]
    k = np.diag(basis.omega[b] ** 2) + speeds[:, None, None] ** 2 * basis.k2[np.ix_(b, b)]
    try:
        return _swap(np.linalg.cholesky(k))
    except np.linalg.LinAlgError:
        return None


def continuation_blocks(basis: ModalBasis, speeds: np.ndarray, on_step=None) -> list:
    """Tracked branches of every block by continuation in speed (see the module docstring).

    Parameters
    ----------
    basis : ModalBasis
    speeds : ndarray, shape (step,)
        Signed input speeds, rad/s, increasing.
    on_step : callable, optional
        Called once per (block, speed).

    Returns
    -------
    list of dict or None, one per block
        As :func:`~herringbone.analysis.campbell_sweep.block_sweep`; ``None`` for a block
        whose problem is not Hermitian somewhere (damped, or ``K(W)`` not positive definite).
    """
    count = len(basis.blocks)
    factors = [None] * count if basis.damped else [
        _factor(basis, i, speeds) for i in range(count)]
    indices = [i for i in range(count) if factors[i] is not None]
    out = [None] * count
    if not indices:
        return out
    st = _Stack(basis, indices, [factors[i] for i in indices])
    nb, n, steps = len(indices), st.size, speeds.size
    d_a = [rest_derivative(basis, i) for i in indices]
    omega = np.empty((steps, nb, n))
    xs = np.empty((4, nb, 2 * n, 2 * n))  # the last four speeds' x, [Re x, Im x] (ring)
    y0 = np.empty((nb, 2 * n, n), dtype=complex)
    slope0 = []
    for j, i in enumerate(indices):
        lam, y, sl = solve_speed(basis, i, speeds[0], True, d_a[j])
        omega[0, j] = np.concatenate([lam.imag, st.om[j, st.sizes[j]:]])
        y0[j] = st.pad(j, y)
        slope0.append(sl)
    xs[0] = _real(st.to_x(y0, st.frame(0)))
    slope = np.empty((steps, nb, n))
    y_prev = _real(y0)  # rest vectors as _observe's
    y_prev = (y_prev, _fold(np.sum(y_prev * y_prev, axis=1)))
    min_mac = np.ones((nb, n))
    tick = (lambda: [on_step() for _ in indices]) if on_step is not None else (lambda: None)
    tick()
    for s in range(1, steps):
        # x(W) is smooth in W (so is L^T(W)): extrapolated in x itself.
        c = _extrapolation(speeds[max(s - 3, 0):s], speeds[s])
        pred = c[-1] * xs[(s - 1) % 4]
        f_pred = c[-1] * omega[s - 1]
        for k in range(2, c.size + 1):
            pred += c[-k] * xs[(s - k) % 4]
            f_pred += c[-k] * omega[s - k]
        f_pred /= 2 * np.pi
        last = xs[(s - 1) % 4]
        done = _refine(st, s, speeds[s], _orthonormal(pred), last, f_pred)
        if done is None:  # no convergence: full solves, assigned as the tracker does
            y = np.empty_like(y0)
            prev = st.to_rest(_complex(last), st.frame(s - 1))
            for j, i in enumerate(indices):
                lam, yj, _ = solve_speed(basis, i, speeds[s], False, d_a[j])
                full = st.pad(j, yj)
                f_new = np.concatenate([lam.imag, st.om[j, st.sizes[j]:]]) / (2 * np.pi)
                pick = _assign(prev[j], full, f_new, f_pred[j])
                omega[s, j], y[j] = 2 * np.pi * f_new[pick], full[:, pick]
            x, resolved = _real(st.to_x(y, st.frame(s))), True
        else:
            omega[s], x, resolved = done
        # The refinement keeps each branch's phase to first order (the correction has no
        # component along x_k); a cluster solve or a full solve does not: turned back.
        xs[s % 4] = _continue_phase(last, x) if resolved else x
        slope[s], y = _observe(st, speeds[s], omega[s], xs[s % 4])
        np.minimum(min_mac, _mac(y_prev, y), out=min_mac)
        y_prev = y
        tick()
    for j, i in enumerate(indices):
        m = st.sizes[j]
        slope[0, j, :m] = slope0[j]
        out[i] = branch_arrays(basis, i, 1j * omega[:, j, :m], slope[:, j, :m],
                               st.unpad(j, y0[j]), min_mac[j, :m])
    return out


def continuation_sweep(basis: ModalBasis, index: int, speeds: np.ndarray, on_step=None):
    """:func:`continuation_blocks` of block ``index`` alone (dict, or None)."""
    one = object.__new__(ModalBasis)
    one.__dict__.update(basis.__dict__)
    one.__dict__.pop("_structure", None)  # cached per block
    one.blocks = [basis.blocks[index]]
    return continuation_blocks(one, speeds, on_step)[0]
