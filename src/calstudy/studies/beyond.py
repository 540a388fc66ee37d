"""Beyond the linear range: runs at growing amplitude, events and envelopes.

For one parameter point and one or several modes, the nonlinear equations
are integrated from the steady state perturbed along each mode with initial
amplitudes (``max |q(0)|``) from the linear range up to and past the two
thresholds where the slip models stop being smooth:

* a **sticking point enters a nip** when a roller's tangential velocity
  reaches the slip speed ``|slip_i| v`` (attribute ``slip_speeds``):
  the friction force then changes direction inside the nip and acts as a
  damper (Eq. (8)'s ``f_d``);
* the **rollers lift off** when the compression is lost: the gap at the
  narrowest point reaches the incoming thickness, ``h_min >= h1``, i.e. a
  compression loss of ``h1 - h0`` (attribute ``lift_off_compression``).

For each run the result reports the events (first time a sticking point is
inside each nip, first lift-off, fraction of time in contact) and the
envelope of the motion in windows (largest ``|q|`` per degree of freedom,
largest gap, modal amplitude, contact and sticking fractions), from which
the motion is classified: decay or growth at the linear rate, faster decay,
growth, or a bounded motion of constant size (a limit cycle, over the
simulated time). The smallest amplitude's growth rate is extracted
(:func:`calstudy.numerics.modal_fit.extract_mode`) and compared with the linear one.
Each run also records whether the model's premises (:mod:`calstudy.physics.premises`)
hold along it, the first time one fails and which fail (``premises_hold``,
``first_premise_failure_s``, ``failed_premises``; e.g. the stick-zone friction limit
crossed as the amplitude grows).

Integration: :func:`calstudy.studies.simulation.simulate`, fixed-step DOP853 with
``h = 1/(steps_per_period f_max)``: past the thresholds the forces are not
smooth (lift-off, friction switching), the integrator's order drops, and
convergence has to be shown by halving the step. Runs expected to lift off take
``impact_refinement`` (4) times smaller steps. The runs with the largest
amplitudes are repeated at half the step in the same batch (over half the
time) and the change of their envelopes is reported
(``envelope_step_change``).

Examples
--------
>>> from calstudy.physics.models import get_model
>>> model = get_model("two-roller")
>>> result = amplitude_study(model, model.parameters(), modes=[2], amplitude_ratios=[1e-3, 10.0], duration=0.06,
...                          steps_per_period=8, step_checks=0)
>>> ds = result.dataset
>>> ds["first_stick_time"].dims
('mode', 'amplitude', 'roller')
>>> bool(ds["first_stick_time"].sel(roller="lower").isel(mode=0, amplitude=1) < 0.05)
True
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import xarray as xr

import calstudy.data  # noqa: F401  (registers the ds.calstudy accessor)
from calstudy.data.schema import build_dataset, set_attributes, threshold_variable
from calstudy.numerics.eigen import Eigenanalysis, eigenanalysis
from calstudy.numerics.integrator import INTEGRATOR
from calstudy.numerics.linearization import linearize
from calstudy.numerics.modal_fit import extract_mode, fit_line, modal_coordinate
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.studies.progress import Progress
from calstudy.studies.simulation import COORDINATES, Run, modal_initial_state, premise_failures, roller_labels, simulate

__all__ = [
    "AMPLITUDE_RATIOS",
    "AmplitudeStudy",
    "amplitude_study",
    "classify_motion",
    "thresholds",
]

log = logging.getLogger(__name__)

#: Default initial amplitudes relative to ``h1 - h0``: linear, weakly nonlinear, past lift-off and sticking.
AMPLITUDE_RATIOS = (1e-4, 1e-2, 0.3, 1.0, 3.0, 10.0, 30.0)
#: Growth rates closer than this (relative, or absolute in 1/s for tiny ones) count as "the linear rate".
_LINEAR_RATE_TOLERANCE = 0.05


@dataclass(frozen=True)
class AmplitudeStudy:
    """Result of :func:`amplitude_study`.

    Attributes
    ----------
    dataset
        Events and envelopes, dimensions ``mode``, ``amplitude``, ``window``
        (and ``dof``, ``roller``).
    trajectories
        Every run's trajectory (shared format); ``variant`` is ``reference``
        or ``half-step`` (the step check).
    wall_time
        Seconds spent.
    """

    dataset: xr.Dataset
    trajectories: list[xr.Dataset]
    wall_time: float


def thresholds(model: NipModel, p: Parameters, eig: Eigenanalysis, mode: int) -> dict[str, float]:
    """Linear estimates of the initial amplitudes (``max |q(0)|``, m) at which the thresholds are reached.

    ``lift_off``: the compression loss ``Δh_min`` of the mode (``y`` for one
    roller, ``y1 + y2`` for two, to first order) reaches ``h1 - h0``;
    ``stick_<roller>``: the roller centre's velocity along the paper
    (``ω |x_i|``) reaches the slip speed ``|slip_i| v``. Modes without the
    relevant motion get ``inf``; the sticking models have no sticking threshold.
    """
    n = len(model.dofs)
    shape = eig.right[:n, mode]
    shape = shape / np.max(np.abs(np.real(eig.right[:n, mode])))
    omega = abs(complex(eig.eigenvalues[mode]))
    dofs = list(model.dofs)
    gap = float(p.h1 - p.h0)
    if n == 2:
        dh = abs(shape[dofs.index("y")])
        xs = [abs(shape[dofs.index("x")])]
    else:
        dh = abs(shape[dofs.index("y1")] + shape[dofs.index("y2")])
        xs = [abs(shape[dofs.index("x1")]), abs(shape[dofs.index("x2")])]
    out = {"lift_off": gap / dh if dh > 0 else math.inf}
    for label, key, x in zip(roller_labels(model), model.slip_keys, xs, strict=True):
        if not model.has_friction:
            out[f"stick_{label}"] = math.nan
            continue
        speed = abs(float(p[key])) * float(p.v)
        out[f"stick_{label}"] = speed / (omega * x) if x > 0 else math.inf
    return out


def classify_motion(
    size_ratio: float, linear_ratio: float, late: tuple[float, float], linear_rate: float, stick: bool, lift: bool
) -> str:
    """Words for what a run does, from its envelope and its events.

    Parameters
    ----------
    size_ratio
        Envelope in the last window over the first.
    linear_ratio
        The same for the linearised model, ``exp(σ Δt)``.
    late
        ``(rate, standard error)`` of the envelope's growth over the second
        half of the run.
    linear_rate
        ``σ`` of the linearised model.
    stick, lift
        Whether a sticking point entered a nip, whether the rollers lifted off.

    A size change beyond ±10 % of the linear one counts as a drop or a
    growth; a run without events and without such a change is "linear" (if
    the run is too short to resolve its late rate, the modal fit's growth
    rate is the evidence); the late rate agrees with another if they differ by at most
    ``3 se + 5 %`` of the linear rate (or 1e-3 1/s). Over a run much shorter
    than ``1/|σ|`` a slow decay cannot be told from a constant size; the words
    say only what is resolved.

    >>> words = classify_motion(0.5, 0.99, (-0.0124, 0.001), -0.0124, True, False)
    >>> words.split(", then ")[0]
    'falls short of the linear prediction (size ×0.5 over the run against ×0.99 linear)'
    >>> words.split(", then ")[1]
    'decays at the linear rate; a sticking point entered a nip'
    """
    floor = max(_LINEAR_RATE_TOLERANCE * abs(linear_rate), 1e-3)

    def same(ref: float) -> bool:
        return abs(late[0] - ref) <= 3.0 * late[1] + floor

    events = [w for w, flag in (("a sticking point entered a nip", stick), ("the rollers lifted off", lift)) if flag]
    verb = "decays" if linear_rate < 0 else "grows"
    relative = size_ratio / linear_ratio
    if not events and abs(relative - 1.0) <= 0.1 and (not math.isfinite(late[0]) or same(linear_rate)):
        return f"linear: {verb} at the linear rate"
    size = f"size ×{size_ratio:.3g} over the run against ×{linear_ratio:.3g} linear"
    if relative < 0.9:
        first = f"falls short of the linear prediction ({size})"
    elif relative > 1.1:
        first = f"exceeds the linear prediction ({size})"
    else:
        first = f"follows the linear prediction in size ({size})"
    if not math.isfinite(late[0]) or (same(linear_rate) and same(0.0) and linear_rate != 0.0):
        then = "stays bounded (over this run a decay at the linear rate and a constant size are not told apart)"
    elif same(linear_rate):
        then = f"{verb} at the linear rate"
    elif same(0.0):
        then = "keeps a constant size (bounded, limit-cycle-like over the run)"
    elif late[0] > 0:
        then = "grows"
    else:
        then = "decays faster than linear" if late[0] < linear_rate else "decays slower than linear"
    return f"{first}, then {then}" + ("; " + " and ".join(events) if events else "")


def _windows(t: np.ndarray, n_windows: int) -> list[np.ndarray]:
    edges = np.linspace(t[0], t[-1], n_windows + 1)
    idx = np.searchsorted(t, edges[1:-1])
    return np.split(np.arange(t.size), idx)


def _first(t: np.ndarray, flags: np.ndarray) -> float:
    return float(t[np.argmax(flags)]) if np.any(flags) else math.nan


def amplitude_study(
    model: NipModel,
    p: Parameters,
    modes: Sequence[int] | None = None,
    amplitude_ratios: Sequence[float] = AMPLITUDE_RATIOS,
    *,
    duration: float = 1.0,
    steps_per_period: float = 20.0,
    n_windows: int = 20,
    step_checks: int = 2,
    impact_refinement: int = 4,
    case: str = "nominal",
) -> AmplitudeStudy:
    """Simulate ``modes`` at initial amplitudes ``amplitude_ratios × (h1 - h0)``.

    Parameters
    ----------
    model, p
        Model and one parameter point.
    modes
        Modes to excite (default: the least stable one and the one that
        lifts off first, i.e. with the smallest ``thresholds()["lift_off"]``).
    amplitude_ratios
        Initial ``max |q|`` relative to ``h1 - h0``, increasing.
    duration
        Simulated time (s) of the runs that stay on the paper.
    steps_per_period
        Steps per period of the highest frequency of the linearised system.
    n_windows
        Envelope windows per run (fewer, NaN-padded, where fewer periods of
        the excited mode fit: a window spans at least one period).
    step_checks
        How many of the largest amplitudes per mode are repeated at half the
        step (over half the time) as a convergence check.
    impact_refinement
        Runs expected to lift off (initial amplitude above half the linear
        estimate :func:`thresholds`) bounce on the paper; the contact and the
        friction switching at landing make the forces non-smooth, the
        integrator converges only at low order there, and these runs take
        ``impact_refinement`` times smaller steps — over
        ``duration / impact_refinement``, since all runs of the batch take the
        same number of steps.
    case
        Name of the parameter point.
    """
    started = time.perf_counter()
    if p.shape:
        raise ValueError(f"p has shape {p.shape}: amplitude_study takes one parameter point")
    ratios = np.asarray(amplitude_ratios, dtype=float)
    if ratios.ndim != 1 or ratios.size == 0 or np.any(~np.isfinite(ratios)) or np.any(ratios <= 0):
        raise ValueError(f"amplitude_ratios = {amplitude_ratios!r} is not allowed: need finite values > 0")
    if np.any(np.diff(ratios) <= 0):
        raise ValueError(f"amplitude_ratios = {amplitude_ratios!r} is not allowed: must increase")
    if not (duration > 0 and math.isfinite(duration)):
        raise ValueError(f"duration = {duration!r} is not allowed: must be finite and > 0 (s)")
    eig = eigenanalysis(linearize(model, p))
    n = len(model.dofs)
    positive = np.arange(n)
    if modes is None:
        least_stable = int(positive[np.argmax(eig.growth_rate[:n])])
        lift = [thresholds(model, p, eig, j)["lift_off"] for j in positive]
        modes = sorted({least_stable, int(np.argmin(lift))})
    modes = [int(j) for j in modes]
    for j in modes:
        if not 0 <= j < n:
            raise ValueError(f"mode = {j} is not allowed: mode must be in 0..{n - 1} for {model.name}")
    gap = float(p.h1 - p.h0)
    amplitudes = ratios * gap
    f_max = float(np.max(np.abs(eig.eigenvalues))) / (2.0 * np.pi)
    h = 1.0 / (steps_per_period * f_max)
    n_steps = math.ceil(duration / h)
    runs: list[Run] = []
    for j in modes:
        lift = thresholds(model, p, eig, j)["lift_off"]
        steps = {float(a): h / impact_refinement if a >= 0.5 * lift else h for a in amplitudes}
        f_j = abs(float(eig.eigenvalues[j].imag)) / (2.0 * np.pi)
        for a in amplitudes:
            z0 = modal_initial_state(eig, j, a)
            runs.append(Run(case, p.as_floats(), z0, steps[float(a)], j, float(a), "reference", frequency_hz=f_j))
        for a in amplitudes[len(amplitudes) - min(step_checks, len(amplitudes)) :]:
            z0 = modal_initial_state(eig, j, a)
            runs.append(Run(case, p.as_floats(), z0, 0.5 * steps[float(a)], j, float(a), "half-step", frequency_hz=f_j))
    log.info("%s beyond-linear: %d runs, %d steps of %.3g s", model.name, len(runs), n_steps, h)
    trajectories = simulate(model, runs, n_steps, label=f"beyond {model.name}")
    for run, ds in zip(runs, trajectories, strict=True):
        set_attributes(ds, {"run_id": f"{model.name}__{case}__beyond__mode{run.mode}__A{run.amplitude / gap:g}__{run.variant}"})
    ref = {(r.mode, r.amplitude): ds for r, ds in zip(runs, trajectories, strict=True) if r.variant == "reference"}
    half = {(r.mode, r.amplitude): ds for r, ds in zip(runs, trajectories, strict=True) if r.variant == "half-step"}
    if n_windows < 4:
        raise ValueError(f"n_windows = {n_windows} is not allowed: need >= 4")
    dataset = _assemble(model, p, eig, modes, amplitudes, ref, half, n_windows, case)
    set_attributes(
        dataset,
        {
            "time_step": h,
            "time_step_impacting": h / impact_refinement,
            "steps": n_steps,
            "duration": n_steps * h,
            "integrator": INTEGRATOR,
            "steps_per_period_of_highest_mode": steps_per_period,
            "impact_refinement": impact_refinement,
        },
    )
    wall = time.perf_counter() - started
    set_attributes(dataset, {"wall_time_s": wall})
    log.info("%s beyond-linear done in %.1f s", model.name, wall)
    return AmplitudeStudy(dataset=dataset, trajectories=trajectories, wall_time=wall)


def _envelope(ds: xr.Dataset, eig: Eigenanalysis, mode: int, windows: list[np.ndarray]) -> dict[str, np.ndarray]:
    q = ds["q"].values
    t = ds["time"].values
    eta = np.abs(modal_coordinate(eig, mode, q, ds["qdot"].values))
    frac = ds["s_stick_fraction"].values
    inside = (frac > 0.0) & (frac < 1.0)
    contact = ds["in_contact"].values.astype(bool)
    gap = ds["h_min"].values
    return {
        "envelope": np.stack([np.max(np.abs(q[w]), axis=0) for w in windows]),
        "gap_max": np.array([np.max(gap[w]) for w in windows]),
        "modal_amplitude": np.array([np.max(eta[w]) for w in windows]) / eta[0],
        "contact_fraction": np.array([np.mean(contact[w]) for w in windows]),
        "stick_inside_fraction": np.stack([np.mean(inside[w], axis=0) for w in windows]),
        "window_time": np.array([0.5 * (t[w[0]] + t[w[-1]]) for w in windows]),
        "inside": inside,
        "contact": contact,
        "size": np.array([np.max(np.linalg.norm(q[w], axis=-1)) for w in windows]),
    }


def _rate(t: np.ndarray, size: np.ndarray) -> tuple[float, float]:
    if t.size < 5 or np.any(size <= 0):  # fit_line needs >= 5 samples for a line with an error
        return math.nan, math.nan
    fit = fit_line(t, np.log(size))
    return fit.slope, fit.slope_se


def _assemble(
    model: NipModel,
    p: Parameters,
    eig: Eigenanalysis,
    modes: list[int],
    amplitudes: np.ndarray,
    ref: dict,
    half: dict,
    n_windows: int,
    case: str,
) -> xr.Dataset:
    rollers = roller_labels(model)
    nm, na, nr, nd = len(modes), len(amplitudes), len(rollers), len(model.dofs)
    shape_w = (nm, na, n_windows)
    out = {
        "envelope": np.full((*shape_w, nd), np.nan),
        "gap_max": np.full(shape_w, np.nan),
        "modal_amplitude": np.full(shape_w, np.nan),
        "contact_fraction": np.full(shape_w, np.nan),
        "stick_inside_fraction": np.full((*shape_w, nr), np.nan),
        "first_stick_time": np.full((nm, na, nr), np.nan),
        "first_lift_off_time": np.full((nm, na), np.nan),
        "contact_fraction_total": np.full((nm, na), np.nan),
        "early_growth_rate": np.full((nm, na), np.nan),
        "early_growth_rate_se": np.full((nm, na), np.nan),
        "late_growth_rate": np.full((nm, na), np.nan),
        "late_growth_rate_se": np.full((nm, na), np.nan),
        "window_time": np.full(shape_w, np.nan),
        "time_step": np.full((nm, na), np.nan),
        "duration": np.full((nm, na), np.nan),
        "envelope_ratio": np.full((nm, na), np.nan),
        "growth_rate_fit": np.full((nm, na), np.nan),
        "growth_rate_fit_uncertainty": np.full((nm, na), np.nan),
        "envelope_step_change": np.full((nm, na), np.nan),
        "premises_hold": np.zeros((nm, na), dtype=np.int8),
        "first_premise_failure_s": np.full((nm, na), np.nan),
    }
    motion = np.full((nm, na), "", dtype=object)
    failed = np.full((nm, na), "", dtype=object)
    lin = np.array([float(eig.eigenvalues[j].real) for j in modes])
    freq = np.array([float(eig.eigenvalues[j].imag) / (2 * np.pi) for j in modes])
    thr = {k: np.array([thresholds(model, p, eig, j)[k] for j in modes]) for k in thresholds(model, p, eig, modes[0])}
    progress = Progress(f"beyond {model.name}", len(modes) * len(amplitudes), "amplitude runs analysed", logger=log)
    for im, j in enumerate(modes):
        for ia, a in enumerate(amplitudes):
            ds = ref[(j, float(a))]
            t = ds["time"].values
            # windows of at least one period of the excited mode
            periods = float(t[-1] - t[0]) * abs(float(eig.eigenvalues[j].imag)) / (2.0 * np.pi)
            used = max(2, min(n_windows, math.floor(periods)))
            windows = _windows(t, used)
            env = _envelope(ds, eig, j, windows)
            out["time_step"][im, ia] = ds.calstudy.attr("time_step")
            out["premises_hold"][im, ia], out["first_premise_failure_s"][im, ia], failed[im, ia] = premise_failures(ds)
            out["duration"][im, ia] = float(t[-1])
            for key in ("envelope", "gap_max", "modal_amplitude", "contact_fraction", "stick_inside_fraction", "window_time"):
                out[key][im, ia, :used] = env[key]
            for ir in range(nr):
                out["first_stick_time"][im, ia, ir] = _first(t, env["inside"][:, ir])
            out["first_lift_off_time"][im, ia] = _first(t, ~env["contact"])
            out["contact_fraction_total"][im, ia] = float(np.mean(env["contact"]))
            wt, size = env["window_time"], env["size"]
            mid = used // 2
            early = _rate(wt[: mid + 1], size[: mid + 1])
            late = _rate(wt[mid:], size[mid:])
            out["early_growth_rate"][im, ia], out["early_growth_rate_se"][im, ia] = early
            out["late_growth_rate"][im, ia], out["late_growth_rate_se"][im, ia] = late
            out["envelope_ratio"][im, ia] = float(size[-1] / size[0])
            try:
                fit = extract_mode(ds, eig, j)
                out["growth_rate_fit"][im, ia] = fit.growth_rate
                out["growth_rate_fit_uncertainty"][im, ia] = fit.growth_rate_uncertainty
            except ValueError as exc:  # e.g. a run that stops rotating in the mode
                log.info("mode %d amplitude %g: no modal fit (%s)", j, a, exc)
            if (j, float(a)) in half:
                hs = half[(j, float(a))]
                t_end = float(hs["time"].values[-1])
                q_ref = ds["q"].sel(time=slice(None, t_end * (1 + 1e-12))).values
                q_half = hs["q"].values[::2][: len(q_ref)]
                m = min(len(q_ref), len(q_half))
                scale = np.max(np.abs(q_ref[:m]), axis=0)
                change = np.abs(np.max(np.abs(q_half[:m]), axis=0) - scale) / np.where(scale > 0, scale, 1.0)
                out["envelope_step_change"][im, ia] = float(np.max(change))
            stick = bool(np.any(env["inside"]))
            lift = bool(np.any(~env["contact"]))
            linear_ratio = math.exp(lin[im] * float(wt[-1] - wt[0]))
            motion[im, ia] = classify_motion(float(size[-1] / size[0]), linear_ratio, late, lin[im], stick, lift)
            progress.step()
    data = dict(out)
    data["motion"] = motion.astype(str)
    data["failed_premises"] = failed.astype(str)
    data["growth_rate_linear"] = lin
    data["frequency_linear_hz"] = freq
    data.update({f"threshold_{key}": values for key, values in thr.items()})
    return build_dataset(
        "beyond",
        data,
        {
            "mode": np.array(modes, dtype=np.int32),
            "amplitude": amplitudes,
            "amplitude_ratio": amplitudes / float(p.h1 - p.h0),
            "window": np.arange(n_windows),
            "dof": list(model.dofs),
            "roller": rollers,
        },
        {
            "model": model.name,
            "case": case,
            "parameters": dict(sorted(p.as_floats().items())),
            "coordinates": COORDINATES,
            "lift_off_compression": float(p.h1 - p.h0),
            "slip_speeds": (
                {lab: abs(float(p[k])) * float(p.v) for lab, k in zip(rollers, model.slip_keys, strict=True)}
                if model.has_friction
                else {}
            ),
            "classification": (
                "envelope = largest |q| per window; growth rates of log(envelope) over the first and second half of each "
                f"run; two rates agree if they differ by <= 3 standard errors + {_LINEAR_RATE_TOLERANCE:g} |sigma_linear| "
                "(or 1e-3 1/s); 'linear' = no event and both agree with sigma_linear; 'constant size' = the late rate "
                "agrees with 0"
            ),
        },
        variables=[threshold_variable(key) for key in thr],
    )
