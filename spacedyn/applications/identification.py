"""Identification of the inertial parameters from measured joint torques, and the motion to measure.

    est = sd.identify(arm, q, qd, qdd, tau)                # base parameters, std, condition number
    est = sd.identify(arm, q, tau=tau, t=t)                # positions only: rates by a Savitzky-Golay filter
    pay = sd.identify_payload(arm, motion, tau)            # the grasped object: mass, com in {T}, inertia
    motion = sd.excitation_trajectory(arm, period=10)      # a finite Fourier series for the experiment

Model: tau = Y(q, qd, qdd) pi (:mod:`spacedyn.numeric.regressor`); only the base parameters pi_base = K pi
are identifiable, tau = Y_base pi_base. Least squares, weighted joint by joint by the noise of
that joint's residual (estimated from an ordinary fit first), as is usual since Gautier's work;
standard deviations from the covariance sigma^2 (W^T W)^-1; the condition number is that of the
stacked base regressor W. ``consistent=True`` fits the standard parameters of every body with its
4x4 pseudo-inertia positive semi-definite (non-negative mass, inertia satisfying the triangle
inequality; Wensing, Kim and Slotine 2017) and friction >= 0, to the optimum of that convex problem
(:mod:`spacedyn.applications.consistent`), with a small pull towards the robot file's values for the directions
the data cannot see.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from spacedyn.applications.consistent import consistent_lstsq, is_consistent  # noqa: F401 (is_consistent: re-exported)
from spacedyn.model.inertial import parameter_count, parameter_names, parameter_unit, standard_parameters
from spacedyn.model.parts import limit_value
from spacedyn.numeric.fixed import friction_torques
from spacedyn.numeric.regressor import BaseParameters, base_parameters, independent_columns, joint_range, regressor

#: a base parameter whose variance inflation ((W^T W)^-1_kk |W_k|^2, columns as measured) exceeds this
#: is reported as not excited by the data
POORLY_EXCITED = 1e6


class IdentificationWarning(UserWarning):
    """The data do not excite a parameter (it is not identifiable from them), or the rates computed
    from positions limit the fit; then ``window`` [s] is a filter window that passes the check (None
    if none found), else None."""

    window = None


# ------------------------------------------------------------------------------------------------
# Data
# ------------------------------------------------------------------------------------------------

def differentiate(t, q, window: float | None = None, order: int = 3):
    """(q, qd, qdd) from sampled positions: a Savitzky-Golay filter (local polynomial of degree ``order``
    over ``window`` seconds, default 0.05 s or 7 samples, whichever is more; odd number of samples), its
    value, first and second derivatives, zero phase. ``t`` (N,) [s] evenly spaced; ``q`` (N, n)."""
    from scipy.signal import savgol_filter

    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    if t.ndim != 1 or t.size != q.shape[0] or t.size < 2:
        raise ValueError(f"t must be (N,) with one time per row of q; got {t.shape} for q {q.shape}")
    dt = np.diff(t)
    if np.any(dt <= 0) or np.ptp(dt) > 1e-6 * dt.mean() + 1e-12:
        raise ValueError("t must be strictly increasing and evenly spaced to differentiate positions")
    h = float(dt.mean())
    if window is not None and not (np.isfinite(window) and window > 0):
        raise ValueError(f"window must be a duration > 0 s, got {window}")
    length = _window_samples(h, window)
    if length > t.size:
        raise ValueError(f"the filter window ({length} samples) is longer than the data ({t.size} samples)")
    smooth = [savgol_filter(q, length, order, deriv=d, delta=h, axis=0, mode="interp") for d in (0, 1, 2)]
    return tuple(smooth)


def _window_samples(h, window):
    """The filter's odd number of samples for a sampling interval h [s]: window [s] (default 0.05), at least 7."""
    length = max(7, int(round((0.05 if window is None else window) / h)))
    return length + 1 - length % 2


#: the largest relative error of the filter's qdd on the motion's highest significant frequency before it is said
ATTENUATION = 0.01


def _qdd_error(samples, x, order=3):
    """|H(x) / H_ideal(x) - 1| of the Savitzky-Golay second derivative over ``samples`` samples at the
    frequencies ``x`` [cycles per sample]: how much it attenuates (or amplifies) a sinusoid's acceleration."""
    from scipy.signal import savgol_coeffs

    c = savgol_coeffs(samples, order, deriv=2, delta=1.0, use="dot")
    k = np.arange(samples) - samples // 2
    w = 2 * np.pi * np.atleast_1d(np.asarray(x, dtype=float))
    return np.abs(np.cos(np.outer(w, k)) @ c / -(w ** 2) - 1)


