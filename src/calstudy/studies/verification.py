"""Nonlinear verification of the linear eigenvalues: simulate, extract, compare.

One idea: the nonlinear verification of the linear eigenvalues — the plan of the runs, the
runs, each run's extracted mode compared with its eigenvalue against the criteria below, the
refinement of the runs whose uncertainty misses its target, and the table of the results.

For a model and one or several parameter points ("cases"), every mode is
simulated three times in one batch (:func:`calstudy.studies.simulation.simulate`):

* ``reference`` — steady state plus ``Re x_j`` with ``max |q(0)| = A``,
  ``A = AMPLITUDE_RATIO (h1 - h0)``, step ``h`` (20 steps per period, capped by
  the highest mode), ``n`` steps covering at least :data:`PERIODS` periods;
* ``half-amplitude`` — the same with ``A/2`` (linearity criterion);
* ``half-step`` — the same with ``h/2``, hence over half the time
  (convergence criterion); it is compared with the reference over the same
  window, the first half of the reference run.

Each run's mode is extracted with :func:`calstudy.numerics.modal_fit.extract_mode`
and compared with the linear eigenvalue. Each row also says whether the model's premises
(:mod:`calstudy.physics.premises`) hold along the reference run: ``premises_hold``,
``first_premise_failure_s`` and ``failed_premises``
(:func:`calstudy.studies.simulation.premise_failures`).

Criteria (each row carries its pass/fail flags):

* **frequency**: ``|f_nl - f_lin| <= 1e-4 f_lin`` (0.01 %).
* **growth rate**: ``|σ_nl - σ_lin| <= 5e-3 |σ_lin|`` (0.5 %). Where the linear
  growth rate is zero to working precision — ``|σ_lin| <= 1e-8 |λ|``, e.g. the
  undamped single-roller models, where ``σ_lin = 0`` exactly — a relative
  difference means nothing; such rows are judged absolutely:
  ``|σ_nl - σ_lin| <= 3 u`` (``u`` the growth rate's uncertainty).
* **uncertainty**: ``u <= 5e-4 |σ_lin|``, a tenth of the tolerance (absolute
  rows: no requirement beyond the above). ``u`` combines the fit's
  uncertainty (:class:`calstudy.numerics.modal_fit.ModalFit`) with the
  discretisation error, estimated by the step-halving change ``Δ_h``:
  ``u = sqrt(u_fit² + Δ_h²)`` (DOP853's error falls by ``2⁸`` or more when the
  step is halved, so ``Δ_h`` is the reference run's error).
* **step convergence**: halving the step changes ``σ`` by less than 0.5 %
  (absolute rows: by at most 0.5 % of ``1e-8 |λ|``, the tolerance at the
  threshold of absolute judgement — a discretisation error of 3e-10 per
  cycle).
* **linearity (amplitude criterion)**: halving ``A`` changes ``σ`` by no more
  than the combined uncertainty of the two fits, ``3 sqrt(u₁² + u₂²)``
  (coverage factor 3: a difference of two estimates with standard errors
  ``u₁, u₂`` exceeds ``sqrt(u₁² + u₂²)`` by chance in a third of all cases).

The amplitude, ``A = 1e-3 (h1 - h0)``, balances two errors. The nonlinear
terms grow with ``A``: the 3/2 power of the compression in the bedding force
leaves a ripple of relative size ~``A/(h1 - h0)`` in the modal coordinate,
which the extraction fits away (harmonic nuisance terms), and shifts ``σ`` and
``ω`` by ``O(A²)`` (``tests/studies/test_verification.py::test_amplitude_criterion``
checks the ``A²`` growth of the frequency shift). Round-off shrinks with ``A``:
the dynamic nip force is resolved only to ``ε |F| / (k A)``, and on an undamped
mode (``d = 0``), whose orbit repeats exactly, the round-off pattern repeats
too and can act like a resonant perturbation that no residual-based error
estimate sees. The measured shifts and the scatter of ``σ`` over nearby
amplitudes are in ``docs/numerics.md``, with the commands that measure them.

Examples
--------
>>> from calstudy.physics.models import get_model
>>> model = get_model("single-slip")
>>> result = verify(model, {"damped": model.parameters(dx=400.0, dy=400.0)}, modes=[0], periods=4)
>>> int(result.table["growth_rate_pass"].values[0]), int(result.table["frequency_pass"].values[0])
(1, 1)
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

import calstudy.data  # noqa: F401  (registers the ds.calstudy accessor)
from calstudy.data.schema import DATASETS, build_dataset, set_attributes
from calstudy.numerics.eigen import Eigenanalysis, eigenanalysis
from calstudy.numerics.integrator import INTEGRATOR, STABILITY_THETA
from calstudy.numerics.linearization import linearize
from calstudy.numerics.modal_fit import HARMONICS, ModalFit, extract_mode
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.studies.progress import Progress
from calstudy.studies.simulation import STEPS_PER_PERIOD, Run, modal_run, modal_time_step, premise_failures, simulate

__all__ = [
    "AMPLITUDE_RATIO",
    "COLUMNS",
    "FREQUENCY_TOLERANCE",
    "GROWTH_RATE_TOLERANCE",
    "PERIODS",
    "TINY_DAMPING_RATIO",
    "Progress",
    "Verification",
    "VerificationPlan",
    "plan_verification",
    "refinement_plan",
    "refinement_request",
    "replace_rows",
    "run_id",
    "simulate_runs",
    "table_records",
    "verification_rows",
    "verification_table",
    "verify",
]

log = logging.getLogger(__name__)


#: Initial amplitude relative to the compression ``h1 - h0``.
AMPLITUDE_RATIO = 1e-3
#: Whole periods of the excited mode in each reference run (at least).
PERIODS = 12
#: Targets (issue 4): frequencies within 0.01 %, growth rates within 0.5 %.
FREQUENCY_TOLERANCE = 1e-4
GROWTH_RATE_TOLERANCE = 5e-3
#: Target of the relative growth-rate uncertainty: a tenth of the tolerance.
UNCERTAINTY_TARGET = 0.1 * GROWTH_RATE_TOLERANCE
#: Longest lengthening of a run whose growth-rate uncertainty misses its target.
REFINE_MAX = 128
#: Below ``|σ_lin| <= TINY_DAMPING_RATIO |λ|`` growth rates are judged absolutely.
TINY_DAMPING_RATIO = 1e-8
#: Coverage factor of the absolute comparisons.
COVERAGE = 3.0

#: Columns of the verification table, in order (``reports/verification.csv``).
#: Table columns in CSV order: name -> (units, long_name), from the schema (:mod:`calstudy.data.schema`).
COLUMNS: dict[str, tuple[str, str]] = {
    name: (v.units, v.long_name) for name, v in DATASETS["verification"].items() if v.dims == ("row",) and name != "row"
}

_INT_COLUMNS = {
    "mode",
    "growth_rate_judged_absolutely",
    "frequency_pass",
    "growth_rate_pass",
    "uncertainty_pass",
    "step_converged",
    "amplitude_linear",
    "periods",
    "premises_hold",
}
_STR_COLUMNS = {"model", "case", "failed_premises"}


@dataclass(frozen=True)
class Verification:
    """The verification rows and the trajectories behind them.

    Attributes
    ----------
    table
        One row per (case, mode), dimension ``row``; the columns of
        :data:`COLUMNS` plus attributes stating the criteria.
    trajectories
        Every simulated run (shared trajectory format); its attributes
        ``case``, ``mode`` and ``variant`` (``reference``, ``half-amplitude``,
        ``half-step``) say which row and check it belongs to.
    fits
        The extraction of each trajectory, in the same order.
    wall_time
        Seconds spent (linearisation, simulation and extraction).
    """

    table: xr.Dataset
    trajectories: list[xr.Dataset]
    fits: list[ModalFit]
    wall_time: float


def _oscillatory(eig: Eigenanalysis, mode: int) -> bool:
    lam = eig.eigenvalues[mode]
    return bool(abs(lam.imag) > 1e-9 * abs(lam))


def _runs(
    model: NipModel,
    case: str,
    p: Parameters,
    eig: Eigenanalysis,
    modes: Sequence[int],
    amplitude: float,
    steps_per_period: float,
    n_steps: int,
) -> list[Run]:
    runs = []
    for j in modes:
        h = modal_time_step(eig, j, steps_per_period, STABILITY_THETA)
        # A growing mode starts smaller, so that it ends the run at the linear amplitude A
        # instead of growing out of the linear range (e.g. σ ≈ 10 1/s: e^7 over 12 periods).
        sigma = float(eig.eigenvalues[j].real)
        a = amplitude * min(1.0, math.exp(-sigma * n_steps * h))
        runs.append(modal_run(model, p, eig, j, a, case=case, time_step=h, variant="reference"))
        runs.append(modal_run(model, p, eig, j, 0.5 * a, case=case, time_step=h, variant="half-amplitude"))
        runs.append(modal_run(model, p, eig, j, a, case=case, time_step=0.5 * h, variant="half-step"))
    return runs


@dataclass(frozen=True)
class VerificationPlan:
    """What a verification simulates: the cases' eigenanalyses, the runs and their common length.

    Built by :func:`plan_verification`; deterministic, so several jobs can build the same plan and
    each simulate a part of :attr:`runs` (:func:`simulate_runs`), with the same result as one batch.

    Attributes
    ----------
    model
        The nip model.
    given
        The cases as given (name -> :class:`Parameters` or overrides), in order.
    eigs
        Case -> eigenanalysis of the linearised system.
    runs
        Three per oscillating mode and case (``reference``, ``half-amplitude``, ``half-step``).
    n_steps
        Steps of every run (the reference runs cover at least ``periods`` periods).
    skipped
        ``case:mode`` of the modes without oscillation.
    periods, amplitude_ratio, steps_per_period, harmonics
        The settings of :func:`verify`.
    """

    model: NipModel
    given: Mapping[str, Parameters | Mapping[str, float]]
    eigs: dict[str, Eigenanalysis]
    runs: tuple[Run, ...]
    n_steps: int
    skipped: tuple[str, ...]
    periods: int
    amplitude_ratio: float
    steps_per_period: float
    harmonics: int

    def case_runs(self, cases: Sequence[str], variants: Sequence[str] | None = None) -> list[Run]:
        """The runs of ``cases`` (and of ``variants`` only, if given), in plan order."""
        wanted = set(cases)
        return [r for r in self.runs if r.case in wanted and (variants is None or r.variant in variants)]


def plan_verification(
    model: NipModel,
    cases: Mapping[str, Parameters | Mapping[str, float]],
    modes: Sequence[int] | None = None,
    *,
    amplitude_ratio: float = AMPLITUDE_RATIO,
    periods: int = PERIODS,
    steps_per_period: float = STEPS_PER_PERIOD,
    harmonics: int = HARMONICS,
) -> VerificationPlan:
    """The runs :func:`verify` integrates (no simulation; one eigenanalysis per case).

    Every run of the plan takes the same number of steps, chosen so that the longest-period
    reference run covers ``periods`` periods (see :func:`verify` for the parameters).
    """
    if periods < 4:
        raise ValueError(f"periods = {periods} is not allowed: periods must be >= 4 (the half-step run fits half of them)")
    if not cases:
        raise ValueError("cases = {} is not allowed: give at least one parameter point")
    n = len(model.dofs)
    eigs: dict[str, Eigenanalysis] = {}
    skipped: list[str] = []
    planned: list[tuple[str, Parameters, list[int]]] = []
    for case, given in cases.items():
        p = given if isinstance(given, Parameters) else model.parameters(dict(given))
        if p.shape:
            raise ValueError(f"case {case!r}: a single parameter point is needed, got arrays of shape {p.shape}")
        eig = eigenanalysis(linearize(model, p))
        eigs[case] = eig
        wanted = list(range(n)) if modes is None else [int(j) for j in modes]
        for j in wanted:
            if not 0 <= j < n:
                raise ValueError(f"mode = {j} is not allowed: mode must be in 0..{n - 1} for {model.name}")
        ok = [j for j in wanted if _oscillatory(eig, j)]
        skipped += [f"{case}:{j}" for j in wanted if j not in ok]
        planned.append((case, p, ok))
    # steps so that every reference run covers `periods` whole periods (+1 sample of margin)
    per_period = [
        2.0 * math.pi / abs(eigs[case].eigenvalues[j].imag) / modal_time_step(eigs[case], j, steps_per_period, STABILITY_THETA)
        for case, _, ok in planned
        for j in ok
    ]
    if not per_period:
        raise ValueError(f"no oscillating mode to verify for {model.name} (skipped: {', '.join(skipped)})")
    n_steps = math.ceil(periods * max(per_period) * (1.0 + 1e-6)) + 1
    runs: list[Run] = []
    for case, p, ok in planned:
        amplitude = amplitude_ratio * float(p.h1 - p.h0)
        runs += _runs(model, case, p, eigs[case], ok, amplitude, steps_per_period, n_steps)
    return VerificationPlan(
        model=model,
        given=dict(cases),
        eigs=eigs,
        runs=tuple(runs),
        n_steps=n_steps,
        skipped=tuple(skipped),
        periods=int(periods),
        amplitude_ratio=float(amplitude_ratio),
        steps_per_period=float(steps_per_period),
        harmonics=int(harmonics),
    )


def run_id(model: NipModel, run: Run) -> str:
    """The trajectory's name: ``<model>__<case>__mode<j>__<variant>`` (its file is ``<run_id>.nc``)."""
    return f"{model.name}__{run.case}__mode{run.mode}__{run.variant}"


