"""The hypothesis table (issue 9): which formulation reproduces the paper's Figures 6–8?

One idea: the hypothesis table — the combinations and their names, the three signatures judged
for one combination (:func:`hypothesis_dataset`), and the ranking of all of them
(:func:`merge_hypotheses`, :func:`hypothesis_rows`).

A *combination* is the faithful model (``"faithful"``), one variant or a pair of variants of
:mod:`calstudy.physics.variants` applied to the hypothesis model (default ``two-roller`` at
Table 1), named by its variants in registry order joined by ``+`` (``"printed-eq13+printed-eq21"``).
Each is put through the paper's three signatures, with criteria fixed in config
(``hypotheses:``) before any result is looked at:

* the *candidate mode*: at Table 1 (d/d0 = 1, k_by/k_by0 = 1), among the modes whose
  frequency lies in the band (default 25–35 Hz, the paper's "near 30 Hz") the one with the
  largest growth rate; if no mode lies in the band, the least stable mode;
* **S1** — the candidate lies in the band and grows: σ above its round-off bound
  ``100 ε κ |λ|`` (:func:`calstudy.numerics.eigen.roundoff_tolerance`);
* **S2** — along the damping sweep (the axis of the Figure 7 sweep by default) the candidate,
  tracked from Table 1 in both directions (:func:`calstudy.numerics.tracking.track_modes`;
  never re-picked), has σ falling and its frequency within ``frequency_tolerance`` (default
  1 %) of its Table 1 value at every point (Figure 7: "the frequency is almost unchanged");
* **S3** — along the k_by sweep of Figure 8 the tracked candidate's σ rises.

A model with its own eigen route (the transit-time delay, solved by Newton's method) is
evaluated as one batch where the route solves it, else point by point; a sweep point where the
route fails is NaN, counted in ``failed_points``, and a trend over a sweep with such a point does
not hold.

"Falling"/"rising" (``trend``): ``monotone`` — no step goes the wrong way by more than the
round-off bound of its two points, and the net change from the first to the last point has
the stated sign beyond round-off; ``ends`` — the net change alone. Every evaluation goes
through :func:`calstudy.numerics.variant_linear.variant_eigenanalysis` (the model's own
route) and every row says whether Table 1 lies in the model's valid domain
(:func:`calstudy.physics.premises.premises`, the quasi-stationary premise judged with the
least stable mode, as ``calstudy eig`` does) and which premises fail.

A combination that cannot be made (:func:`calstudy.physics.variants.combination_problem`:
a variant that does not apply to the model, two variants changing one part of it) or whose
Table 1 point or a sweep point the model refuses is a row with ``made = 0`` and its reason.

:func:`hypothesis_dataset` evaluates one combination (one pipeline job);
:func:`merge_hypotheses` joins them and ranks them (``ranking``, fixed in config): the *best*
combination is the first-ranked among those passing S1–S3, the *closest* the first-ranked
of all when none passes. :func:`hypothesis_rows` gives the table's numbers (no sentences).

Examples
--------
>>> combination_name(["printed-eq21", "printed-eq13"])
'printed-eq13+printed-eq21'
>>> combination_variants("faithful")
()
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from calstudy.data.schema import DATASETS, Axis, Variable, build_dataset, decode_attribute
from calstudy.numerics.eigen import Eigenanalysis, roundoff_tolerance
from calstudy.numerics.tracking import track_modes
from calstudy.numerics.variant_linear import variant_eigenanalysis
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import ParameterError, Parameters
from calstudy.physics.premises import PREMISE_NAMES, premises, quasi_stationary_margin, validity
from calstudy.physics.variants import VARIANTS, canonical, combination_problem, variant_model

__all__ = [
    "FAITHFUL",
    "RANKING_KEYS",
    "TRENDS",
    "Criteria",
    "combination_name",
    "combination_variants",
    "combinations",
    "hypothesis_dataset",
    "hypothesis_rows",
    "merge_hypotheses",
    "rank_key",
    "trend_holds",
    "with_reference",
]

#: The combination without any variant.
FAITHFUL = "faithful"
#: How "σ falls/rises along a sweep" is judged (see the module docstring).
TRENDS = ("monotone", "ends")
#: The keys a ranking may use, each "closer" in the stated direction: ``signatures`` (more of
#: S1–S3 pass), ``valid`` (Table 1 in the valid domain), ``band`` (candidate frequency nearer
#: the band's centre), ``growth_rate`` (larger σ of the candidate).
RANKING_KEYS = ("signatures", "valid", "band", "growth_rate")


@dataclass(frozen=True)
class Criteria:
    """The signature criteria (config ``hypotheses:``).

    Attributes
    ----------
    band_hz
        ``(low, high)``: the frequency band of S1 (Hz).
    frequency_tolerance
        S2: largest ``|f/f_Table1 - 1|`` of the tracked candidate along the damping sweep.
    trend
        One of :data:`TRENDS`.
    """

    band_hz: tuple[float, float]
    frequency_tolerance: float
    trend: str = "monotone"

    def __post_init__(self) -> None:
        lo, hi = self.band_hz
        if not lo < hi:
            raise ValueError(f"band_hz = {[lo, hi]!r} is not allowed: needs [low, high] with low < high")
        if not self.frequency_tolerance > 0:
            raise ValueError(f"frequency_tolerance = {self.frequency_tolerance!r} is not allowed: must be > 0")
        if self.trend not in TRENDS:
            raise ValueError(f"trend = {self.trend!r} is not allowed: one of {', '.join(TRENDS)}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (the ``hypothesis_criteria`` attribute)."""
        return {"band_hz": list(self.band_hz), "frequency_tolerance": self.frequency_tolerance, "trend": self.trend}


