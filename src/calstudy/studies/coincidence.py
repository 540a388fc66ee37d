"""Coincident frequencies, Jordan blocks and secular growth in the single-roller models (Sec. 2, Sec. 4).

One idea: the test of the paper's argument about coincident frequencies — locating the
coincidence, measuring the Jordan block there and the secular growth it causes, and the study's
dataset of them (:func:`coincidence_dataset`).

The paper's argument after Eq. (11): the linearised single-roller equations (10) and (29),

``m ẍ + k_x x + k_12 y = 0``,   ``m ÿ + (k_y + k_by r sin α̂0) y = 0``,

have a one-sided (upper-triangular) stiffness matrix, so their eigenvalues are those of the
diagonal entries, ``±i ω_x`` with ``ω_x² = k_x/m`` and ``±i ω_y`` with
``ω_y² = (k_y + k_by r sin α̂0)/m``, and they are never unstable unless the two coincide:
``k_x = k_y + k_by r sin α̂0``. There the eigenvalue ``i ω`` is double with one eigenvector (a
Jordan block of the first-order system), and the solution grows secularly, like ``t e^{i ω t}``.
This module tests that argument on the production linearisation
(:func:`calstudy.numerics.linearization.linearize`, derivatives of the nonlinear nip forces) and
on the nonlinear equations of motion:

* :func:`locate_coincidence` finds ``k_x*`` (``k_y`` held) by Brent's method on the difference
  ``(S_xx - S_yy)/m`` of the squared uncoupled frequencies — with ``S_yx = 0`` these *are* the
  squared undamped frequencies, and the discriminant of the 2×2 undamped problem,
  ``((S_xx - S_yy)/m)² + 4 S_xy S_yx/m²``, vanishes with it (stored at the root as a check).
  The closed forms of Eqs. (10)–(11) and (29)–(30) (:mod:`calstudy.physics.closed_forms`) give
  ``k_x* = k_y + k_by r sin α̂0`` independently (the tests compare the two).
* :func:`jordan_study` evaluates the eigenvalue condition numbers ``κ`` and the angle between
  the two eigenvectors at relative detunings ``δ = k_x/k_x* - 1`` (the structured
  perturbation: the matrix stays triangular, the eigenvalues split linearly in ``δ``, so
  ``κ ~ |k_12| /(k_x* δ)``, exponent -1), and at a generic perturbation of the coupling,
  ``S_yx = -ε S_xy`` at ``δ = 0`` (the "small coupling by neglected effects": the double
  eigenvalue splits like ``√ε`` and ``κ ~ ε^(-1/2)``, Lidskii's exponent for a 2×2 Jordan
  block; with this sign the split is into a growing and a decaying oscillation,
  ``σ = √ε |S_xy| /(2 m ω*)`` to first order). At ``δ = 0`` it states the rank of
  ``P(λ*) = λ*² M + λ* D + S`` (``n - 1``: one eigenvector for a double root of
  ``det P``).
* With a sticking point in the nip (Eq. (8)) the nip adds the damping ``f_d`` to the xx
  entry. ``det P(λ) = (m λ² + f_d λ + k_x)(m λ² + S_yy)`` still factorises, so at
  ``k_x = S_yy`` the two eigenvalues differ (``σ_x = -f_d/(2m)``): no double eigenvalue, no
  Jordan block, ``κ`` stays bounded. :func:`jordan_study` measures and stores this.
* :func:`coincidence_dataset` also evaluates the model's premises
  (:mod:`calstudy.physics.premises`) at each coincidence point, the quasi-stationary nip judged
  at ``ω*``: whether the double eigenvalue lies inside the valid domain.
* :func:`secular_growth` starts a nonlinear simulation (the verified fixed-step DOP853 route of
  :mod:`calstudy.studies.simulation`) at the coincidence with ``q(0) = (0, A)``,
  ``q̇(0) = 0``, and compares the envelope of ``x(t)`` with the linear prediction for the
  same initial state: the matrix exponential of the first-order system and the Jordan-chain
  solution ``x(t) = -(S_xy A /(2 m ω*)) t sin ω* t`` (resonant forcing of the x equation by
  ``y = A cos ω* t``), whose envelope grows linearly with slope ``|S_xy| A /(2 m ω*)``.

Examples
--------
>>> from calstudy.physics.models import get_model
>>> model = get_model("single-stick")
>>> c = locate_coincidence(model, model.parameters())
>>> bool(abs(c.discriminant) < 1e-9 * c.frequency_rad_s ** 4)
True
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import xarray as xr
from scipy.optimize import brentq

from calstudy.data.schema import build_dataset
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import LinearSystem, linearize
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.physics.premises import applicable_premises, premises
from calstudy.studies.simulation import COORDINATES, Run, modal_time_step, simulate

__all__ = [
    "COINCIDENCE_MODELS",
    "Coincidence",
    "coincidence_dataset",
    "envelope",
    "fit_power_law",
    "jordan_chain_slope",
    "jordan_study",
    "locate_coincidence",
    "perturbed_system",
    "secular_growth",
    "secular_slope",
]

#: The models with the triangular 2×2 stiffness of Eqs. (8), (10), (29).
COINCIDENCE_MODELS = ("single-slip", "single-stick")
#: Relative tolerance of the singular values of ``P(λ*)`` counted as zero (rank).
RANK_TOLERANCE = 1e-8


@dataclass(frozen=True)
class Coincidence:
    """The coincidence ``S_xx = S_yy`` of one model at one parameter point.

    Attributes
    ----------
    kx
        ``k_x*`` (N/m) where the squared uncoupled frequencies coincide (``k_y`` held).
    ky
        The bearing stiffness ``k_y`` held (N/m).
    nip_stiffness
        ``S_yy - k_y`` from the linearisation (N/m): ``k_by r sin α̂0`` of Eqs. (8), (10), (29).
    coupling
        ``S_xy`` at the root (N/m): ``k_by r f_k`` (Eqs. (9b), (11)) or ``k_bx r f_k3`` (Eq. (30)).
    lower_coupling
        ``S_yx`` at the root (N/m): zero in the paper (one-sided coupling).
    nip_damping
        ``D_xx - d_x`` at the root (N s/m): ``f_d`` of Eq. (8), zero without a sticking point.
    frequency_rad_s
        ``ω* = √(S_yy/m)`` (rad/s).
    discriminant
        ``((S_xx - S_yy)/m)² + 4 S_xy S_yx/m²`` at the root (1/s⁴).
    iterations
        Brent iterations.
    system
        The linear system at the root.
    """

    kx: float
    ky: float
    nip_stiffness: float
    coupling: float
    lower_coupling: float
    nip_damping: float
    frequency_rad_s: float
    discriminant: float
    iterations: int
    system: LinearSystem

    @property
    def frequency_hz(self) -> float:
        """``ω*/2π`` (Hz)."""
        return self.frequency_rad_s / (2.0 * math.pi)

    @property
    def stiffness_ratio(self) -> float:
        """``k_x*/k_y``."""
        return self.kx / self.ky

    @property
    def jordan_block(self) -> bool:
        """True without nip damping: the double eigenvalue ``i ω*`` has one eigenvector."""
        return self.nip_damping == 0.0 and float(self.system.D[0, 0]) == 0.0


def _check_model(model: NipModel) -> None:
    if model.name not in COINCIDENCE_MODELS:
        raise ValueError(
            f"model = {model.name!r} is not allowed: the coincidence study needs one of {', '.join(COINCIDENCE_MODELS)}"
        )


def locate_coincidence(model: NipModel, p: Parameters, *, xtol: float = 1e-13) -> Coincidence:
    """``k_x*`` where ``S_xx = S_yy`` (``k_y`` and every other parameter held), by Brent's method.

    Parameters
    ----------
    model
        ``single-slip`` or ``single-stick``.
    p
        The parameter point (its ``kx`` is replaced).
    xtol
        Relative tolerance on ``k_x*``.

    Raises
    ------
    ValueError
        For another model, a batch of points, or no sign change in the bracket.
    """
    _check_model(model)
    if p.shape:
        raise ValueError(f"p has shape {p.shape}: locate_coincidence needs a single parameter point")
    base = p.as_floats()
    m = base["m"]

    def system(kx: float) -> LinearSystem:
        return linearize(model, model.parameters({**base, "kx": kx}))

    def difference(kx: float) -> float:
        s = system(kx).stiffness
        return float(s[0, 0] - s[1, 1]) / m

    s_yy = float(system(base["kx"]).stiffness[1, 1])
    lo, hi = 0.5 * s_yy, 2.0 * s_yy
    if difference(lo) * difference(hi) >= 0.0:
        raise ValueError(f"kx: no coincidence S_xx = S_yy between {lo:g} and {hi:g} N/m for {model.name}")
    kx, info = brentq(difference, lo, hi, xtol=xtol * s_yy, rtol=4 * np.finfo(float).eps, full_output=True)
    sys = system(kx)
    s = sys.stiffness
    disc = ((s[0, 0] - s[1, 1]) / m) ** 2 + 4.0 * s[0, 1] * s[1, 0] / m**2
    return Coincidence(
        kx=float(kx),
        ky=base["ky"],
        nip_stiffness=float(s[1, 1] - base["ky"]),
        coupling=float(s[0, 1]),
        lower_coupling=float(s[1, 0]),
        nip_damping=float(sys.D[0, 0] - base["dx"]),
        frequency_rad_s=math.sqrt(float(s[1, 1]) / m),
        discriminant=float(disc),
        iterations=int(info.iterations),
        system=sys,
    )


def perturbed_system(system: LinearSystem, lower_coupling: float) -> LinearSystem:
    """``system`` with the stiffness entry ``S_yx`` set to ``lower_coupling`` (N/m) — a generic coupling."""
    s = np.array(system.stiffness, dtype=float)
    s[..., 1, 0] = lower_coupling
    st = np.swapaxes(s, -1, -2)
    return dataclasses.replace(system, K=0.5 * (s + st), N=0.5 * (s - st))


def _pair(system: LinearSystem, omega: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The two eigenvalues with ``Im λ >= 0`` nearest ``i ω``, their condition numbers and right eigenvectors."""
    eig = eigenanalysis(system)
    lam = eig.eigenvalues
    upper = np.flatnonzero(lam.imag >= 0.0)
    # an overdamped x mode (sticking point) has a real pair: take its slower member
    order = upper[np.argsort(np.abs(lam[upper] - 1j * omega))][:2]
    return lam[order], eig.condition[order], eig.right[:, order]


