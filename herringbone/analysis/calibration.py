"""Model updating: fit gear-set parameters to measured natural frequencies.

Bounded nonlinear least squares (:func:`scipy.optimize.least_squares`, trust-region
reflective) on the relative frequency residuals ``r_i = f_model / f_measured - 1`` of the
paired modes (:func:`herringbone.analysis.measured.pair_modes`: by family, symmetry,
energy signature or MAC, not by index). Each parameter is scaled to ``u = (p - low) /
(high - low)`` in [0, 1]; the Jacobian is the mode-shape sensitivity
(:mod:`herringbone.analysis.sensitivity`). A paired model mode is followed through the fit
by its rank within its (family, symmetry) class, where modes do not cross; after the fit
the modes are paired again and the fit repeated until the pairing holds.

Identifiability at the solution, from the scaled Jacobian ``J`` (measured x parameter):
its singular values and rank (singular values above ``RANK_RTOL`` of the largest), the
parameter covariance ``s^2 (J^T J)^+`` (``s`` the measurement uncertainty, relative, given
or estimated from the residuals when there are more paired modes than parameters), the
correlations, and per parameter whether the data determine it. A parameter is
*identifiable* when all three hold:

1. it loads no null direction of ``J`` (rank; otherwise its uncertainty is infinite);
2. its standard uncertainty is at most its bound range;
3. its relative standard uncertainty ``u(p) / |p|`` is at most ``max_relative_uncertainty``
   (default :data:`MAX_RELATIVE_UNCERTAINTY`, 25 %; for a value at zero the uncertainty is
   taken relative to the bound range instead).

Without an uncertainty (not given, and no more paired modes than parameters) only the rank
test applies.
"""

from __future__ import annotations

import numpy as np
import scipy.optimize

from herringbone.analysis.measured import MeasuredModes, model_groups, pair_modes
from herringbone.analysis.modal import modal_analysis
from herringbone.analysis.parameters import parameter_value, with_values
from herringbone.analysis.sensitivity import REL_STEP, matrix_derivatives
from herringbone.config.schema import GearSet
from herringbone.errors import ConfigError
from herringbone.model.assembly import build_model
from herringbone.results.calibration import CalibrationResult

RANK_RTOL = 1e-6
NULL_ATOL = 1e-6  # loading of a null direction of J above which a parameter is undetermined
MAX_PASSES = 4
AT_BOUND = 1e-6  # scaled distance from a bound that counts as at the bound
MAX_RELATIVE_UNCERTAINTY = 0.25  # largest u(p) / |p| of an identifiable parameter


class _Evaluator:
    """Model frequencies and sensitivities at scaled parameters, cached per point."""

    def __init__(self, gear_set, paths, low, high):
        self.gear_set, self.paths, self.low, self.high = gear_set, paths, low, high
        self._cache: dict[tuple, tuple] = {}

    def values(self, u) -> np.ndarray:
        return self.low + np.clip(u, 0.0, 1.0) * (self.high - self.low)

    def gear_set_at(self, u) -> GearSet:
        return with_values(self.gear_set, dict(zip(self.paths, self.values(u), strict=True)))

    def modal(self, u):
        key = tuple(np.round(u, 15))
        if key not in self._cache:
            gs = self.gear_set_at(u)
            modes = modal_analysis(build_model(gs))
            self._cache = {key: (gs, modes, model_groups(modes))}
        return self._cache[key]

    def tracked(self, u, classes):
        """Frequencies and groups of the tracked (family, symmetry, rank) entries."""
        _, modes, groups = self.modal(u)
        index = []
        for family, symmetry, rank in classes:
            hit = np.flatnonzero((groups.family == family) & (groups.symmetry == symmetry)
                                 & (groups.rank == rank))
            if hit.size == 0:
                raise ConfigError("--vary", f"the {family} {symmetry} mode no. {rank + 1} "
                                  "left the model's spectrum during the fit")
            index.append(int(hit[0]))
        return groups.frequency_hz[index], [groups.members[g] for g in index], modes

    def jacobian(self, u, classes, f_meas) -> np.ndarray:
        """d r / d u, shape (paired, parameter)."""
        gs, _, _ = self.modal(u)
        f, members, modes = self.tracked(u, classes)
        omega2 = modes.dataset["omega"].values ** 2
        shapes = modes.shapes
        values = self.values(u)
        jac = np.zeros((len(classes), len(self.paths)))
        for j, path in enumerate(self.paths):
            span = self.high[j] - self.low[j]
            step = REL_STEP * max(abs(values[j]), span)
            d_k, d_m = matrix_derivatives(gs, path, values[j], step, self.low[j], self.high[j])
            for i, m in enumerate(members):
                phi = shapes[:, m]
                reduced = phi.T @ (d_k - np.mean(omega2[m]) * d_m) @ phi
                d_lambda = float(np.mean(np.linalg.eigvalsh((reduced + reduced.T) / 2)))
                df = d_lambda / (2 * (2 * np.pi) ** 2 * f[i])  # f = w / 2 pi
                jac[i, j] = df / f_meas[i] * span
        return jac