def combination_name(names: Sequence[str]) -> str:
    """``"faithful"`` for no variant, else the variants in registry order joined by ``+``."""
    return "+".join(canonical(names)) if names else FAITHFUL


def combination_variants(combination: str) -> tuple[str, ...]:
    """The variants of ``combination`` (checked, registry order); ``()`` for ``"faithful"``."""
    if combination == FAITHFUL:
        return ()
    return canonical(combination.split("+"))


def combinations(model: str, variants: Sequence[str], pairs: bool) -> list[str]:
    """Faithful, every variant of ``variants``, and (``pairs``) every pair of those that apply to ``model``.

    A variant that does not apply to ``model`` is a row of its own (saying so); its pairs are
    not listed. Pairs that change one part of the model are listed (a row with the reason).
    """
    names = list(canonical(variants))
    out = [FAITHFUL, *names]
    if pairs:
        applicable = [n for n in names if model in VARIANTS[n].models]
        out += [combination_name(pair) for pair in itertools.combinations(applicable, 2)]
    return out


def with_reference(axis: Axis, reference: float) -> Axis:
    """``axis`` with its values ascending and the reference value (Table 1) among them."""
    values = np.unique(np.append(np.asarray(axis.values, float), float(reference)))
    return Axis(axis.name, axis.keys, values, axis.relative, axis.long_name, axis.units, axis.spacing)


def trend_holds(sigma: np.ndarray, tol: np.ndarray, sign: int, trend: str) -> bool:
    """σ along a sweep (ascending axis) falls (``sign = -1``) or rises (``+1``) per ``trend``.

    ``tol`` is the round-off bound at each point. ``monotone``: every step's change times
    ``sign`` is above ``-max(tol of its two points)`` and the net change times ``sign`` above
    ``max(tol at the ends)``; ``ends``: the net change only. NaN anywhere: False.

    >>> trend_holds(np.array([0.3, 0.2, 0.1]), np.zeros(3), -1, "monotone")
    True
    >>> bump = np.array([0.3, 0.35, 0.1])
    >>> trend_holds(bump, np.zeros(3), -1, "monotone"), trend_holds(bump, np.zeros(3), -1, "ends")
    (False, True)
    """
    sigma, tol = np.asarray(sigma, float), np.asarray(tol, float)
    if trend not in TRENDS:
        raise ValueError(f"trend = {trend!r} is not allowed: one of {', '.join(TRENDS)}")
    if sigma.size < 2 or not np.all(np.isfinite(sigma)):
        return False
    net = sign * (sigma[-1] - sigma[0]) > max(tol[0], tol[-1])
    if trend == "ends":
        return bool(net)
    steps = sign * np.diff(sigma) >= -np.maximum(tol[:-1], tol[1:])
    return bool(net and np.all(steps))


# -- evaluation -------------------------------------------------------------------------------------------