def simulate_runs(plan: VerificationPlan, runs: Sequence[Run] | None = None) -> list[xr.Dataset]:
    """Integrate ``runs`` (default: all of the plan) in one batch over the plan's ``n_steps``; one trajectory each.

    The runs of a batch do not interact (each state is integrated on its own), so any split of
    the plan's runs into batches gives the same trajectories as one batch.
    """
    runs = list(plan.runs if runs is None else runs)
    log.info("%s: verifying %d case(s), %d run(s), %d steps each", plan.model.name, len(plan.eigs), len(runs), plan.n_steps)
    trajectories = simulate(plan.model, runs, plan.n_steps, label=f"verification {plan.model.name}")
    for run, ds in zip(runs, trajectories, strict=True):
        set_attributes(ds, {"run_id": run_id(plan.model, run)})
    return trajectories


def _key(ds: xr.Dataset) -> tuple[str, int, str]:
    return str(ds.attrs["case"]), int(ds.attrs["mode"]), str(ds.attrs["variant"])


def verification_rows(plan: VerificationPlan, trajectories: Sequence[xr.Dataset]) -> tuple[list[dict[str, Any]], list[ModalFit]]:
    """Fit every trajectory and compare; one row per (case, mode) whose reference run is among ``trajectories``.

    Rows are in the plan's order (case, then mode); each needs the row's three runs. Returns the
    rows and the fits (in the order of ``trajectories``).
    """
    fits = []
    progress = Progress(f"verification {plan.model.name}", len(trajectories), "runs fitted", logger=log)
    for ds in trajectories:
        case, mode, _ = _key(ds)
        fits.append(extract_mode(ds, plan.eigs[case], mode, harmonics=plan.harmonics))
        progress.step()
    by_key = {_key(ds): (ds, f) for ds, f in zip(trajectories, fits, strict=True)}
    runs = {(r.case, r.mode, r.variant): r for r in plan.runs}
    rows = []
    n = len(plan.model.dofs)
    for case, eig in plan.eigs.items():
        for j in range(n):
            if (case, j, "reference") not in by_key:
                continue
            keyed = {v: (runs[(case, j, v)], *by_key[(case, j, v)]) for v in ("reference", "half-amplitude", "half-step")}
            rows.append(_row(plan.model, case, j, eig, keyed, plan.harmonics))
    return rows, fits