def calibrate(
    gear_set: GearSet,
    measured: MeasuredModes,
    vary: dict[str, tuple[float, float]],
    *,
    uncertainty_percent: float | None = None,
    max_relative_uncertainty: float = MAX_RELATIVE_UNCERTAINTY,
    max_evaluations: int = 60,
    progress=None,
) -> CalibrationResult:
    """Fit the parameters ``vary`` (path -> (low, high), SI) to ``measured``.

    Parameters
    ----------
    gear_set : GearSet
        Starting model; a value outside its bounds starts at the nearest bound.
    measured : MeasuredModes
    vary : dict
        Dotted config path -> (low, high) bounds, SI, ``low < high``.
    uncertainty_percent : float, optional
        Standard uncertainty of a measured frequency, percent. Default: estimated from the
        residuals (needs more paired modes than parameters).
    max_relative_uncertainty : float
        Largest relative standard uncertainty ``u(p) / |p|`` (a fraction) of a parameter
        called identifiable (see the module docstring).
    max_evaluations : int
        Model evaluations per least-squares pass.
    progress : callable, optional
        ``progress(done, total)`` after each pass.

    Returns
    -------
    CalibrationResult
    """
    if not vary:
        raise ConfigError("--vary", "give at least one PARAM=LOW:HIGH")
    paths = list(vary)
    low = np.array([vary[p][0] for p in paths], dtype=float)
    high = np.array([vary[p][1] for p in paths], dtype=float)
    for p, a, b in zip(paths, low, high, strict=True):
        if not (np.isfinite(a) and np.isfinite(b) and a < b):
            raise ConfigError("--vary", f"{p}: need LOW < HIGH, got {a:g}:{b:g}")
    if uncertainty_percent is not None and not uncertainty_percent > 0:
        raise ConfigError("--uncertainty-percent", "must be > 0")
    if not (np.isfinite(max_relative_uncertainty) and max_relative_uncertainty > 0):
        raise ConfigError("--identifiable-within", "must be a percentage > 0")
    start = np.array([parameter_value(gear_set, p) for p in paths])
    for path, a, b in zip(paths, low, high, strict=True):  # both bounds give a valid model
        for bound in (a, b):
            try:
                build_model(with_values(gear_set, {path: bound}))
            except ConfigError as exc:
                raise ConfigError("--vary", f"{path} = {bound:g} gives no valid model: "
                                  f"{exc}") from None
    ev = _Evaluator(gear_set, paths, low, high)
    u = np.clip((start - low) / (high - low), 0.0, 1.0)
    _, modes0, groups0 = ev.modal(u)
    initial_pairs, _, _ = pair_modes(measured, modes0, groups0)
    pairs = initial_pairs
    history = []
    fit = None
    for n_pass in range(MAX_PASSES):
        if not pairs:
            raise ConfigError("--measured", "no measured mode pairs with a model mode "
                              "(check family, symmetry and energy columns)")
        meas_idx = sorted(pairs)
        _, _, groups = ev.modal(u)
        classes = [(groups.family[pairs[i]], groups.symmetry[pairs[i]], groups.rank[pairs[i]])
                   for i in meas_idx]
        f_meas = measured.frequency_hz[meas_idx]
        fit = scipy.optimize.least_squares(
            lambda x, c=classes, fm=f_meas: ev.tracked(x, c)[0] / fm - 1.0,
            u,
            jac=lambda x, c=classes, fm=f_meas: ev.jacobian(x, c, fm),
            bounds=(np.zeros(len(paths)), np.ones(len(paths))),
            method="trf",
            xtol=1e-12, ftol=1e-12, gtol=1e-12,
            max_nfev=max_evaluations,
        )
        u = fit.x
        history.append(float(np.sqrt(np.mean(fit.fun**2))) * 100)
        if progress is not None:
            progress(n_pass + 1, MAX_PASSES)
        _, modes, groups = ev.modal(u)
        new_pairs, _, _ = pair_modes(measured, modes, groups)
        if new_pairs == pairs:
            break
        pairs = new_pairs

    gs, modes, groups = ev.modal(u)
    meas_idx = sorted(pairs)
    classes = [(groups.family[pairs[i]], groups.symmetry[pairs[i]], groups.rank[pairs[i]])
               for i in meas_idx]
    f_meas = measured.frequency_hz[meas_idx]
    f_model = groups.frequency_hz[[pairs[i] for i in meas_idx]]
    jac = ev.jacobian(u, classes, f_meas)
    residual = f_model / f_meas - 1.0
    ident = identifiability(jac, residual, high - low, uncertainty_percent,
                            value=ev.values(u), max_relative_uncertainty=max_relative_uncertainty)
    at_bound = np.where(u <= AT_BOUND, "low", np.where(u >= 1 - AT_BOUND, "high", ""))
    return CalibrationResult(
        source_gear_set=gear_set,
        gear_set=gs,
        measured=measured,
        paths=paths,
        low=low,
        high=high,
        start=start,
        value=ev.values(u),
        at_bound=at_bound.tolist(),
        paired_measured=np.array(meas_idx, dtype=int),
        paired_mode=np.array([groups.modes[pairs[i]] + 1 for i in meas_idx], dtype=int),
        model_frequency_hz=f_model,
        model_family=[str(groups.family[pairs[i]]) for i in meas_idx],
        model_symmetry=[str(groups.symmetry[pairs[i]]) for i in meas_idx],
        model_energy={c: v[[pairs[i] for i in meas_idx]] for c, v in groups.energy.items()},
        initial_paired=len(initial_pairs),
        rms_history_percent=history,
        optimizer_status=int(fit.status),
        optimizer_message=str(fit.message),
        **ident,
    )