def _modes(eig: Eigenanalysis) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Representatives (one eigenvalue per mode), their condition numbers and displacement shapes ``(..., ndof, n)``."""
    reps = eig.representatives
    return eig.eigenvalues[..., reps], eig.condition[..., reps], eig.mode_shapes[..., reps]


def _along(model: NipModel, base: Parameters, overrides: Mapping[str, float], axis: Axis):
    """Eigenvalues, condition numbers and shapes along ``axis`` (its keys set from ``base``)."""
    values = np.asarray(axis.values, float)
    swept = dict(overrides)
    for key in axis.keys:
        swept[key] = float(base[key]) * values if axis.relative else values
    if getattr(model, "eigen_route", None) is None:
        lam, cond, shapes = _modes(variant_eigenanalysis(model, model.parameters(swept)))
        return lam, cond, shapes, np.ones(values.size, bool)
    # a model with its own eigen route (a delay solved by Newton's method, the free roller's torque
    # balance): the whole sweep at once where the route solves it (the same roots as point by point,
    # tests/studies/test_hypotheses.py), else point by point, a point where the route fails (singular Newton
    # step, no convergence) NaN and counted
    try:
        lam, cond, shapes = _modes(variant_eigenanalysis(model, model.parameters(swept)))
    except (np.linalg.LinAlgError, ArithmeticError, RuntimeError, ValueError):
        lam = None
    if lam is not None and np.all(np.isfinite(lam)):
        return lam, cond, shapes, np.ones(values.size, bool)
    rows, ok = [], np.ones(values.size, bool)
    for i in range(values.size):
        p = model.parameters({k: (v[i] if np.ndim(v) else v) for k, v in swept.items()})
        try:
            rows.append(_modes(variant_eigenanalysis(model, p)))
        except (np.linalg.LinAlgError, ArithmeticError, RuntimeError):
            rows.append(None)
            ok[i] = False
    good = next(r for r in rows if r is not None)
    blank = tuple(np.full(a.shape, complex(np.nan, np.nan) if np.iscomplexobj(a) else np.nan, a.dtype) for a in good)
    filled = [r if r is not None else blank for r in rows]
    lam, cond, shapes = (np.stack(parts) for parts in zip(*filled, strict=True))
    return lam, cond, shapes, ok


def _tracked(lam: np.ndarray, cond: np.ndarray, shapes: np.ndarray, ref: int, ok: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Modes followed from the reference point outwards in both directions, ordered by frequency there.

    Points not evaluated (``ok`` False) are skipped by the tracking and stay NaN.
    """
    steps, n = lam.shape
    perm = np.tile(np.arange(n), (steps, 1))
    after = ref + np.nonzero(ok[ref:])[0]
    before = np.nonzero(ok[: ref + 1])[0][::-1]
    perm[after] = track_modes(lam[after], shapes[after])
    perm[before] = track_modes(lam[before], shapes[before])
    lam = np.take_along_axis(lam, perm, axis=-1)
    cond = np.take_along_axis(cond, perm, axis=-1)
    order = np.argsort(lam[ref].imag, kind="stable")
    return lam[:, order], cond[:, order]


def _candidate(lam: np.ndarray, band: tuple[float, float]) -> int:
    """Index of the candidate mode (module docstring): the least stable in the band, else the least stable."""
    f = lam.imag / (2 * np.pi)
    inside = np.nonzero((f >= band[0]) & (f <= band[1]))[0]
    pool = inside if inside.size else np.arange(lam.size)
    return int(pool[np.argmax(lam.real[pool])])


def _empty(n_damping: int, n_bedding: int) -> dict[str, Any]:
    nan = np.nan
    return {
        "table1_growth_rate": np.full((1, 0), nan),
        "table1_frequency": np.full((1, 0), nan),
        "table1_growth_rate_tolerance": np.full((1, 0), nan),
        "least_stable_growth_rate": [nan],
        "least_stable_frequency": [nan],
        "valid": np.array([-1], np.int8),
        "premise_margin": np.full((1, len(PREMISE_NAMES)), nan),
        "failed_premises": np.array([""], dtype=object),
        "candidate_mode": np.array([-1]),
        "candidate_growth_rate": [nan],
        "candidate_frequency": [nan],
        "candidate_in_band": np.array([0], np.int8),
        "candidate_valid": np.array([-1], np.int8),
        "damping_growth_rate_change": [nan],
        "damping_frequency_change": [nan],
        "bedding_growth_rate_change": [nan],
        "damping_trend": np.array([0], np.int8),
        "bedding_trend": np.array([0], np.int8),
        "failed_points": np.array([0]),
        "s1": np.array([0], np.int8),
        "s2": np.array([0], np.int8),
        "s3": np.array([0], np.int8),
        "signatures_passed": np.array([0]),
        "passes": np.array([0], np.int8),
        "damping_growth_rate": np.full((1, n_damping, 0), nan),
        "damping_frequency": np.full((1, n_damping, 0), nan),
        "bedding_growth_rate": np.full((1, n_bedding, 0), nan),
        "bedding_frequency": np.full((1, n_bedding, 0), nan),
        "damping_candidate_growth_rate": np.full((1, n_damping), nan),
        "damping_candidate_frequency": np.full((1, n_damping), nan),
        "bedding_candidate_growth_rate": np.full((1, n_bedding), nan),
        "bedding_candidate_frequency": np.full((1, n_bedding), nan),
    }