def refinement_request(rows: Sequence[Mapping[str, Any]], periods: int) -> tuple[int, dict[str, list[int]]]:
    """Which rows to simulate again, and over how many periods (one round of :func:`verify`'s refinement).

    Rows whose growth-rate uncertainty misses its target (relative rows only) are run again over
    ``periods × factor`` periods; the fit's error falls like ``T^(-1/2)`` (random-walk model of the
    residuals), so the factor brings the worst row to ~0.6 of the target (the step-halving part of
    ``u`` does not shrink), at most :data:`REFINE_MAX`. Returns the new ``periods`` and
    case -> modes, in row order (empty: nothing to refine, ``periods`` unchanged).
    """
    short = [r for r in rows if not r["uncertainty_pass"] and not r["growth_rate_judged_absolutely"]]
    if not short:
        return periods, {}
    worst = max(float(r["growth_rate_relative_uncertainty"]) for r in short) / UNCERTAINTY_TARGET
    factor = int(min(REFINE_MAX, max(2, math.ceil(3.0 * worst**2))))
    wanted: dict[str, list[int]] = {}
    for r in short:
        wanted.setdefault(str(r["case"]), []).append(int(r["mode"]))
    return periods * factor, wanted


def refinement_plan(plan: VerificationPlan, case: str, modes: Sequence[int], periods: int) -> VerificationPlan:
    """The plan of one case's refinement: its ``modes`` again over ``periods`` periods (same settings)."""
    return plan_verification(
        plan.model,
        {case: plan.given[case]},
        modes,
        amplitude_ratio=plan.amplitude_ratio,
        periods=periods,
        steps_per_period=plan.steps_per_period,
        harmonics=plan.harmonics,
    )


