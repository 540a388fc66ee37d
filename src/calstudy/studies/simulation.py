"""Simulation runs: where a nonlinear run starts, with which step, and its trajectory dataset.

A :class:`Run` is one simulation (parameter point, initial state, step); :func:`modal_run`
starts one along a mode of the linearised system, :func:`simulate` integrates any set of runs
together in one batch with :func:`calstudy.numerics.integrator.integrate_fixed_step` (the
method, its tableau and its error analysis live there) and returns one trajectory dataset per
run (:func:`trajectory_dataset`).

Each run's step is tied to its excited mode and capped by the highest
frequency of the linearised system: ``h = min(1/(20 f_mode), θ_max/ω_max)`` with
``θ_max =`` :data:`calstudy.numerics.integrator.STABILITY_THETA`
(:func:`modal_time_step`). The cap keeps every other mode inside DOP853's stability
interval; modes not excited are resolved less finely in a low-mode run, which does not
matter: the initial state carries none of them, and the extraction projects them out
exactly. The bias this step leaves in a growth rate is bounded in ``docs/numerics.md`` and
measured anyway by the verification, by halving the step
(:mod:`calstudy.studies.verification`).

The stored trajectory is every ``store_every``-th step (the verification runs
store every step: ≥ 20 samples per period of the excited mode, the highest
frequency they resolve).

Each trajectory carries the model's premises (:mod:`calstudy.physics.premises`) at the
state ``q, q̇`` of every stored time, ``premise_margin`` (dims ``time, premise``; the
quasi-stationary premise judged with the excited mode's linear frequency, else the
highest undamped bearing frequency); :func:`premise_failures` condenses them into
whether every premise holds over the run, the first time one fails and which fail
(e.g. the stick-zone friction limit crossed as the amplitude grows).

Examples
--------
>>> from calstudy.physics.models import get_model
>>> from calstudy.numerics.linearization import linearize
>>> from calstudy.numerics.eigen import eigenanalysis
>>> model = get_model("single-slip")
>>> p = model.parameters(dx=400.0, dy=400.0)
>>> eig = eigenanalysis(linearize(model, p))
>>> run = modal_run(model, p, eig, mode=0, amplitude=1e-9, case="demo")
>>> (ds,) = simulate(model, [run], n_steps=40)
>>> ds["q"].dims, ds.attrs["mode"]
(('time', 'dof'), 0)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from calstudy.data.schema import build_dataset
from calstudy.numerics.eigen import Eigenanalysis
from calstudy.numerics.integrator import INTEGRATOR, STABILITY_THETA, EquationsOfMotion, integrate_fixed_step
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.studies.sweep_points import premise_margins

__all__ = [
    "COORDINATES",
    "STEPS_PER_PERIOD",
    "Run",
    "modal_initial_state",
    "modal_run",
    "modal_time_step",
    "premise_failures",
    "roller_labels",
    "simulate",
    "trajectory_dataset",
]

#: Default steps per period of the excited mode.
STEPS_PER_PERIOD = 20
#: The trajectory dataset's ``coordinates`` attribute (shared data format).
COORDINATES = (
    "x along the paper's travel; y of each roller measured away from the paper; displacements from the prestressed steady state"
)


@dataclass(frozen=True)
class Run:
    """One simulation: where it starts, at which parameters, with which step.

    Attributes
    ----------
    case
        Name of the parameter point (e.g. ``"nominal"``, ``"kby_scale=2"``).
    parameters
        The full parameter point, as plain floats.
    z0
        Initial state ``[q, q̇]`` relative to the steady state, shape ``(2n,)``.
    time_step
        Step ``h`` (s).
    mode
        Mode excited (index into the eigenvalues with ``Im λ >= 0``), or -1.
    amplitude
        ``max |q(0)|`` (m).
    variant
        Free label (the verification uses ``reference``, ``half-amplitude``, ``half-step``).
    extra
        Further dataset attributes of the trajectory.
    frequency_hz
        Linear frequency of the excited mode (Hz), for the quasi-stationary premise along
        the run; NaN: the premise uses the highest undamped bearing frequency.
    """

    case: str
    parameters: Mapping[str, float]
    z0: np.ndarray
    time_step: float
    mode: int = -1
    amplitude: float = float("nan")
    variant: str = "reference"
    extra: Mapping[str, Any] = field(default_factory=dict)
    frequency_hz: float = float("nan")


def modal_initial_state(eig: Eigenanalysis, mode: int, amplitude: float) -> np.ndarray:
    """Steady state plus ``Re x_j`` scaled so that ``max |q| = amplitude``.

    ``x_j`` is the right eigenvector of mode ``j`` (``eig.right[:, j]``); as the
    initial state is real it excites the pair ``λ_j, conj(λ_j)`` only.
    """
    n = len(eig.system.dofs)
    if not 0 <= mode < n:
        raise ValueError(f"mode = {mode} is not allowed: mode must be in 0..{n - 1}")
    if not (np.isfinite(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude = {amplitude} is not allowed: amplitude must be finite and > 0 (m)")
    shape = np.real(eig.right[..., :, mode])
    return amplitude * shape / np.max(np.abs(shape[:n]))


def modal_time_step(
    eig: Eigenanalysis, mode: int, steps_per_period: float = STEPS_PER_PERIOD, stability_theta: float = STABILITY_THETA
) -> float:
    """``h = min(1/(steps_per_period f_mode), stability_theta/ω_max)`` (s)."""
    omega = np.abs(eig.eigenvalues.imag)
    omega_mode = float(omega[mode]) if omega[mode] > 0 else float(np.abs(eig.eigenvalues[mode]))
    h = 2.0 * np.pi / (steps_per_period * omega_mode)
    return float(min(h, stability_theta / float(np.max(np.abs(eig.eigenvalues)))))


def modal_run(
    model: NipModel,
    p: Parameters,
    eig: Eigenanalysis,
    mode: int,
    amplitude: float,
    *,
    case: str,
    time_step: float | None = None,
    variant: str = "reference",
) -> Run:
    """A :class:`Run` starting along mode ``mode`` with ``max |q(0)| = amplitude``."""
    h = modal_time_step(eig, mode) if time_step is None else float(time_step)
    return Run(
        case=case,
        parameters=p.as_floats(),
        z0=modal_initial_state(eig, mode, amplitude),
        time_step=h,
        mode=int(mode),
        amplitude=float(amplitude),
        variant=variant,
        frequency_hz=abs(float(eig.eigenvalues[mode].imag)) / (2.0 * np.pi),
    )


def _batch_parameters(model: NipModel, points: Sequence[Mapping[str, float]]) -> Parameters:
    first = dict(points[0])
    if all(dict(pt) == first for pt in points[1:]):
        return model.parameters(first)
    return model.parameters({k: np.array([float(pt[k]) for pt in points]) for k in first})


def roller_labels(model: NipModel) -> list[str]:
    """``["roller"]`` for single-roller models, ``["upper", "lower"]`` for two."""
    return ["roller"] if len(model.radius_keys) == 1 else ["upper", "lower"]


def trajectory_dataset(
    model: NipModel,
    p: Parameters,
    t: np.ndarray,
    z: np.ndarray,
    *,
    case: str,
    mode: int,
    amplitude: float,
    time_step: float,
    integrator: str = INTEGRATOR,
    attrs: Mapping[str, Any] | None = None,
    frequency_hz: float = float("nan"),
) -> xr.Dataset:
    """The trajectory of one run in the shared format (CF-complete).

    ``z`` has shape ``(time, 2n)``; the nip forces, sticking points, contact,
    nip geometry and the model's premise margins are evaluated at every stored sample
    (``frequency_hz``: the excited mode's frequency for the quasi-stationary premise;
    NaN: the highest undamped bearing frequency).
    """
    n = len(model.dofs)
    q, qdot = z[:, :n], z[:, n:]
    state = model.nip_state(p, q, qdot)
    forces = model.nip_forces(p, q, qdot)
    s_hat = np.broadcast_to(state.s_hat, (len(t),))
    contact = np.broadcast_to(state.in_contact, (len(t),))
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.stack([np.where(contact & (s_hat > 0), f.s_stick / s_hat, np.nan) for f in state.faces], axis=-1)
    rollers = roller_labels(model)
    freqs = np.array([frequency_hz]) if np.isfinite(frequency_hz) else None
    names, margin = premise_margins(model, p, q, qdot, frequencies_hz=freqs)
    ds = build_dataset(
        "trajectory",
        {
            "q": q,
            "qdot": qdot,
            "nip_force": forces,
            "s_stick_fraction": frac,
            "in_contact": contact.astype(np.int8),
            "h_min": np.broadcast_to(state.h_min, (len(t),)).astype(float),
            "s_hat": s_hat.astype(float),
            "premise_margin": np.broadcast_to(margin, (len(t), len(names))).astype(float),
        },
        {"time": np.asarray(t, dtype=float), "dof": list(model.dofs), "roller": rollers, "premise": list(names)},
        {
            "model": model.name,
            "case": case,
            "mode": mode,
            "amplitude": amplitude,
            "parameters": dict(sorted(p.as_floats().items())),
            "integrator": integrator,
            "time_step": time_step,
            "coordinates": COORDINATES,
            **dict(attrs or {}),
        },
    )
    return ds


def simulate(
    model: NipModel,
    runs: Sequence[Run],
    n_steps: int,
    *,
    store_every: int = 1,
    label: str | None = None,
    rhs_counter: list[EquationsOfMotion] | None = None,
) -> list[xr.Dataset]:
    """Integrate ``runs`` together (one batch) and return one trajectory dataset per run.

    Every run takes ``n_steps`` steps of its own ``time_step``. Runs at
    different parameter points share the batch too (the parameters become
    arrays over the batch).

    Parameters
    ----------
    model
        The nip model.
    runs
        What to integrate.
    n_steps, store_every
        Steps per run, and the thinning of the stored trajectory.
    label
        Prefix of the progress log lines.
    rhs_counter
        If given, the :class:`EquationsOfMotion` used is appended (its
        ``evaluations`` count the right-hand-side calls).
    """
    if not runs:
        return []
    pb = _batch_parameters(model, [r.parameters for r in runs])
    rhs = EquationsOfMotion(model, pb)
    if rhs_counter is not None:
        rhs_counter.append(rhs)
    z0 = np.stack([np.asarray(r.z0, dtype=float) for r in runs])
    h = np.array([r.time_step for r in runs])
    tag = label or f"{model.name}: {len(runs)} runs"
    z = integrate_fixed_step(rhs, z0, h, n_steps, store_every=store_every, label=tag)
    steps = np.arange(z.shape[0]) * store_every
    out = []
    for i, run in enumerate(runs):
        p = model.parameters(dict(run.parameters))
        extra = {"variant": run.variant, "steps": int(n_steps), "store_every": int(store_every), **dict(run.extra)}
        out.append(
            trajectory_dataset(
                model,
                p,
                steps * run.time_step,
                z[:, i, :],
                case=run.case,
                mode=run.mode,
                amplitude=run.amplitude,
                time_step=run.time_step,
                attrs=extra,
                frequency_hz=run.frequency_hz,
            )
        )
    return out


def premise_failures(ds: xr.Dataset) -> tuple[int, float, str]:
    """Whether the model's premises hold along a trajectory, and where they first fail.

    A premise fails at a stored time where its margin is not > 0.

    Returns
    -------
    hold, first_failure_s, failed
        1 if every premise holds at every stored time (else 0); the first stored time at
        which any premise fails (s, NaN if none); the premises that fail at some time,
        comma-separated in the model's order (``""`` if none).
    """
    margin = np.asarray(ds["premise_margin"].transpose("time", "premise").values, float)
    fails = ~(margin > 0)
    names = [str(v) for v in ds["premise"].values]
    any_time = np.any(fails, axis=1)
    if not np.any(any_time):
        return 1, float("nan"), ""
    first = float(ds["time"].values[int(np.argmax(any_time))])
    return 0, first, ",".join(name for name, f in zip(names, np.any(fails, axis=0), strict=True) if f)