def _reference(axis: Axis, base: Parameters) -> int:
    target = 1.0 if axis.relative else float(base[axis.keys[0]])
    return int(np.argmin(np.abs(np.asarray(axis.values) - target)))


def _evaluate(
    model: NipModel, overrides: Mapping[str, float], damping_axis: Axis, bedding_axis: Axis, criteria: Criteria
) -> dict[str, Any]:
    p = model.parameters(dict(overrides))
    eig = variant_eigenanalysis(model, p)
    lam, cond, _ = _modes(eig)
    order = np.argsort(lam.imag, kind="stable")
    lam, cond = lam[order], cond[order]
    tol = roundoff_tolerance(lam, cond)
    f = lam.imag / (2 * np.pi)
    worst = int(np.argmax(lam.real))
    checks = premises(model, p, frequencies_hz=np.array([abs(f[worst])]))
    valid, _ = validity(checks)
    margin = np.full(len(PREMISE_NAMES), np.nan)
    for name, check in checks.items():
        margin[PREMISE_NAMES.index(name)] = float(np.asarray(check.margin, float).reshape(-1)[0])
    failed = [name for name, check in checks.items() if not bool(np.all(check.holds))]
    j = _candidate(lam, criteria.band_hz)
    others_hold = all(bool(np.all(c.holds)) for name, c in checks.items() if name != "quasi_stationary_nip")
    own = quasi_stationary_margin(model, p, np.array([abs(f[j])])) if "quasi_stationary_nip" in checks else np.array([1.0])
    in_band = bool(criteria.band_hz[0] <= f[j] <= criteria.band_hz[1])
    s1 = in_band and bool(lam.real[j] > tol[j])

    def follow(axis: Axis) -> tuple[np.ndarray, np.ndarray, int, int]:
        lam_s, cond_s, shapes, ok = _along(model, p, overrides, axis)
        ref = _reference(axis, p)
        if not ok[ref]:  # the route fails at the sweep's Table 1 point although it succeeded at Table 1 itself
            lam_s[ref], cond_s[ref], ok[ref] = lam, cond, True
        lam_t, cond_t = _tracked(lam_s, cond_s, shapes, ref, ok)
        k = int(np.argmin(np.abs(lam_t[ref] - lam[j])))
        return lam_t, roundoff_tolerance(lam_t, cond_t)[:, k], k, int(np.count_nonzero(~ok))

    lam_d, tol_d, kd, failed_d = follow(damping_axis)
    lam_b, tol_b, kb, failed_b = follow(bedding_axis)
    ref_d = _reference(damping_axis, p)
    sigma_d, f_d = lam_d[:, kd].real, lam_d[:, kd].imag / (2 * np.pi)
    sigma_b, f_b = lam_b[:, kb].real, lam_b[:, kb].imag / (2 * np.pi)
    with np.errstate(divide="ignore", invalid="ignore"):
        df = float(np.nanmax(np.abs(f_d / f_d[ref_d] - 1.0))) if f_d[ref_d] != 0 else np.inf
    falls = trend_holds(sigma_d, tol_d, -1, criteria.trend)
    rises = trend_holds(sigma_b, tol_b, +1, criteria.trend)
    s2 = falls and df < criteria.frequency_tolerance
    s3 = rises
    flags = (s1, s2, s3)
    return {
        "table1_growth_rate": lam.real[None],
        "table1_frequency": f[None],
        "table1_growth_rate_tolerance": tol[None],
        "least_stable_growth_rate": [float(lam.real[worst])],
        "least_stable_frequency": [float(f[worst])],
        "valid": np.array([int(bool(np.all(valid)))], np.int8),
        "premise_margin": margin[None],
        "failed_premises": np.array([",".join(failed)], dtype=object),
        "candidate_mode": np.array([j]),
        "candidate_growth_rate": [float(lam.real[j])],
        "candidate_frequency": [float(f[j])],
        "candidate_in_band": np.array([int(in_band)], np.int8),
        "candidate_valid": np.array([int(others_hold and bool(np.all(own > 0)))], np.int8),
        "damping_growth_rate_change": [float(sigma_d[-1] - sigma_d[0])],
        "damping_frequency_change": [df],
        "bedding_growth_rate_change": [float(sigma_b[-1] - sigma_b[0])],
        "damping_trend": np.array([int(falls)], np.int8),
        "bedding_trend": np.array([int(rises)], np.int8),
        "failed_points": np.array([failed_d + failed_b]),
        "s1": np.array([int(s1)], np.int8),
        "s2": np.array([int(s2)], np.int8),
        "s3": np.array([int(s3)], np.int8),
        "signatures_passed": np.array([sum(flags)]),
        "passes": np.array([int(all(flags))], np.int8),
        "damping_growth_rate": lam_d.real[None],
        "damping_frequency": (lam_d.imag / (2 * np.pi))[None],
        "bedding_growth_rate": lam_b.real[None],
        "bedding_frequency": (lam_b.imag / (2 * np.pi))[None],
        "damping_candidate_growth_rate": sigma_d[None],
        "damping_candidate_frequency": f_d[None],
        "bedding_candidate_growth_rate": sigma_b[None],
        "bedding_candidate_frequency": f_b[None],
    }