def highest_frequency(t, q, share: float = 0.01) -> float:
    """The motion's highest significant frequency [Hz]: over the joints, the frequency below which the
    spectrum of the acceleration (second differences of q, mean removed, Hann window) holds all its energy
    but ``share``^2 of it (what is left above is ``share`` of the acceleration, rms), counting only the
    frequencies above ten times the spectrum's noise floor (the median of its upper half).
    ``t`` (N,) [s] evenly spaced, ``q`` (N, n)."""
    t = np.asarray(t, dtype=float)
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if t.size < 8:
        return 0.0
    h = float(np.mean(np.diff(t)))
    a = (q[2:] - 2 * q[1:-1] + q[:-2]) / h ** 2
    a = a - a.mean(axis=0)
    f = np.fft.rfftfreq(len(a), h)
    X = np.abs(np.fft.rfft(a * np.hanning(len(a))[:, None], axis=0))
    best = 0.0
    for j in range(q.shape[1]):
        Xj = X[:, j]
        floor = np.median(Xj[len(Xj) // 2:])
        energy = np.cumsum(np.where(Xj > 10 * floor, Xj, 0.0) ** 2)
        if energy[-1] > 0:
            best = max(best, float(f[np.searchsorted(energy, (1 - share ** 2) * energy[-1])]))
    return best


def _rate_check(t, q, window):
    """Warn (one line) when the filter attenuates the accelerations of the motion's fastest significant
    component (:func:`highest_frequency`) by more than ``ATTENUATION``: the window is too long for it
    (then the window that resolves it), or the sampling rate too low even for the shortest, 7-sample,
    filter (then the rate needed [Hz])."""
    h = float(np.mean(np.diff(t)))
    rate = 1.0 / h
    samples = _window_samples(h, window)
    top = highest_frequency(t, q)
    if top <= 0 or _qdd_error(samples, top * h)[0] <= ATTENUATION:
        return
    error = _qdd_error(samples, top * h)[0]
    grid = np.linspace(1e-4, 0.5, 20001)
    resolving = [length for length in range(7, samples, 2) if _qdd_error(length, top * h)[0] <= ATTENUATION]
    head = (f"the motion has components up to {top:.3g} Hz, whose accelerations the {samples}-sample filter "
            f"({samples * h:.3g} s) computing them from positions at {rate:.4g} Hz misses by "
            f"{100 * min(error, 9.99):.0f} %")
    if resolving:
        length = max(resolving)
        w = f"{length * h:.3g}"
        advice = f"use a window of {w} s or less (window={w}, --window {w}), or log qd and qdd"
    else:
        ok = _qdd_error(7, grid) <= ATTENUATION  # true from 0 up to the largest frequency it resolves
        needed = top / grid[max(int(np.argmin(ok)) - 1, 0)]
        advice = (f"sample at {needed:.3g} Hz or more (the 7-sample filter then resolves them, with a window of "
                  f"{7 / needed:.3g} s or less), or log qd and qdd")
    warnings.warn(IdentificationWarning(f"{head}, which biases the fit: {advice}"), stacklevel=4)


def _states(robot, q, qd, qdd, t, window):
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if q.shape[-1] != robot.dof:
        raise ValueError(f"q has shape {q.shape}; expected (N, {robot.dof})")
    if qd is None or qdd is None:
        if t is None:
            raise ValueError("give qd and qdd, or the times t to compute them from q")
        q_s, qd_s, qdd_s = differentiate(t, q, window)
        _rate_check(np.asarray(t, dtype=float), q, window)
        qd = qd_s if qd is None else qd
        qdd = qdd_s if qdd is None else qdd
    qd = np.atleast_2d(np.asarray(qd, dtype=float))
    qdd = np.atleast_2d(np.asarray(qdd, dtype=float))
    if qd.shape != q.shape or qdd.shape != q.shape:
        raise ValueError(f"q, qd, qdd must have the same shape, got {q.shape}, {qd.shape}, {qdd.shape}")
    return q, qd, qdd


_AS_NOISY = 1.6  # a degree-5 Savitzky-Golay second derivative over 1.6 times the samples of a degree-3 one
#                  has the same noise gain (3.5 to 4 times larger over the same samples)


def _filter_check(t, q, window, used, missing, fit, values, std, names, what):
    """Warn when rates computed from positions move the fit by more than its stated uncertainty.

    The Savitzky-Golay estimate of qd, qdd is biased where the motion curves faster than the window
    resolves (the bias of the second derivative grows as window^2 times the fourth derivative), and
    that bias is not in the standard deviations, which count torque noise only. The fit is repeated
    with the missing rates from a degree-5 filter, whose bias is of higher order, over 1.6 times the
    window, where its noise (which grows with the degree) is that of the degree-3 filter: where the
    two fits differ by more than 3 standard deviations, the filter (its bias, or the position noise it
    lets through), not the torque noise, limits the result. The warning then names a window, among 1/4 to 4
    times this one, that passes the same check, if one does. ``used``: the (qd, qdd) of the fit, whose
    result is ``values``; ``missing``: which of them came from positions; ``fit(qd, qdd)`` -> fitted
    values and their standard deviations, as ``values``, ``std`` and ``names``.
    """
    def rates(length, order):
        _, qd_f, qdd_f = differentiate(t, q, length * h, order=order)
        return (qd_f if missing[0] else used[0], qdd_f if missing[1] else used[1])

    def checking(length):  # the degree-5 filter as noisy as the degree-3 one of ``length`` samples
        return min(_window_samples(h, _AS_NOISY * length * h), len(t) - 1 + len(t) % 2)

    def shifts(length, low, low_std):
        return np.abs(fit(*rates(checking(length), 5))[0] - low) / np.where(low_std > 0, low_std, np.inf)

    h = float(np.mean(np.diff(t)))
    samples = _window_samples(h, window)
    ratio = shifts(samples, values, std)
    worst = [k for k in np.argsort(-ratio) if ratio[k] > 3][:3]
    if not worst:
        return
    listed = ", ".join(f"{names[k]} by {ratio[k] * std[k]:.3g} (std {std[k]:.2g})" for k in worst)
    advice = "log qd and qdd, or sample faster"
    trials = {}
    for factor in (0.25, 0.5, 2, 4):
        length = _window_samples(h, factor * samples * h)
        if length != samples and length <= len(t) and length not in trials:
            trials[length] = shifts(length, *fit(*rates(length, 3))).max()
    best = min(trials, key=trials.get, default=None)
    passing = best is not None and trials[best] <= 3
    if passing:
        w = f"{best * h:.6g}"
        advice += f", or use a window of {w} s ({best} samples: window={w}, --window {w}), which passes this check"
    else:
        advice += "; no window from 1/4 to 4 times this one passes this check"
    check = checking(samples)
    warning = IdentificationWarning(f"the rates computed from positions limit the {what}: a degree-5 filter over "
                                    f"{check} samples ({check * h:.3g} s; as noisy as the {samples}-sample degree-3 "
                                    f"filter used, with a smaller bias) moves {listed}; {advice}")
    warning.window = float(w) if passing else None
    warnings.warn(warning, stacklevel=3)


def _torques(tau, shape):
    tau = np.atleast_2d(np.asarray(tau, dtype=float))
    if tau.shape != shape:
        raise ValueError(f"tau has shape {tau.shape}; expected {shape}, one torque per joint and state")
    if not np.all(np.isfinite(tau)):
        raise ValueError("tau holds non-finite values")
    return tau


# ------------------------------------------------------------------------------------------------
# Least squares
# ------------------------------------------------------------------------------------------------

def _weighted_lstsq(W, y, n):
    """(x, std, covariance, sigma per joint, weighted W) for rows of W stacked state by state, n joints
    per state: OLS, then each joint's rows weighted by 1 / its residual's standard deviation."""
    rows, b = W.shape
    x, *_ = np.linalg.lstsq(W, y, rcond=None)
    r = (y - W @ x).reshape(-1, n)
    dof = max(rows - b, 1)
    sigma = np.sqrt((r ** 2).sum(axis=0) / max(dof / n, 1))
    scale = max(np.abs(y).max(), 1.0)
    floor = 1e-12 * scale
    if np.all(sigma > floor):
        w = np.tile(1.0 / sigma, rows // n)
        x, *_ = np.linalg.lstsq(W * w[:, None], y * w, rcond=None)
        Ww = W * w[:, None]
        r = (y - W @ x) * w
        s2 = (r ** 2).sum() / dof
    else:
        Ww = W
        r = y - W @ x
        s2 = (r ** 2).sum() / dof
    gram_inv = np.linalg.pinv(Ww.T @ Ww)
    cov = s2 * gram_inv
    std = np.sqrt(np.clip(np.diag(cov), 0, None))
    return x, std, cov, sigma, Ww


def _unexcited(W, names):
    """Names of the columns of W the data do not excite: combinations of the columns before them (rank),
    or with a variance inflation (W^T W)^-1_kk |W_k|^2 above POORLY_EXCITED."""
    keep = independent_columns(W, tol=1e-6)
    out = [name for j, name in enumerate(names) if j not in keep]
    if keep:
        Wk = W[:, keep]
        inflation = np.diag(np.linalg.pinv(Wk.T @ Wk)) * np.linalg.norm(Wk, axis=0) ** 2
        out += [names[j] for j, v in zip(keep, inflation) if v > POORLY_EXCITED]
    return out


@dataclass
class IdentificationResult:
    """What :func:`identify` found.

    ``names``: the base parameters (each named after the standard parameter it is built on, with
    ``R`` for regrouped: ``ZZ1R``); ``values`` and ``std`` (their standard deviations), SI units of
    the standard parameters; ``base`` the :class:`~spacedyn.numeric.regressor.BaseParameters` (the
    regrouping); ``condition_number`` of the stacked base regressor; ``residual_std`` per joint
    [N m or N]; ``unexcited``: base parameters the data do not excite; ``standard``: a full set of
    standard parameters reproducing ``values`` (the file's values moved least, or the consistent fit);
    ``consistent``: whether ``standard`` is physically consistent by construction.
    """

    names: list
    values: np.ndarray
    std: np.ndarray
    covariance: np.ndarray
    condition_number: float
    base: BaseParameters
    residual_std: np.ndarray
    unexcited: list
    standard: np.ndarray
    consistent: bool
    robot: object = field(repr=False, default=None)

    def table(self) -> str:
        """One line per base parameter: name, value, unit, standard deviation, relative [%]. Khalil's
        standard parameters: inertia about the link frame origin in {i} axes, first moments in {i}."""
        units = [parameter_unit(self.robot, name) if self.robot is not None else "" for name in self.names]
        lines = ["base parameters (inertia XX..ZZ about the link frame origin, first moments MX..MZ in link "
                 "frame {i})",
                 f"{'parameter':<12} {'value':>14} {'unit':<10} {'std':>12} {'rel. [%]':>8}"]
        for name, v, s, unit in zip(self.names, self.values, self.std, units):
            rel = 100 * s / abs(v) if v != 0 else float("inf")
            lines.append(f"{name:<12} {v:>14.6g} {unit:<10} {s:>12.3g} {rel:>8.3g}")
        lines.append(f"condition number {self.condition_number:.4g}")
        return "\n".join(lines)

    def unphysical_bodies(self) -> list:
        """The bodies whose ten standard parameters in ``standard`` no real body has (negative mass, or an
        inertia about the centre of mass that is not positive semi-definite or breaks the triangle
        inequality; pseudo-inertia not positive semi-definite, to round-off): link numbers counted from 1,
        and ``"payload"`` for a payload fitted separately. Empty for a consistent fit."""
        n = self.robot.dof
        bodies = list(range(1, n + 1)) + (["payload"] if self.base.payload else [])
        starts = [10 * (i - 1) for i in range(1, n + 1)] + ([len(self.standard) - 10] if self.base.payload else [])
        scale = max(float(np.abs(self.standard).max()), 1e-300)
        return [body for body, at in zip(bodies, starts)
                if not is_consistent(self.standard[at:at + 10], tol=1e-12 * scale)]

    def updated_robot(self):
        """The robot with the identified standard parameters (raises RobotFileError if they are unphysical;
        use ``consistent=True`` to make sure they are not). Without ``payload=True`` the robot's payload
        was fitted as part of link n, and the returned robot carries it there, with no separate payload."""
        return self.robot.from_standard_parameters(self.standard, friction=self.base.friction,
                                                   payload=self.base.payload)


def has_friction(robot) -> bool:
    """Whether the robot file gives any joint a non-zero viscous or Coulomb coefficient."""
    robot = robot.numeric()
    return any(float(link.viscous) != 0 or float(link.coulomb) != 0 for link in robot.chain().links)


def identify(robot, q, qd=None, qdd=None, tau=None, t=None, friction: bool | None = None, payload: bool = False,
             consistent: bool = False, window: float | None = None, regularization: float = 1e-6,
             base: BaseParameters | None = None, prior=None) -> IdentificationResult:
    """Identify the base inertial parameters of ``robot`` (and friction, a payload's ten) from torques.

    ``q`` (N, n) [rad or m], ``qd``, ``qdd`` as measured or, when None, computed from ``q`` and the
    times ``t`` (N,) [s] by :func:`differentiate` (Savitzky-Golay, ``window`` seconds); ``tau`` (N, n)
    [N m or N] measured. ``friction``: True fits viscous and Coulomb friction per joint with the inertial
    parameters; False holds it fixed at the file's values (their torques are subtracted from ``tau``
    before the fit, with an :class:`IdentificationWarning` saying so when the file has friction);
    None (the default) fits it when the file has friction (any coefficient non-zero); ``payload``: the
    payload's ten parameters in {T} separately from link n (they cannot be told apart from link n's
    with the arm's torques alone unless link n's are held known: use :func:`identify_payload`).
    ``consistent=True``: a physically consistent fit (see the module), whose base values are then
    those of the consistent standard parameters. Warns (:class:`IdentificationWarning`) naming the
    base parameters the data do not excite, and those that rates computed from positions move by more
    than 3 standard deviations (a degree-5 filter, as noisy, estimates the bias), with a
    ``window`` that passes that check where one from 1/4 to 4 times this one does. Returns an
    :class:`IdentificationResult`.

    ``prior``: the standard parameters (P,) (order of :func:`~spacedyn.parameter_names` with the same
    ``friction`` and ``payload``; SI units) that the fit starts from and falls back on where the data
    see nothing: the consistent fit starts there (raised just inside the constraints) and is pulled
    towards it by ``regularization``, and the ordinary fit's ``standard`` is the least move from it
    that reproduces the base values. None (the default): the robot file's values. A neutral guess
    that knows nothing of the arm, ``np.zeros(P)`` (every body massless), tests what the data alone
    can tell; the base values of the ordinary fit do not depend on it.
    """
    missing = (qd is None, qdd is None)
    q, qd, qdd = _states(robot, q, qd, qdd, t, window)
    if tau is None:
        raise ValueError("give the measured torques tau (N, n)")
    tau = _torques(tau, q.shape)
    n = robot.dof
    if friction is None:
        friction = base.friction if base is not None else has_friction(robot)
    held = not friction and has_friction(robot)
    if held:
        warnings.warn("friction held fixed at the robot file's values (their torques subtracted before the fit); "
                      "friction=True (--friction) fits it too", IdentificationWarning, stacklevel=2)

    def file_friction(qd_):
        """The file's friction torques [N m or N] when they are held fixed, else 0."""
        return friction_torques(robot, qd_) if held else 0.0

    base = base_parameters(robot, friction=friction, payload=payload, symbolic=False) if base is None else base
    P = parameter_count(robot, friction, payload)
    W_full = regressor(robot, q, qd, qdd, friction=friction, payload=payload).reshape(-1, P)
    W = base.regressor(W_full)
    y = (tau - file_friction(qd)).reshape(-1)
    names = [name + ("R" if _regrouped(base, k) else "") for k, name in enumerate(base.names)]
    x, std, cov, sigma, Ww = _weighted_lstsq(W, y, n)
    if any(missing):
        def fit(qd_, qdd_):
            Y = regressor(robot, q, qd_, qdd_, friction=friction, payload=payload).reshape(-1, P)
            return _weighted_lstsq(base.regressor(Y), (tau - file_friction(qd_)).reshape(-1), n)[:2]
        _filter_check(t, q, window, (qd, qdd), missing, fit, x, std, names, "identification")
    unexcited = _unexcited(W, names)
    if unexcited:
        warnings.warn(f"the data do not excite {', '.join(unexcited)}: not identifiable from this motion "
                      "(use a richer motion, e.g. spacedyn.excitation_trajectory)", IdentificationWarning,
                      stacklevel=2)
    prior = _prior(robot, friction, payload, prior)
    if consistent:
        weights = np.tile(1.0 / np.where(sigma > 0, sigma, 1.0), q.shape[0])
        standard = _consistent_fit(robot, W_full * weights[:, None], y * weights, prior, friction, payload,
                                   regularization)
        x = base(standard)
    else:
        standard = prior + np.linalg.pinv(base.K) @ (x - base(prior))
    residual = (y - W @ x).reshape(-1, n)
    return IdentificationResult(
        names=names, values=x, std=std, covariance=cov, condition_number=float(np.linalg.cond(W)), base=base,
        residual_std=np.sqrt((residual ** 2).mean(axis=0)), unexcited=unexcited, standard=standard,
        consistent=consistent, robot=robot)


def _prior(robot, friction, payload, prior):
    """The standard parameters the fit falls back on: ``prior`` checked, or the robot file's."""
    if prior is None:
        return standard_parameters(robot, friction=friction, payload=payload)
    count = parameter_count(robot, friction, payload)
    values = np.asarray(prior, dtype=float).reshape(-1)
    if values.size != count or not np.all(np.isfinite(values)):
        raise ValueError(f"prior must hold {count} finite standard parameters (the order of parameter_names(robot"
                         f"{', friction=True' if friction else ''}{', payload=True' if payload else ''})), "
                         f"got {values.size}{'' if np.all(np.isfinite(values)) else ' with a non-finite value'}")
    return values


def _regrouped(base, k):
    row = base.K[k]
    return int(np.count_nonzero(row)) > 1


# ------------------------------------------------------------------------------------------------
# Physically consistent fit (spacedyn.applications.consistent)
# ------------------------------------------------------------------------------------------------

def _consistent_fit(robot, W, y, prior, friction, payload, regularization):
    """Standard parameters minimising |W pi - y|^2 + (lam |pi - prior|)^2 with every body's pseudo-inertia
    positive semi-definite and friction >= 0 (:func:`spacedyn.applications.consistent.consistent_lstsq`, on the
    QR-reduced problem)."""
    n = robot.dof
    bodies = [10 * i for i in range(n)] + ([len(prior) - 10] if payload else [])
    nonnegative = np.arange(10 * n, 12 * n) if friction else ()
    R, z = _reduce(W, y)
    lam = regularization * max(float(np.linalg.norm(R, 2)), 1.0)
    return consistent_lstsq(R, z, prior, lam, bodies, nonnegative)


def _reduce(W, y):
    """(R, Q^T y) with W = Q R: the same least-squares problem in P rows instead of N n."""
    Q, R = np.linalg.qr(W, mode="reduced")
    return R, Q.T @ y


# ------------------------------------------------------------------------------------------------
# The payload alone
# ------------------------------------------------------------------------------------------------

@dataclass
class PayloadEstimate:
    """What :func:`identify_payload` found, in the tool frame {T} ({n} without a tool frame).

    ``mass`` [kg] and ``mass_std``; ``com`` (3,) [m] its centre of mass in {T}, ``com_std``;
    ``inertia`` (3, 3) [kg m^2] about the centre of mass, {T} axes, ``inertia_std`` (3, 3);
    ``parameters`` the ten standard ones in {T} (XXp, ..., Mp: inertia about the origin of {T}) with
    ``std`` and ``covariance``; ``condition_number`` of the payload's regressor; ``unexcited``: those
    of the ten the motion does not excite (then fixed at zero and reported with an infinite std).
    """

    mass: float
    mass_std: float
    com: np.ndarray
    com_std: np.ndarray
    inertia: np.ndarray
    inertia_std: np.ndarray
    parameters: np.ndarray
    std: np.ndarray
    covariance: np.ndarray
    condition_number: float
    unexcited: list
    robot: object = field(repr=False, default=None)

    def table(self) -> str:
        """The estimate with its standard deviations, one quantity a line."""
        c, cs, inertia, ist = self.com, self.com_std, self.inertia, self.inertia_std
        lines = [f"mass      {self.mass:.6g} +/- {self.mass_std:.3g} kg",
                 "com (T)   " + ", ".join(f"{c[k]:.6g} +/- {cs[k]:.3g}" for k in range(3)) + " m"]
        for (r, k), key in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), ("xx", "yy", "zz", "xy", "xz", "yz")):
            lines.append(f"I{key}       {inertia[r, k]:.6g} +/- {ist[r, k]:.3g} kg m^2 (about the com, {{T}} axes)")
        lines.append(f"condition number {self.condition_number:.4g}")
        if self.unexcited:
            lines.append(f"not excited: {', '.join(self.unexcited)}")
        return "\n".join(lines)

    def updated_robot(self):
        """The robot carrying the identified payload (RobotFileError if it is unphysical)."""
        return self.robot.with_payload(self.mass, com=self.com.tolist(), inertia=self.inertia.tolist())


def _body_quantities(p):
    from spacedyn.model.inertial import body_from_parameters

    mass, com, inertia = body_from_parameters(p, "payload")
    return np.concatenate([[mass], com, inertia[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]]])