def _angle(x1: np.ndarray, x2: np.ndarray) -> float:
    c = abs(np.vdot(x1, x2)) / (np.linalg.norm(x1) * np.linalg.norm(x2))
    return float(np.arccos(min(1.0, c)))


def fit_power_law(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Least-squares ``log y = a + b log x``; returns ``(b, e^a)`` (NaN if fewer than two finite points)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return float("nan"), float("nan")
    b, a = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
    return float(b), float(np.exp(a))


def jordan_study(
    model: NipModel, p: Parameters, c: Coincidence, detunings: Sequence[float], perturbations: Sequence[float]
) -> dict[str, Any]:
    """Condition numbers, eigenvector angles and splits near the coincidence ``c``.

    Parameters
    ----------
    model, p
        Model and parameter point of ``c``.
    detunings
        Relative detunings ``δ > 0``: ``k_x = k_x* (1 + δ)``.
    perturbations
        ``ε > 0``: ``S_yx = -ε S_xy`` at ``δ = 0`` (a generic coupling of the destabilising sign).

    Returns
    -------
    dict
        Arrays over ``detunings`` (``condition_number``, ``eigenvector_angle``,
        ``eigenvalue_separation``) and over ``perturbations`` (``perturbed_condition_number``,
        ``perturbed_growth_rate``, ``perturbed_separation``), the fitted exponents and the rank
        of ``P(λ*)`` at the root.
    """
    base = p.as_floats()
    det = np.asarray(detunings, dtype=float)
    eps = np.asarray(perturbations, dtype=float)
    if np.any(det <= 0) or np.any(eps <= 0):
        raise ValueError("detunings and perturbations must be > 0 (relative distances to the coincidence)")
    kappa, angle, sep = (np.empty(det.size) for _ in range(3))
    for i, d in enumerate(det):
        sys = linearize(model, model.parameters({**base, "kx": c.kx * (1.0 + d)}))
        lam, k, right = _pair(sys, c.frequency_rad_s)
        kappa[i], angle[i], sep[i] = float(np.max(k)), _angle(right[:, 0], right[:, 1]), float(abs(lam[0] - lam[1]))
    p_kappa, p_sigma, p_sep = (np.empty(eps.size) for _ in range(3))
    for i, e in enumerate(eps):
        lam, k, _ = _pair(perturbed_system(c.system, -e * c.coupling), c.frequency_rad_s)
        p_kappa[i], p_sigma[i], p_sep[i] = float(np.max(k)), float(np.max(lam.real)), float(abs(lam[0] - lam[1]))
    # rank of P(λ*) = λ*² M + λ* D + S at the root, λ* = i ω*
    lam_star = 1j * c.frequency_rad_s
    sysr = c.system
    pencil = lam_star**2 * sysr.M + lam_star * sysr.D + sysr.stiffness
    sv = scipy.linalg.svdvals(pencil)
    rank = int(np.sum(sv > RANK_TOLERANCE * np.linalg.norm(sysr.stiffness, 2)))
    lam0, k0, _ = _pair(sysr, c.frequency_rad_s)
    return {
        "condition_number": kappa,
        "eigenvector_angle": angle,
        "eigenvalue_separation": sep,
        "condition_exponent": fit_power_law(det, kappa)[0],
        "angle_exponent": fit_power_law(det, angle)[0],
        "separation_exponent": fit_power_law(det, sep)[0],
        "perturbed_condition_number": p_kappa,
        "perturbed_growth_rate": p_sigma,
        "perturbed_separation": p_sep,
        "perturbed_condition_exponent": fit_power_law(eps, p_kappa)[0],
        "perturbed_growth_exponent": fit_power_law(eps, p_sigma)[0],
        "perturbed_growth_first_order": np.sqrt(eps) * abs(c.coupling) / (2.0 * float(sysr.M[0, 0]) * c.frequency_rad_s),
        "pencil_singular_values": sv / np.linalg.norm(sysr.stiffness, 2),
        "pencil_rank": rank,
        "root_condition_number": float(np.max(k0)),
        "root_separation": float(abs(lam0[0] - lam0[1])),
    }


def jordan_chain_slope(c: Coincidence, amplitude: float) -> float:
    """Envelope slope ``|S_xy| A /(2 m ω*)`` (m/s) of ``x(t)`` for ``q(0) = (0, A)``, ``q̇(0) = 0`` (no nip damping)."""
    return abs(c.coupling) * amplitude / (2.0 * float(c.system.M[0, 0]) * c.frequency_rad_s)


def envelope(t: np.ndarray, x: np.ndarray, omega: float, periods_per_window: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude of ``x`` at ``omega`` in consecutive whole-period windows: ``(window centres, amplitudes)``.

    In each window ``x ≈ a cos ω t + b sin ω t + (c cos ω t + d sin ω t)(t - t_c)`` by least
    squares; the amplitude is ``√(a² + b²)`` (the envelope at the window centre ``t_c``).
    """
    t, x = np.asarray(t, float), np.asarray(x, float)
    period = 2.0 * math.pi / omega * periods_per_window
    n_win = int((t[-1] - t[0]) // period)
    centres, amps = [], []
    for k in range(n_win):
        sel = (t >= t[0] + k * period) & (t < t[0] + (k + 1) * period)
        if sel.sum() < 6:
            continue
        tc = float(np.mean(t[sel]))
        ts = t[sel] - tc
        cs, sn = np.cos(omega * t[sel]), np.sin(omega * t[sel])
        basis = np.stack([cs, sn, cs * ts, sn * ts], axis=1)
        coef = np.linalg.lstsq(basis, x[sel], rcond=None)[0]
        centres.append(tc)
        amps.append(math.hypot(coef[0], coef[1]))
    return np.array(centres), np.array(amps)


def secular_slope(t: np.ndarray, x: np.ndarray, omega: float) -> tuple[float, float]:
    """Secular slope of ``x(t)``: least squares ``x ≈ (a + b t) cos ω t + (c + d t) sin ω t`` over the whole run.

    Returns ``(√(b² + d²), rms residual / max |x|)``.
    """
    t, x = np.asarray(t, float), np.asarray(x, float)
    cs, sn = np.cos(omega * t), np.sin(omega * t)
    basis = np.stack([cs, sn, t * cs, t * sn], axis=1)
    coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
    resid = x - basis @ coef
    scale = float(np.max(np.abs(x))) or 1.0
    return float(math.hypot(coef[2], coef[3])), float(np.sqrt(np.mean(resid**2)) / scale)


def secular_growth(
    model: NipModel, c: Coincidence, *, amplitude: float, periods: int, steps_per_period: float = 20.0
) -> dict[str, Any]:
    """Nonlinear run from ``q(0) = (0, amplitude)``, ``q̇(0) = 0`` at the coincidence, and its linear prediction.

    The run takes ``periods`` periods of ``ω*`` with the step of
    :func:`calstudy.studies.simulation.modal_time_step`; the linear prediction is
    ``exp(B⁻¹ A t) z0`` of the first-order system at the same point (and, without nip damping,
    the Jordan-chain slope :func:`jordan_chain_slope`).
    """
    sys = c.system
    p = sys.parameters
    eig = eigenanalysis(sys)
    mode = int(np.argmin(np.abs(eig.eigenvalues[: len(sys.dofs)] - 1j * c.frequency_rad_s)))
    h = modal_time_step(eig, mode, steps_per_period)
    n_steps = math.ceil(periods * 2.0 * math.pi / (c.frequency_rad_s * h))
    z0 = np.array([0.0, amplitude, 0.0, 0.0])
    (traj,) = simulate(
        model, [Run(case="coincidence", parameters=p.as_floats(), z0=z0, time_step=h, amplitude=amplitude)], n_steps
    )
    t = traj["time"].values
    x_nl = traj["q"].values[:, 0]
    a, b = sys.first_order()
    generator = np.linalg.solve(b, a)
    step = scipy.linalg.expm(generator * h)
    z = np.empty((t.size, 4))
    z[0] = z0
    for i in range(1, t.size):
        z[i] = step @ z[i - 1]
    x_lin = z[:, 0]
    slope_nl, res_nl = secular_slope(t, x_nl, c.frequency_rad_s)
    slope_lin, res_lin = secular_slope(t, x_lin, c.frequency_rad_s)
    jordan = jordan_chain_slope(c, amplitude) if c.jordan_block else float("nan")
    return {
        "time": t,
        "x_nonlinear": x_nl,
        "x_linear": x_lin,
        "y_nonlinear": traj["q"].values[:, 1],
        "time_step": h,
        "slope_nonlinear": slope_nl,
        "slope_linear": slope_lin,
        "slope_jordan": jordan,
        "residual_nonlinear": res_nl,
        "residual_linear": res_lin,
    }


def coincidence_dataset(
    model: NipModel,
    cases: Mapping[str, Mapping[str, float]],
    *,
    detunings: Sequence[float],
    perturbations: Sequence[float],
    amplitude_ratio: float,
    periods: int,
) -> xr.Dataset:
    """The coincidence study of one model over its named cases (regimes): dataset kind ``coincidence``.

    Parameters
    ----------
    model
        ``single-slip`` or ``single-stick``.
    cases
        Case name -> parameter overrides (e.g. ``{"driven": {"slip": -0.01}}``).
    detunings, perturbations
        See :func:`jordan_study`.
    amplitude_ratio
        Initial ``y(0)`` of the secular-growth run over the compression ``h1 - h0``.
    periods
        Length of the secular-growth run in periods of ``ω*``.
    """
    _check_model(model)
    if not cases:
        raise ValueError("cases: give at least one case (name -> parameter overrides)")
    if not (math.isfinite(amplitude_ratio) and amplitude_ratio > 0):
        raise ValueError(f"amplitude_ratio = {amplitude_ratio!r} is not allowed: it must be > 0")
    if int(periods) < 2:
        raise ValueError(f"periods = {periods!r} is not allowed: at least 2 periods")
    names = list(cases)
    rows: dict[str, list[Any]] = {}
    runs = []
    margins = []
    names_p = applicable_premises(model)
    regimes = {}
    points = {}
    for name in names:
        p = model.parameters(dict(cases[name]))
        regimes[name] = "; ".join(model.regime(p).values())
        c = locate_coincidence(model, p)
        points[name] = c.system.parameters.as_floats()
        # the premises at the coincidence point, the quasi-stationary one judged at ω*
        checks = premises(model, c.system.parameters, frequencies_hz=np.array([c.frequency_hz, c.frequency_hz]))
        margins.append([float(checks[k].margin) for k in names_p])
        j = jordan_study(model, p, c, detunings, perturbations)
        amp = amplitude_ratio * float(p.h1 - p.h0)
        s = secular_growth(model, c, amplitude=amp, periods=int(periods))
        runs.append(s)
        scalars = {
            "kx_coincident": c.kx,
            "ky": c.ky,
            "nip_stiffness": c.nip_stiffness,
            "coupling_stiffness": c.coupling,
            "lower_coupling_stiffness": c.lower_coupling,
            "nip_damping": c.nip_damping,
            "stiffness_ratio": c.stiffness_ratio,
            "coincidence_frequency_hz": c.frequency_hz,
            "discriminant": c.discriminant,
            "brent_iterations": c.iterations,
            "jordan_block": int(c.jordan_block),
            "condition_exponent": j["condition_exponent"],
            "angle_exponent": j["angle_exponent"],
            "separation_exponent": j["separation_exponent"],
            "perturbed_condition_exponent": j["perturbed_condition_exponent"],
            "perturbed_growth_exponent": j["perturbed_growth_exponent"],
            "pencil_rank": j["pencil_rank"],
            "pencil_singular_value_min": float(np.min(j["pencil_singular_values"])),
            "pencil_singular_value_max": float(np.max(j["pencil_singular_values"])),
            "root_condition_number": j["root_condition_number"],
            "root_separation": j["root_separation"],
            "initial_amplitude": amp,
            "secular_time_step": s["time_step"],
            "secular_slope_nonlinear": s["slope_nonlinear"],
            "secular_slope_linear": s["slope_linear"],
            "secular_slope_jordan": s["slope_jordan"],
            "secular_fit_residual": s["residual_nonlinear"],
        }
        for key, value in scalars.items():
            rows.setdefault(key, []).append(value)
        for key in ("condition_number", "eigenvector_angle", "eigenvalue_separation"):
            rows.setdefault(key, []).append(j[key])
        for key in (
            "perturbed_condition_number",
            "perturbed_growth_rate",
            "perturbed_separation",
            "perturbed_growth_first_order",
        ):
            rows.setdefault(key, []).append(j[key])
    data: dict[str, Any] = {k: np.array(v) for k, v in rows.items()}
    data["premise_margin"] = np.array(margins)
    data["valid"] = (np.min(data["premise_margin"], axis=1) > 0.0).astype(np.int8)
    for k in ("jordan_block", "pencil_rank", "brent_iterations"):
        data[k] = data[k].astype(np.int32)
    # relative error of the secular slope, where there is secular growth (a Jordan block)
    rel = (data["secular_slope_nonlinear"] - data["secular_slope_linear"]) / data["secular_slope_linear"]
    data["secular_slope_relative_error"] = np.where(data["jordan_block"] == 1, rel, np.nan)
    n_t = min(r["time"].size for r in runs)
    for key, src in (
        ("secular_time", "time"),
        ("x_nonlinear", "x_nonlinear"),
        ("x_linear", "x_linear"),
        ("y_nonlinear", "y_nonlinear"),
    ):
        data[key] = np.stack([r[src][:n_t] for r in runs])
    coords = {
        "case": names,
        "detuning": np.asarray(detunings, float),
        "perturbation": np.asarray(perturbations, float),
        "sample": np.arange(n_t),
        "premise": list(names_p),
    }
    attrs = {
        "model": model.name,
        "title": model.title,
        "regime": regimes,
        "case_parameters": points,
        "periods": int(periods),
        "amplitude_ratio": float(amplitude_ratio),
        "coordinates": COORDINATES,
    }
    return build_dataset("coincidence", data, coords, attrs)