def replace_rows(rows: Sequence[Mapping[str, Any]], new: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """``rows`` with the rows of the same (case, mode) in ``new`` put in their place."""
    by_key = {(r["case"], int(r["mode"])): dict(r) for r in new}
    return [by_key.get((r["case"], int(r["mode"])), dict(r)) for r in rows]


def verification_table(plan: VerificationPlan, rows: Sequence[Mapping[str, Any]], wall_time: float) -> xr.Dataset:
    """The table of ``rows`` with the attributes stating the criteria (``wall_time`` in ``wall_time_s``)."""
    table = _table([dict(r) for r in rows])
    harmonics, amplitude_ratio = plan.harmonics, plan.amplitude_ratio
    set_attributes(
        table,
        dict(
            model=plan.model.name,
            integrator=INTEGRATOR,
            steps_per_period=float(plan.steps_per_period),
            stability_theta=float(STABILITY_THETA),
            amplitude_criterion=(
                f"initial amplitude max|q(0)| = {amplitude_ratio:g} x (h1 - h0) along Re(x_j); linear if halving it changes "
                "sigma by no more than 3 sqrt(u1^2 + u2^2), the combined uncertainty of the two fits with coverage factor 3"
            ),
            frequency_tolerance=FREQUENCY_TOLERANCE,
            growth_rate_tolerance=GROWTH_RATE_TOLERANCE,
            absolute_judgement=(
                f"where |sigma_linear| <= {TINY_DAMPING_RATIO:g} |lambda| (zero to working precision, e.g. undamped "
                f"single-roller models) the growth rate passes if |sigma_nonlinear - sigma_linear| <= {COVERAGE:g} x "
                "uncertainty; relative differences are NaN there"
            ),
            step_criterion=(
                "the run with half the time step covers the first half of the reference window; sigma from both over that "
                f"window must differ by < 0.5 % (absolute rows: by <= 0.5 % of {TINY_DAMPING_RATIO:g} |lambda|); the "
                "difference, an estimate of the discretisation error, is combined with the fit uncertainty in "
                "growth_rate_uncertainty"
            ),
            uncertainty_method=(
                "max(standard error for lag-1-correlated residuals, standard error for white plus random-walk residuals, "
                f"|sigma_first_half - sigma_second_half|/2); least-squares fit of log|eta| and arg(eta) over whole periods with "
                f"{harmonics} amplitude-modulated harmonics of the mode as nuisance terms; "
                "eta = y^H B z (left-eigenvector projection)"
            ),
            steps=int(plan.n_steps),
            skipped_modes=", ".join(plan.skipped) if plan.skipped else "none",
        ),
    )
    set_attributes(table, {"wall_time_s": float(wall_time)})
    return table


def verify(
    model: NipModel,
    cases: Mapping[str, Parameters | Mapping[str, float]],
    modes: Sequence[int] | None = None,
    *,
    amplitude_ratio: float = AMPLITUDE_RATIO,
    periods: int = PERIODS,
    steps_per_period: float = STEPS_PER_PERIOD,
    harmonics: int = HARMONICS,
    refinements: int = 0,
) -> Verification:
    """Verify the linear eigenvalues of ``model`` at each case by nonlinear simulation.

    All cases and modes are integrated in one batch. Rows whose growth-rate
    uncertainty misses its target (a tenth of the tolerance) — typically a
    weakly damped fast mode, which decays too little over ``periods`` periods
    to resolve ``σ`` — are simulated again over as many more periods as the
    fit's ``T^(-1/2)`` error law asks for (at most :data:`REFINE_MAX` times as
    many), up to ``refinements`` times; the table's ``periods`` column says
    how long each row's run was.

    The same pieces run as separate jobs in the workflow (:mod:`calstudy.pipeline.steps.verify`):
    :func:`plan_verification`, :func:`simulate_runs` on parts of the plan, :func:`verification_rows`,
    :func:`refinement_request` and :func:`refinement_plan` per round, :func:`verification_table`.

    Parameters
    ----------
    model
        The nip model.
    cases
        Name → parameter point (a :class:`Parameters` or overrides of the defaults).
    modes
        Mode indices (default: all, including the ~200 Hz pair). Modes
        without oscillation (real eigenvalues) are skipped and listed in the
        table's ``skipped_modes`` attribute.
    amplitude_ratio
        Initial amplitude relative to ``h1 - h0``.
    periods
        Whole periods of the excited mode in every reference run (at least);
        the half-step runs cover half as many.
    steps_per_period, harmonics
        Integration step (per period of the excited mode) and harmonics
        fitted as nuisance terms by the extraction.
    """
    started = time.perf_counter()
    plan = plan_verification(
        model,
        cases,
        modes,
        amplitude_ratio=amplitude_ratio,
        periods=periods,
        steps_per_period=steps_per_period,
        harmonics=harmonics,
    )
    trajectories = simulate_runs(plan)
    rows, fits = verification_rows(plan, trajectories)
    for _ in range(refinements):
        periods, wanted = refinement_request(rows, periods)
        if not wanted:
            break
        log.info(
            "%s: %d row(s) miss the uncertainty target; again over %d periods",
            model.name,
            sum(map(len, wanted.values())),
            periods,
        )
        for case, case_modes in wanted.items():
            again = refinement_plan(plan, case, case_modes, periods)
            redone = simulate_runs(again)
            new_rows, new_fits = verification_rows(again, redone)
            redo = {(case, int(m)) for m in case_modes}
            trajectories = [t for t in trajectories if (t.calstudy.case, t.calstudy.attr("mode")) not in redo] + redone
            fits = fits + new_fits
            rows = replace_rows(rows, new_rows)
    wall = time.perf_counter() - started
    table = verification_table(plan, rows, wall)
    log.info("%s: verification done in %.1f s", model.name, wall)
    return Verification(table=table, trajectories=trajectories, fits=fits, wall_time=wall)


def _rel(a: float, b: float) -> float:
    return (a - b) / abs(b)


def _row(model: NipModel, case: str, j: int, eig: Eigenanalysis, by_key: Mapping, harmonics: int) -> dict[str, Any]:
    ref_run, ref_ds, ref = by_key["reference"]
    _, _, half_amp = by_key["half-amplitude"]
    _, _, half_step = by_key["half-step"]
    lam = complex(eig.eigenvalues[j])
    f_lin = lam.imag / (2.0 * np.pi)
    sigma_lin = lam.real
    absolute = abs(sigma_lin) <= TINY_DAMPING_RATIO * abs(lam)
    # the reference run over the half-step run's window (same whole periods)
    same = extract_mode(ref_ds, eig, j, periods=half_step.periods, harmonics=harmonics)
    u_fit = ref.growth_rate_uncertainty
    step_change = half_step.growth_rate - same.growth_rate
    # DOP853's error falls by 2^8 or more when h is halved: the change estimates the reference run's discretisation error
    u = math.hypot(u_fit, step_change)
    d_sigma = ref.growth_rate - sigma_lin
    amp_change = half_amp.growth_rate - ref.growth_rate
    amp_bound = COVERAGE * math.hypot(u_fit, half_amp.growth_rate_uncertainty)
    if absolute:
        growth_pass = abs(d_sigma) <= COVERAGE * u
        step_ok = abs(step_change) <= GROWTH_RATE_TOLERANCE * TINY_DAMPING_RATIO * abs(lam)
        unc_ok = True
        rel_d = rel_u = math.nan
        step_metric = step_change
    else:
        growth_pass = abs(d_sigma) <= GROWTH_RATE_TOLERANCE * abs(sigma_lin)
        step_ok = abs(step_change) < GROWTH_RATE_TOLERANCE * abs(sigma_lin)
        unc_ok = u <= UNCERTAINTY_TARGET * abs(sigma_lin)
        rel_d = d_sigma / abs(sigma_lin)
        rel_u = u / abs(sigma_lin)
        step_metric = step_change / abs(sigma_lin)
    f_rel = _rel(ref.frequency_hz, f_lin)
    hold, first_failure, failed = premise_failures(ref_ds)
    return {
        "model": model.name,
        "case": case,
        "mode": j,
        "frequency_linear_hz": f_lin,
        "frequency_nonlinear_hz": ref.frequency_hz,
        "growth_rate_linear": sigma_lin,
        "growth_rate_nonlinear": ref.growth_rate,
        "growth_rate_uncertainty": u,
        "growth_rate_fit_uncertainty": u_fit,
        "frequency_uncertainty_hz": ref.frequency_uncertainty_hz,
        "frequency_relative_difference": f_rel,
        "growth_rate_difference": d_sigma,
        "growth_rate_relative_difference": rel_d,
        "growth_rate_relative_uncertainty": rel_u,
        "growth_rate_judged_absolutely": int(absolute),
        "frequency_pass": int(abs(f_rel) <= FREQUENCY_TOLERANCE),
        "growth_rate_pass": int(growth_pass),
        "uncertainty_pass": int(unc_ok),
        "growth_rate_half_step": half_step.growth_rate,
        "growth_rate_same_window": same.growth_rate,
        "growth_rate_step_change": step_metric,
        "frequency_step_change": _rel(half_step.frequency_hz, same.frequency_hz),
        "step_converged": int(step_ok),
        "growth_rate_half_amplitude": half_amp.growth_rate,
        "growth_rate_half_amplitude_uncertainty": half_amp.growth_rate_uncertainty,
        "growth_rate_amplitude_change": amp_change,
        "frequency_amplitude_change": _rel(half_amp.frequency_hz, ref.frequency_hz),
        "amplitude_linear": int(abs(amp_change) <= amp_bound),
        "amplitude": ref_run.amplitude,
        "time_step": ref_run.time_step,
        "duration": float(ref_ds["time"].values[-1]),
        "periods": ref.periods,
        "condition_number": float(eig.condition[j]),
        "log_residual_rms": ref.log_residual_rms,
        "premises_hold": hold,
        "first_premise_failure_s": first_failure,
        "failed_premises": failed,
    }


def _table(rows: list[dict[str, Any]]) -> xr.Dataset:
    data = {}
    for key in COLUMNS:
        values = [row[key] for row in rows]
        if key in _STR_COLUMNS:
            arr = np.array(values, dtype=str)
        elif key in _INT_COLUMNS:
            arr = np.array(values, dtype=np.int32 if key in ("mode", "periods") else np.int8)
        else:
            arr = np.array(values, dtype=float)
        data[key] = arr
    return build_dataset("verification", data, {"row": np.arange(len(rows))})


def table_records(table: xr.Dataset) -> list[dict[str, Any]]:
    """The rows as dicts in :data:`COLUMNS` order (e.g. for ``csv.DictWriter``)."""
    out = []
    for i in range(table.sizes["row"]):
        rec = {}
        for key in COLUMNS:
            v = table[key].values[i]
            rec[key] = v.item() if hasattr(v, "item") else v
        out.append(rec)
    return out