def identifiability(jac, residual, span, uncertainty_percent=None, *, value=None,
                    max_relative_uncertainty=MAX_RELATIVE_UNCERTAINTY) -> dict:
    """Rank, singular values, uncertainty, correlation and identifiability of the parameters.

    ``jac`` is ``d r / d u`` (paired, parameter) with ``u`` scaled by ``span``; ``value``
    (parameter,) the fitted SI values (default: no relative-uncertainty test). The three
    identifiability tests are in the module docstring.
    """
    m, n = jac.shape
    if m:
        _, s, vt = np.linalg.svd(jac, full_matrices=True)
    else:
        s, vt = np.zeros(0), np.eye(n)
    top = float(s.max()) if s.size else 0.0
    rank = int(np.sum(s > RANK_RTOL * top)) if top > 0 else 0
    null = vt[rank:].T  # (parameter, null)
    null_loading = np.sum(null**2, axis=1) if null.size else np.zeros(n)
    if uncertainty_percent is not None:
        sigma, sigma_source = uncertainty_percent / 100.0, "given"
    elif m > n:
        sigma, sigma_source = float(np.sqrt(np.sum(residual**2) / (m - n))), "residuals"
    else:
        sigma, sigma_source = float("nan"), "none (no more paired modes than parameters)"
    # Covariance sigma^2 (J^T J)^+ from the SVD of J (positive semi-definite by construction).
    v_r = vt[:rank].T
    cov_u = sigma**2 * (v_r / s[:rank] ** 2) @ v_r.T
    std = np.sqrt(np.clip(np.diag(cov_u), 0, None)) * span
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.clip(np.diag(cov_u), 0, None))
        corr = cov_u / np.outer(d, d)
    # A parameter in a null direction of J is undetermined: its variance is infinite there.
    undetermined = null_loading > NULL_ATOL
    std[undetermined] = np.inf
    span = np.asarray(span, dtype=float)
    scale = span if value is None else np.where(np.asarray(value) != 0,
                                                np.abs(np.asarray(value, dtype=float)), span)
    with np.errstate(invalid="ignore", divide="ignore"):
        relative = std / scale
    # NaN (no uncertainty available) fails no comparison: the rank test alone decides.
    identifiable = ~undetermined & ~(std > span)
    if value is not None:
        identifiable &= ~(relative > max_relative_uncertainty)
    return {
        "rank": rank,
        "singular_values": s,
        "uncertainty": std,
        "uncertainty_source": sigma_source,
        "sigma_percent": sigma * 100,
        "correlation": corr,
        "identifiable": identifiable,
        "relative_uncertainty": relative,
        "max_relative_uncertainty": float(max_relative_uncertainty),
        "null_loading": null_loading,
    }