def hypothesis_dataset(
    combination: str,
    *,
    model: str,
    overrides: Mapping[str, float],
    damping_axis: Axis,
    bedding_axis: Axis,
    criteria: Criteria,
) -> xr.Dataset:
    """One row of the hypothesis table: ``combination`` on ``model`` at ``overrides`` (Table 1 by default).

    Parameters
    ----------
    combination
        ``"faithful"`` or variant names joined by ``+`` (:func:`combination_name`).
    model
        The hypothesis model (``two-roller``).
    overrides
        Base parameter overrides (config ``models.<model>`` and ``hypotheses.parameters``).
    damping_axis, bedding_axis
        The axes of S2 and S3 (from the Figure 7 and 8 sweeps); the reference value (1 for a
        relative axis, the base value otherwise) is added if missing (:func:`with_reference`).
    criteria
        The signature criteria.

    Returns
    -------
    xarray.Dataset
        Kind ``hypotheses`` with dims ``combination`` (1), ``mode``, ``premise``,
        ``damping_value``, ``bedding_value``; ``made = 0`` and ``problem`` when the
        combination cannot be made (nothing evaluated).
    """
    names = combination_variants(combination)
    faithful = variant_model(model, ())
    base = faithful.parameters(dict(overrides))
    damping_axis = with_reference(damping_axis, 1.0 if damping_axis.relative else float(base[damping_axis.keys[0]]))
    bedding_axis = with_reference(bedding_axis, 1.0 if bedding_axis.relative else float(base[bedding_axis.keys[0]]))
    problem = combination_problem(model, names)
    data = _empty(damping_axis.values.size, bedding_axis.values.size)
    if problem is None:
        try:
            data = _evaluate(variant_model(model, names), overrides, damping_axis, bedding_axis, criteria)
        except ParameterError as exc:
            problem = f"the model refuses the point: {exc}"
    n_modes = np.shape(data["table1_growth_rate"])[-1]
    data = {
        **data,
        "variants": np.array(["+".join(names)], dtype=object),
        "made": np.array([int(problem is None)], np.int8),
        "problem": np.array([problem or ""], dtype=object),
    }
    coords = {
        "combination": np.array([combination], dtype=object),
        "mode": np.arange(n_modes),
        "premise": list(PREMISE_NAMES),
        "damping_value": damping_axis.values,
        "bedding_value": bedding_axis.values,
    }
    attrs = {
        "model": model,
        "parameters": base.as_floats(),
        "hypothesis_criteria": criteria.to_dict(),
        "damping_axis": damping_axis.to_dict(),
        "bedding_axis": bedding_axis.to_dict(),
        "mode_tracking": "from Table 1 outwards in both directions (calstudy.numerics.tracking), candidate never re-picked",
    }
    axes = [
        Variable(f"{key}_value", (f"{key}_value",), a.units, a.long_name)
        for key, a in (("damping", damping_axis), ("bedding", bedding_axis))
    ]
    return build_dataset("hypotheses", data, coords, attrs, variables=axes)


# -- the table ----------------------------------------------------------------------------------------------