def identify_payload(robot, motion, tau, consistent: bool = False, window: float | None = None) -> PayloadEstimate:
    """The payload's mass, centre of mass and inertia (tool frame {T}) from torques measured along
    ``motion``, the arm itself (and its friction) known from ``robot`` (any payload it has is replaced).

    ``motion``: a :class:`spacedyn.Motion` (or a tuple (q, qd, qdd), or (t, q) for positions only,
    differentiated as :func:`differentiate` does); ``tau`` (N, n) [N m or N] measured. The torques
    of the bare arm are subtracted and the payload's ten parameters fitted by weighted least squares;
    the standard deviations of mass, com and inertia come from the covariance through the linearised
    conversion. ``consistent=True`` keeps the result physical (see the module). Warns when the motion
    does not excite some of the ten (then they are left at zero), and when rates computed from
    positions move them by more than 3 standard deviations (naming a ``window`` that passes, as
    :func:`identify` does).
    """
    if hasattr(motion, "qdd"):
        q, qd, qdd = motion.q, motion.qd, motion.qdd
    elif len(motion) == 2:
        q, qd, qdd = _states(robot, motion[1], None, None, motion[0], window)
    else:
        q, qd, qdd = motion
    q, qd, qdd = _states(robot, q, qd, qdd, None, window)
    tau = _torques(tau, q.shape)
    n = robot.dof
    arm = robot.without_payload()
    from spacedyn.numeric.fixed import inverse_dynamics

    y = (tau - inverse_dynamics(arm, q, qd, qdd)).reshape(-1)
    W = regressor(arm, q, qd, qdd, payload=True)[..., -10:].reshape(-1, 10)
    names = parameter_names(arm, payload=True)[-10:]
    keep = independent_columns(W, tol=1e-6)
    x = np.zeros(10)
    std = np.full(10, np.inf)
    cov = np.full((10, 10), np.inf)
    xk, sk, ck, sigma, _ = _weighted_lstsq(W[:, keep], y, n)
    if not hasattr(motion, "qdd") and len(motion) == 2:  # rates from positions
        def fit(qd_, qdd_):
            y_ = (tau - inverse_dynamics(arm, q, qd_, qdd_)).reshape(-1)
            W_ = regressor(arm, q, qd_, qdd_, payload=True)[..., -10:].reshape(-1, 10)
            return _weighted_lstsq(W_[:, keep], y_, n)[:2]
        _filter_check(motion[0], q, window, (qd, qdd), (True, True), fit, xk, sk, [names[j] for j in keep],
                      "payload's parameters")
    unexcited = [names[j] for j in range(10) if j not in keep]
    unexcited += [name for name in _unexcited(W[:, keep], [names[j] for j in keep]) if name not in unexcited]
    if unexcited:
        warnings.warn(f"the motion does not excite the payload's {', '.join(unexcited)}", IdentificationWarning,
                      stacklevel=2)
    x[keep], std[keep] = xk, sk
    cov[np.ix_(keep, keep)] = ck
    if consistent:
        weights = np.tile(1.0 / np.where(sigma > 0, sigma, 1.0), q.shape[0])
        prior = np.zeros(10)
        prior[9] = max(x[9], 1e-3)
        x = _consistent_payload(W * weights[:, None], y * weights, prior)
    quantities = _body_quantities(x)
    qstd = np.full(10, np.inf)
    if x[9] > 0:  # linearised: a quantity that depends on a parameter the motion does not see has an infinite std
        jac = np.zeros((10, 10))
        for k in range(10):
            step = 1e-7 * max(abs(x[k]), 1e-3)
            dx = np.zeros(10)
            dx[k] = step
            jac[:, k] = (_body_quantities(x + dx) - _body_quantities(x - dx)) / (2 * step)
        jac[np.abs(jac) < 1e-9 * np.abs(jac).max()] = 0.0
        blind = [j for j in range(10) if j not in keep]
        seen = ~np.any(jac[:, blind] != 0, axis=1) if blind else np.ones(10, dtype=bool)
        jk = jac[:, keep]
        qstd = np.where(seen, np.sqrt(np.clip(np.diag(jk @ ck @ jk.T), 0, None)), np.inf)
    _warn_if_no_payload(robot, float(quantities[0]), float(qstd[0]))
    inertia = np.zeros((3, 3))
    inertia_std = np.zeros((3, 3))
    for value, s, (r, k) in zip(quantities[4:], qstd[4:], ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
        inertia[r, k] = inertia[k, r] = value
        inertia_std[r, k] = inertia_std[k, r] = s
    return PayloadEstimate(mass=float(quantities[0]), mass_std=float(qstd[0]), com=quantities[1:4],
                           com_std=qstd[1:4], inertia=inertia, inertia_std=inertia_std, parameters=x, std=std,
                           covariance=cov, condition_number=float(np.linalg.cond(W[:, keep])),
                           unexcited=unexcited, robot=robot)


#: a payload mass below this share of the arm's own mass, or within 3 standard deviations of 0, is no payload
NO_PAYLOAD_SHARE = 1e-4


def _warn_if_no_payload(robot, mass: float, mass_std: float) -> None:
    """Warn when the estimated mass [kg] cannot be told from zero: then the data show no payload (a log
    recorded without one?) and the centre of mass and inertia, divided by ~0, mean nothing."""
    arm = robot.without_payload().total_mass
    if abs(mass) <= max(3 * mass_std if np.isfinite(mass_std) else 0.0, NO_PAYLOAD_SHARE * arm):
        warnings.warn(f"the payload's mass cannot be told from zero ({mass:.3g} kg, std {mass_std:.2g} kg, against "
                      f"{arm:.4g} kg of arm): the data show no payload (recorded without one?), and its centre of "
                      "mass and inertia mean nothing", IdentificationWarning, stacklevel=3)


def _consistent_payload(W, y, prior):
    R, z = _reduce(W, y)
    return consistent_lstsq(R, z, prior, 1e-6 * max(float(np.linalg.norm(R, 2)), 1.0), [0])


# ------------------------------------------------------------------------------------------------
# Excitation trajectory
# ------------------------------------------------------------------------------------------------

def regressor_condition(robot, q, qd, qdd, friction: bool = False, payload: bool = False,
                        base: BaseParameters | None = None) -> float:
    """The condition number (2-norm) of the base regressor stacked over the states (N, n): the usual
    measure of how well a motion excites the parameters (small is good; Gautier and Khalil 1992)."""
    base = base_parameters(robot, friction=friction, payload=payload, symbolic=False) if base is None else base
    P = parameter_count(robot, friction, payload)
    W = base.regressor(regressor(robot, q, qd, qdd, friction=friction, payload=payload).reshape(-1, P))
    return float(np.linalg.cond(W))


class _Fourier:
    """q_i(t) = c_i + s_i sum_l (a_il sin(l w t) - b_il cos(l w t)) / (l w), w = 2 pi / period."""

    def __init__(self, period, a, b, offset, scale):
        self.w = 2 * np.pi / period
        self.a, self.b, self.offset, self.scale = a, b, offset, scale

    def raw(self, t):
        t = np.asarray(t, dtype=float)[:, None, None]
        L = self.a.shape[1]
        lw = self.w * np.arange(1, L + 1)[None, None, :]
        s, c = np.sin(lw * t), np.cos(lw * t)
        a, b = self.a[None], self.b[None]
        f = ((a * s - b * c) / lw).sum(-1)
        fd = (a * c + b * s).sum(-1)
        fdd = (lw * (-a * s + b * c)).sum(-1)
        return f, fd, fdd

    def __call__(self, t):
        f, fd, fdd = self.raw(t)
        return self.offset + self.scale * f, self.scale * fd, self.scale * fdd


def _at_rest(a, b):
    """Coefficients projected so that qd(0) = 0 (sum_l a_l = 0) and qdd(0) = 0 (sum_l l b_l = 0)."""
    L = a.shape[1]
    ones, ls = np.ones(L), np.arange(1, L + 1, dtype=float)
    a = a - np.outer(a @ ones, ones) / L
    b = b - np.outer(b @ ls, ls) / (ls @ ls)
    return a, b


def excitation_trajectory(robot, period: float = 10.0, harmonics: int = 5, samples: int = 200,
                          candidates: int = 20, iterations: int = 200, friction: bool = False,
                          payload: bool = False, margin: float = 0.9, seed=0):
    """A finite Fourier series motion (Swevers et al. 1997) for identifying ``robot``: per joint
    q_i(t) = c_i + s_i sum_{l=1..harmonics} (a_il sin(l w t) - b_il cos(l w t)) / (l w), w = 2 pi/period [s],
    periodic, at rest at t = 0 and t = period (qd = qdd = 0), its position range inside ``margin`` of the
    joint limits (or +/- pi rad, +/- 1 m), its rates and accelerations within ``margin`` of the velocity and
    acceleration limits, and its joint torques (the full dynamics, :func:`spacedyn.inverse_dynamics` at
    the ``samples`` + 1 returned times) within ``margin`` of the effort limits, where the file gives them:
    where the best motion's torques exceed one, every joint's amplitude is scaled down about the centre
    of its range until they hold (ValueError if gravity alone at the centre pose exceeds one). The
    coefficients minimise the condition number of the base regressor over ``samples`` points of a period
    (best of ``candidates`` random draws, then ``iterations`` of Nelder-Mead). Returns a
    :class:`spacedyn.Motion` (exact between samples via ``sample``) whose description gives the condition
    number and, for a robot with effort limits, says that its torques stay within them.
    """
    from scipy.optimize import minimize

    from spacedyn.applications.trajectory import motion_from_evaluator

    if period <= 0 or harmonics < 1 or samples < 2:
        raise ValueError("period must be > 0 s, harmonics >= 1 and samples >= 2")
    n = robot.dof
    rng = np.random.default_rng(seed)
    lower, upper = joint_range(robot)
    vmax = np.array([_limit_or_inf(robot, i, "velocity") for i in range(n)])
    amax = np.array([_limit_or_inf(robot, i, "acceleration") for i in range(n)])
    t = np.linspace(0.0, period, samples, endpoint=False)
    base = base_parameters(robot, friction=friction, payload=payload, symbolic=False)
    P = parameter_count(robot, friction, payload)

    def build(x):
        a, b = _at_rest(*x.reshape(2, n, harmonics))
        probe = _Fourier(period, a, b, np.zeros(n), np.ones(n))
        f, fd, fdd = probe.raw(t)
        span = np.ptp(f, axis=0)
        scale = margin * (upper - lower) / np.where(span > 0, span, 1.0)
        with np.errstate(divide="ignore"):
            scale = np.minimum(scale, np.where(np.isfinite(vmax), margin * vmax / np.abs(fd).max(0), np.inf))
            scale = np.minimum(scale, np.where(np.isfinite(amax), margin * amax / np.abs(fdd).max(0), np.inf))
        offset = 0.5 * (lower + upper) - scale * 0.5 * (f.max(0) + f.min(0))
        return _Fourier(period, a, b, offset, scale)

    def cost(x):
        q, qd, qdd = build(x)(t)
        W = base.regressor(regressor(robot, q, qd, qdd, friction=friction, payload=payload).reshape(-1, P))
        c = _fast_condition(W)
        return np.log(c) if np.isfinite(c) else 1e3

    draws = [rng.standard_normal(2 * n * harmonics) for _ in range(max(candidates, 1))]
    x0 = min(draws, key=cost)
    if iterations > 0:
        x0 = minimize(cost, x0, method="Nelder-Mead", options={"maxiter": iterations, "xatol": 1e-6,
                                                               "fatol": 1e-9}).x
    times = np.linspace(0.0, period, samples + 1)
    fourier = _within_efforts(robot, build(x0), times, margin)
    condition = regressor_condition(robot, *fourier(times), friction=friction, payload=payload, base=base)
    description = (f"finite Fourier series, {harmonics} harmonics, period {period:g} s, base regressor condition "
                   f"number {condition:.3g}")
    if any(limit_value(robot, i, "effort") is not None for i in range(n)):
        description += f", torques within {100 * margin:g} % of the effort limits"
    return motion_from_evaluator(times, fourier, description)


def _within_efforts(robot, fourier, times, margin):
    """``fourier`` with every joint's amplitude scaled by the largest common factor in (0, 1] (bisection) that
    keeps |tau| <= margin * effort at ``times`` [s], about the centre of each joint's range."""
    from spacedyn.numeric.fixed import inverse_dynamics

    effort = np.array([_limit_or_inf(robot, i, "effort") for i in range(robot.dof)])
    if not np.isfinite(effort).any():
        return fourier
    f = fourier.raw(times)[0]
    middle = 0.5 * (f.max(0) + f.min(0))
    centre = fourier.offset + fourier.scale * middle

    def scaled(c):
        return _Fourier(2 * np.pi / fourier.w, fourier.a, fourier.b, centre - c * fourier.scale * middle,
                        c * fourier.scale)

    def ratio(c):
        q, qd, qdd = scaled(c)(times)
        return float((np.abs(np.atleast_2d(inverse_dynamics(robot, q, qd, qdd))) / (margin * effort)).max())

    if ratio(1.0) <= 1.0:
        return fourier
    if ratio(0.0) > 1.0:
        q = centre
        j = int(np.argmax(np.abs(np.atleast_1d(inverse_dynamics(robot, q, 0 * q, 0 * q))) / effort))
        raise ValueError(f"excitation_trajectory: gravity alone at the centre of the joint ranges exceeds "
                         f"{100 * margin:g} % of joint {j + 1}'s effort limit ({effort[j]:.4g}); no excitation "
                         "about it stays within the efforts")
    low, high = 0.0, 1.0
    for _ in range(40):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if ratio(mid) <= 1.0 else (low, mid)
    return scaled(low)


def _fast_condition(W):
    """cond(W) from the eigenvalues of W^T W (6x faster than the SVD of a tall W); the SVD where
    squaring would lose the small singular values (cond above 1e6)."""
    e = np.linalg.eigvalsh(W.T @ W)
    if e[0] > 1e-12 * e[-1]:
        return float(np.sqrt(e[-1] / e[0]))
    return float(np.linalg.cond(W))


def _limit_or_inf(robot, i: int, key: str) -> float:
    value = limit_value(robot, i, key)
    return np.inf if value is None else value