def rank_key(row: Mapping[str, Any], ranking: Sequence[str], band: tuple[float, float]) -> tuple[float, ...]:
    """Sort key of a row (smaller: closer to the paper) under ``ranking`` (keys of :data:`RANKING_KEYS`).

    Rows not made sort last.

    >>> rows = [{"made": 1, "signatures_passed": 1, "valid": 1, "candidate_frequency": 30.0, "candidate_growth_rate": -1.0},
    ...         {"made": 1, "signatures_passed": 2, "valid": 0, "candidate_frequency": 20.0, "candidate_growth_rate": -2.0}]
    >>> [sorted(range(2), key=lambda i: rank_key(rows[i], r, (25.0, 35.0)))[0] for r in (["signatures"], ["valid"])]
    [1, 0]
    """
    bad = [k for k in ranking if k not in RANKING_KEYS]
    if bad:
        raise ValueError(f"ranking = {bad[0]!r} is not allowed: one of {', '.join(RANKING_KEYS)}")
    centre = 0.5 * (band[0] + band[1])

    def value(key: str) -> float:
        if key == "signatures":
            return -float(row["signatures_passed"])
        if key == "valid":
            return -float(row["valid"] == 1)
        if key == "band":
            f = float(row["candidate_frequency"])
            return abs(f - centre) if np.isfinite(f) else np.inf
        s = float(row["candidate_growth_rate"])
        return -s if np.isfinite(s) else np.inf

    return (0.0 if int(row["made"]) == 1 else 1.0, *(value(k) for k in ranking))


#: Per-combination scalars of the table (order of the CSV columns after ``combination``).
ROW_VARIABLES = (
    "variants",
    "made",
    "problem",
    "s1",
    "s2",
    "s3",
    "passes",
    "signatures_passed",
    "least_stable_growth_rate",
    "least_stable_frequency",
    "valid",
    "failed_premises",
    "candidate_growth_rate",
    "candidate_frequency",
    "candidate_in_band",
    "candidate_valid",
    "damping_growth_rate_change",
    "damping_frequency_change",
    "damping_trend",
    "bedding_growth_rate_change",
    "bedding_trend",
    "failed_points",
)


def hypothesis_rows(ds: xr.Dataset) -> list[dict[str, Any]]:
    """One mapping per combination: ``combination`` and :data:`ROW_VARIABLES` (and ``rank`` when merged)."""
    names = ["combination", *ROW_VARIABLES, *(["rank"] if "rank" in ds else [])]
    rows = []
    for i in range(ds.sizes["combination"]):
        row: dict[str, Any] = {}
        for name in names:
            value = ds[name].values[i]
            row[name] = value.item() if hasattr(value, "item") else value
        rows.append(row)
    return rows


def merge_hypotheses(parts: Sequence[xr.Dataset], ranking: Sequence[str]) -> xr.Dataset:
    """The per-combination datasets joined along ``combination`` (modes padded with NaN) and ranked.

    Adds ``rank`` (1: closest to the paper under ``ranking``) and the attributes ``best`` (the
    first-ranked combination passing S1–S3, ``""`` if none), ``closest`` (the first-ranked of
    all, when none passes; else ``""``) and ``ranking``.
    """
    if not parts:
        raise ValueError("parts = [] is not allowed: give at least one hypotheses dataset")
    first = parts[0]
    for ds in parts[1:]:
        for key in ("damping_value", "bedding_value", "premise"):
            if not np.array_equal(ds[key].values, first[key].values):
                raise ValueError(f"combination {ds['combination'].values[0]!r}: {key} differs from the first dataset's")
    merged = xr.concat(list(parts), dim="combination", join="outer", data_vars="minimal", coords="minimal", compat="override")
    # string and flag variables keep their type; numbers padded where a combination has fewer modes
    band = tuple(decode_attribute(first, "hypothesis_criteria")["band_hz"])
    rows = hypothesis_rows(merged)
    order = sorted(range(len(rows)), key=lambda i: rank_key(rows[i], ranking, band))
    rank = np.empty(len(rows), dtype=int)
    rank[order] = np.arange(1, len(rows) + 1)
    merged["rank"] = xr.Variable(("combination",), rank, DATASETS["hypotheses"]["rank"].attrs())
    passing = [i for i in order if rows[i]["passes"] == 1]
    merged.attrs["best"] = str(rows[passing[0]]["combination"]) if passing else ""
    merged.attrs["closest"] = "" if passing else str(rows[order[0]]["combination"])
    merged.attrs["ranking"] = ",".join(ranking)
    for key in list(merged.attrs):
        if key in ("history", "config_sha256", "calstudy_version", "package_versions", "Conventions"):
            del merged.attrs[key]
    return merged
