"""The paper's statements about Figures 6–8, judged from the stored datasets.

One idea: judging the paper's five statements about Figures 6–8 — the verdicts and their
reason codes, the criteria (:class:`ClaimSettings`), the readings of a sweep dataset the
judgements share (its axis, reference point, round-off bound, crossings and validity), and one
function per statement.

Sec. 3 of the paper says, about the two-roller model at Table 1 values:

1. "higher damping in the bearings has a stabilizing effect" (Figures 6, 7);
2. "the eigenfrequencies of the system remain almost unchanged" (Figures 6, 7);
3. "higher stiffness [k_by] has a destabilizing effect" (Figure 8);
4. the unstable mode lies near 30 Hz (Sec. 2: "the resulting unstable mode of
   approximately 30 Hz"; Sec. 3: "self-excitation mechanism");
5. "another pair of complex conjugate eigenvalues in the range of 200 Hz which has a
   negative real part".

Each function below takes the linear-stage datasets (layout of
:func:`calstudy.studies.sweep.assemble_linear`) or the nominal dataset
(:func:`calstudy.studies.sweep.nominal_dataset`) and returns a :class:`Claim`: a verdict
(:data:`REPRODUCED`, :data:`PARTLY`, :data:`NOT_REPRODUCED`; :data:`NOT_JUDGED` is kept
for a claim whose data are missing), the reasons as codes (:data:`REASONS`) and the
evidence numbers by name. No sentences: the words are made from these by
:mod:`calstudy.text.claims`. The criteria are declared in :class:`ClaimSettings` (config
``claims:``) and fixed before the results are looked at. A growth rate whose magnitude
is below the round-off bound ``100 ε κ |λ|`` (``growth_rate_tolerance``) counts as zero.

Validity (issue 8): every claim carries whether the point it cites lies in the model's
valid domain (the datasets' ``valid``, ``premise_margin`` and ``critical_min_margin``,
:mod:`calstudy.physics.premises`): the numbers ``valid_at_reference``,
``min_margin_at_reference`` and ``failed_premises_at_reference`` (None / ``[]`` for a
dataset without validity variables), per crossing ``valid`` and ``min_margin``, and the
counts of unstable grid points inside and outside the valid domain. An instability is
judged by the validity of its own mode (``mode_valid``: the quasi-stationary premise with
that mode's period, every other premise at the point; the point's ``valid`` where a dataset
has no ``mode_valid``). A claim is never judged :data:`REPRODUCED` from an instability
outside the valid domain: ``instability_outside_valid_domain`` caps the verdict at
:data:`PARTLY`. The other codes of :data:`VALIDITY_REASONS` inform without changing the
verdict: ``reference_outside_valid_domain`` (a premise fails at the cited point, for some
mode), ``crossing_outside_valid_domain`` (a cited critical value lies outside). The codes
appear only where a premise fails.

Examples
--------
>>> import numpy as np, xarray as xr
>>> d = np.linspace(0.0, 2.0, 5)
>>> ds = xr.Dataset(
...     {"growth_rate": (("d_scale", "mode"), -np.outer(d, [0.03, 0.01]), {"units": "1/s", "long_name": "σ"}),
...      "frequency": (("d_scale", "mode"), np.tile([17.0, 30.0], (5, 1)), {"units": "Hz", "long_name": "f"})},
...     coords={"d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"}), "mode": [0, 1]})
>>> c = damping_stabilises(ds)
>>> c.verdict, c.reasons
('reproduced', ('sigma_max_falls', 'monotone', 'every_mode_falls', 'nothing_unstable'))
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import xarray as xr

import calstudy.data  # noqa: F401  (registers the ds.calstudy accessor)

__all__ = [
    "NOT_JUDGED",
    "NOT_REPRODUCED",
    "PARTLY",
    "REASONS",
    "REPRODUCED",
    "VALIDITY_REASONS",
    "VERDICTS",
    "Claim",
    "ClaimSettings",
    "Verdict",
    "damping_barely_moves_frequencies",
    "damping_stabilises",
    "evaluate_claims",
    "high_pair_stable",
    "stiffness_destabilises",
    "unstable_mode_near_30hz",
]

#: A claim's verdict.
Verdict = Literal["reproduced", "partly", "not reproduced", "not judged"]
REPRODUCED: Verdict = "reproduced"
PARTLY: Verdict = "partly"
NOT_REPRODUCED: Verdict = "not reproduced"
NOT_JUDGED: Verdict = "not judged"
#: Every verdict, from best to worst.
VERDICTS: tuple[Verdict, ...] = (REPRODUCED, PARTLY, NOT_REPRODUCED, NOT_JUDGED)

#: Reason codes of the validity of the cited points (appended to a claim's reasons, only where a premise fails).
VALIDITY_REASONS: tuple[str, ...] = (
    "reference_outside_valid_domain",
    "instability_outside_valid_domain",
    "crossing_outside_valid_domain",
)

#: Reason codes a :class:`Claim` may carry, by claim number.
REASONS: dict[int, tuple[str, ...]] = {
    1: (
        "sigma_max_falls",
        "sigma_max_does_not_fall",
        "monotone",
        "not_monotone",
        "every_mode_falls",
        "some_modes_fall",
        "no_mode_falls",
        "nothing_unstable",
    ),
    2: ("every_mode_within", "some_modes_within", "no_mode_within"),
    3: (
        "sigma_max_rises",
        "sigma_max_falls",
        "sigma_max_unchanged",
        "monotone",
        "not_monotone",
        "significant",
        "negligible",
        "becomes_unstable",
        "some_mode_rises_significantly",
    ),
    4: ("unstable_mode_in_band", "unstable_mode_outside_band", "least_stable_in_band", "least_stable_outside_band"),
    5: ("no_mode_in_band", "every_mode_in_band_stable", "a_mode_in_band_not_stable"),
}
REASONS = {k: (*v, *VALIDITY_REASONS) for k, v in REASONS.items()}


@dataclass(frozen=True)
class Claim:
    """One statement of the paper and what the datasets say about it.

    The paper's statement and where it makes it are words: see
    :func:`calstudy.text.claims.statement` and :func:`calstudy.text.claims.source`.

    Attributes
    ----------
    number
        1–5, as in the module docstring.
    verdict
        One of :data:`VERDICTS`.
    reasons
        Codes (:data:`REASONS` of this claim) of the criteria that decided the verdict.
    numbers
        The evidence numbers by name (measured quantities, labels and axes read from the
        datasets, the criteria applied); the keys of each claim are listed in its function.
    """

    number: int
    verdict: Verdict
    reasons: tuple[str, ...] = ()
    numbers: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class ClaimSettings:
    """Criteria of the verdicts (config ``claims:``).

    Attributes
    ----------
    frequency_tolerance
        Largest relative frequency change over the damping sweep that is "almost unchanged".
    significant_change
        A change of a growth rate over a sweep smaller than this fraction of its magnitude at
        the reference point is negligible.
    unstable_mode_band_hz, high_pair_band_hz
        What "near 30 Hz" and "in the range of 200 Hz" mean.
    """

    frequency_tolerance: float = 0.01
    significant_change: float = 0.1
    unstable_mode_band_hz: tuple[float, float] = (25.0, 35.0)
    high_pair_band_hz: tuple[float, float] = (150.0, 250.0)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any] | None) -> ClaimSettings:
        """From the config's ``claims:`` section (unknown keys such as ``nominal_model`` ignored)."""
        m = dict(mapping or {})
        out = cls()
        kw: dict[str, Any] = {}
        for key in ("frequency_tolerance", "significant_change"):
            if key in m:
                kw[key] = float(m[key])
        for key in ("unstable_mode_band_hz", "high_pair_band_hz"):
            if key in m:
                lo, hi = (float(v) for v in m[key])
                kw[key] = (lo, hi)
        return cls(**{**out.__dict__, **kw})


# -- reading the datasets -------------------------------------------------------------


def _axis(ds: xr.Dataset) -> str:
    axes = [d for d in ds["growth_rate"].dims if d != "mode"]
    if len(axes) != 1:
        raise ValueError(f"a 1-D sweep dataset is needed, got growth_rate dims {ds['growth_rate'].dims}")
    return axes[0]


def _ascending(ds: xr.Dataset) -> tuple[xr.Dataset, str]:
    """The sweep in ascending order of its axis, and the axis: every statement reads the same
    whichever way the sweep was declared (``start > stop`` gives the same verdicts and numbers).

    Raises
    ------
    ValueError
        For a degenerate sweep (fewer than two distinct axis values): no trend, slope or
        change can be judged (the configuration check refuses such sweeps by key).
    """
    axis = _axis(ds)
    values = np.asarray(ds[axis].values, float)
    if np.unique(values[np.isfinite(values)]).size < 2:
        raise ValueError(
            f"sweep {ds.attrs.get('sweep', '?')!r}: axis {axis} has {np.unique(values).size} distinct value(s); "
            "a claim needs at least two"
        )
    return ds.sortby(axis), axis


def _reference(ds: xr.Dataset, axis: str) -> int:
    v = np.asarray(ds[axis].values, float)
    ref = ds.calstudy.get("reference_point", {})
    return int(np.argmin(np.abs(v - float(ref[axis])))) if axis in ref else len(v) // 2


def _tolerance(ds: xr.Dataset) -> np.ndarray:
    """Round-off bound on σ per value (zero where the dataset has no way to tell)."""
    sigma = np.asarray(ds["growth_rate"].values, float)
    if "growth_rate_tolerance" in ds:
        return np.asarray(ds["growth_rate_tolerance"].transpose(*ds["growth_rate"].dims).values, float)
    if "condition_number" in ds and "frequency" in ds:
        lam = np.hypot(sigma, 2.0 * math.pi * np.asarray(ds["frequency"].values, float))
        return 100.0 * np.finfo(float).eps * np.asarray(ds["condition_number"].values, float) * lam
    return np.zeros_like(sigma)


def _labels(ds: xr.Dataset) -> list[str]:
    if "mode_label" in ds:
        return [str(v) for v in ds["mode_label"].values]
    return [f"mode {int(m)}" for m in ds["mode"].values]


def _axis_name(ds: xr.Dataset, axis: str) -> str:
    return str(ds[axis].attrs.get("long_name", axis))


def _stability_counts(smax: np.ndarray, tol: np.ndarray) -> tuple[int, int]:
    """Number of grid points with σ_max > round-off (unstable) and with |σ_max| ≤ round-off (marginal)."""
    return int(np.sum(smax > tol)), int(np.sum(np.abs(smax) <= tol))


def _crossings(ds: xr.Dataset, labels: list[str]) -> list[dict[str, Any]]:
    """Root-found zero crossings of σ per mode: ``mode_label``, ``value``, ``frequency_hz``, and
    the validity at the crossing: ``min_margin`` (smallest premise margin at the critical value)
    and ``valid`` (None where the dataset has no ``critical_min_margin``)."""
    if "critical_value" not in ds:
        return []
    cv = np.asarray(ds["critical_value"].values, float)
    cf = np.asarray(ds["critical_frequency"].values, float) if "critical_frequency" in ds else np.full(cv.shape, np.nan)
    cm = np.asarray(ds["critical_min_margin"].values, float) if "critical_min_margin" in ds else None
    return [
        {
            "mode_label": labels[j],
            "value": float(cv[j]),
            "frequency_hz": float(cf[j]),
            "min_margin": None if cm is None else float(cm[j]),
            "valid": None if cm is None else bool(cm[j] > 0),
        }
        for j in range(len(cv))
        if np.isfinite(cv[j])
    ]


def _point_validity(ds: xr.Dataset, index: Mapping[str, int] | None = None) -> dict[str, Any]:
    """Validity of one point of a dataset (``index``: axis -> position; None: a nominal dataset).

    ``valid_at_reference`` (bool, None without validity variables), ``min_margin_at_reference``
    (smallest premise margin, None without them) and ``failed_premises_at_reference`` (names).
    """
    if "valid" not in ds or "premise_margin" not in ds:
        return {"valid_at_reference": None, "min_margin_at_reference": None, "failed_premises_at_reference": []}
    margin = ds["premise_margin"].isel(index or {}).transpose(..., "premise")
    m = np.asarray(margin.values, float)
    names = [str(v) for v in ds["premise"].values]
    return {
        "valid_at_reference": bool(np.asarray(ds["valid"].isel(index or {}).values)),
        "min_margin_at_reference": float(np.min(m)),
        "failed_premises_at_reference": [n for n, v in zip(names, m, strict=True) if not v > 0],
    }


def _valid_points(ds: xr.Dataset, axis_dims: tuple[str, ...]) -> np.ndarray | None:
    """``valid`` over the grid in ``axis_dims`` order as bool (None: no validity variables)."""
    if "valid" not in ds:
        return None
    return np.asarray(ds["valid"].transpose(*axis_dims).values).astype(bool)


def _mode_valid(ds: xr.Dataset, dims: tuple[str, ...]) -> np.ndarray | None:
    """Validity per grid point and mode in ``dims`` order (``mode`` last): ``mode_valid``, else the
    point's ``valid`` for every mode; None without validity variables."""
    if "mode_valid" in ds:
        return np.asarray(ds["mode_valid"].transpose(*dims).values).astype(bool)
    if "valid" in ds:
        point = np.asarray(ds["valid"].transpose(*dims[:-1]).values).astype(bool)
        return np.broadcast_to(point[..., None], tuple(ds.sizes[d] for d in dims))
    return None


def _unstable_split(sigma: np.ndarray, tol: np.ndarray, ds: xr.Dataset, dims: tuple[str, ...]) -> dict[str, Any]:
    """Unstable grid points (σ > round-off in some mode; ``sigma``, ``tol`` in ``dims`` order) with
    an unstable mode inside the valid domain, and those whose every unstable mode lies outside it
    (None without validity variables); ``valid_points``: points where every premise holds."""
    modes_ok = _mode_valid(ds, dims)
    if modes_ok is None:
        return {"unstable_valid_points": None, "unstable_invalid_points": None, "valid_points": None}
    unstable_modes = sigma > tol
    unstable = np.any(unstable_modes, axis=-1)
    inside = np.any(unstable_modes & modes_ok, axis=-1)
    valid = _valid_points(ds, dims[:-1])
    return {
        "unstable_valid_points": int(np.sum(inside)),
        "unstable_invalid_points": int(np.sum(unstable & ~inside)),
        "valid_points": int(np.sum(valid)) if valid is not None else None,
    }


def _cap(verdict: Verdict, reasons: list[str], code: str = "instability_outside_valid_domain") -> Verdict:
    """Append validity reason ``code`` and cap a :data:`REPRODUCED` verdict at :data:`PARTLY`."""
    if code not in reasons:
        reasons.append(code)
    return PARTLY if verdict == REPRODUCED else verdict


def _note(reasons: list[str], where: Mapping[str, Any]) -> None:
    """Append ``reference_outside_valid_domain`` where a premise fails at the cited point (no cap)."""
    if where["valid_at_reference"] is False:
        reasons.append("reference_outside_valid_domain")


def _reference_index(ds: xr.Dataset, axis: str) -> dict[str, int]:
    return {axis: _reference(ds, axis)}


# -- the claims ------------------------------------------------------------------------------


def damping_stabilises(ds: xr.Dataset, settings: ClaimSettings | None = None) -> Claim:
    """Claim 1: σ falls as all bearing dampings grow (dataset: the damping sweep).

    Numbers: ``sigma_max_first``, ``sigma_max_last`` (1/s) and their round-off bounds
    ``tolerance_first``, ``tolerance_last``; ``monotone``; per mode ``slopes`` (least-squares
    dσ/dx, 1/s per unit of the axis) and ``mode_falls``; ``nonlinearity`` (largest distance of
    σ from its straight-line fit, relative to max abs(σ)); ``unstable_points``,
    ``marginal_points``, ``points``; ``crossings`` (see :func:`_crossings`); the axis
    (``axis``, ``axis_name``, ``axis_first``, ``axis_last``) and the mode ``labels``; validity
    (:func:`_point_validity` at the reference point, ``unstable_valid_points``,
    ``unstable_invalid_points``, ``valid_points``).
    """
    ds, axis = _ascending(ds)
    x = np.asarray(ds[axis].values, float)
    sigma = np.asarray(ds["growth_rate"].transpose(axis, "mode").values, float)
    tol = _tolerance(ds)
    labels = _labels(ds)
    smax = sigma.max(axis=1)
    tmax = np.take_along_axis(tol, sigma.argmax(axis=1)[:, None], axis=1)[:, 0]
    noise = tmax[1:] + tmax[:-1]
    change = float(smax[-1] - smax[0])
    monotone = bool(np.all(np.diff(smax) <= noise))
    falls = bool(change < -(tmax[0] + tmax[-1]))
    mode_falls = [
        bool(np.all(np.diff(sigma[:, j]) <= tol[1:, j] + tol[:-1, j]) and sigma[-1, j] < sigma[0, j] - tol[0, j] - tol[-1, j])
        for j in range(sigma.shape[1])
    ]
    fits = [np.polyfit(x, sigma[:, j], 1) if len(x) > 1 else np.array([math.nan, math.nan]) for j in range(sigma.shape[1])]
    slopes = [float(f[0]) for f in fits]
    scale = float(np.nanmax(np.abs(sigma))) or 1.0
    # how far σ is from a straight line in the swept value (0: exactly linear), relative to max |σ|
    nonlinearity = max(float(np.nanmax(np.abs(sigma[:, j] - np.polyval(fits[j], x)))) / scale for j in range(sigma.shape[1]))
    unstable, marginal = _stability_counts(smax, tmax)
    if falls and monotone and all(mode_falls):
        verdict = REPRODUCED
    elif falls or any(mode_falls):
        verdict = PARTLY
    else:
        verdict = NOT_REPRODUCED
    reasons = [
        "sigma_max_falls" if falls else "sigma_max_does_not_fall",
        "monotone" if monotone else "not_monotone",
        "every_mode_falls" if all(mode_falls) else "some_modes_fall" if any(mode_falls) else "no_mode_falls",
    ]
    if verdict == REPRODUCED and unstable == 0:
        reasons.append("nothing_unstable")
    where = _point_validity(ds, _reference_index(ds, axis))
    crossings = _crossings(ds, labels)
    _note(reasons, where)
    if any(c["valid"] is False for c in crossings):
        reasons.append("crossing_outside_valid_domain")
    return Claim(
        number=1,
        verdict=verdict,
        reasons=tuple(reasons),
        numbers={
            **where,
            **_unstable_split(sigma, tol, ds, (axis, "mode")),
            "sigma_max_first": float(smax[0]),
            "sigma_max_last": float(smax[-1]),
            "tolerance_first": float(tmax[0]),
            "tolerance_last": float(tmax[-1]),
            "monotone": monotone,
            "slopes": slopes,
            "mode_falls": mode_falls,
            "nonlinearity": nonlinearity,
            "unstable_points": unstable,
            "marginal_points": marginal,
            "points": len(x),
            "crossings": crossings,
            "axis": axis,
            "axis_name": _axis_name(ds, axis),
            "axis_first": float(x[0]),
            "axis_last": float(x[-1]),
            "labels": labels,
        },
    )


def damping_barely_moves_frequencies(ds: xr.Dataset, settings: ClaimSettings | None = None) -> Claim:
    """Claim 2: the frequencies stay within ``frequency_tolerance`` over the damping sweep.

    Numbers: per mode ``relative_change``, ``absolute_change_hz`` (largest change from the
    value at the reference point) and ``within``; ``frequency_tolerance``; ``axis_name``,
    ``axis_min``, ``axis_max``; ``labels``; validity at the reference point (:func:`_point_validity`).
    """
    s = settings or ClaimSettings()
    ds, axis = _ascending(ds)
    f = np.asarray(ds["frequency"].transpose(axis, "mode").values, float)
    ref = _reference(ds, axis)
    labels = _labels(ds)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.nanmax(np.abs(f - f[ref]), axis=0) / np.abs(f[ref])
    absolute = np.nanmax(np.abs(f - f[ref]), axis=0)
    within = [bool(r <= s.frequency_tolerance) for r in rel]
    verdict = REPRODUCED if all(within) else PARTLY if any(within) else NOT_REPRODUCED
    reasons = ["every_mode_within" if all(within) else "some_modes_within" if any(within) else "no_mode_within"]
    where = _point_validity(ds, _reference_index(ds, axis))
    _note(reasons, where)
    x = np.asarray(ds[axis].values, float)
    return Claim(
        number=2,
        verdict=verdict,
        reasons=tuple(reasons),
        numbers={
            **where,
            "relative_change": [float(r) for r in rel],
            "absolute_change_hz": [float(a) for a in absolute],
            "within": within,
            "frequency_tolerance": s.frequency_tolerance,
            "axis_name": _axis_name(ds, axis),
            "axis_min": float(x.min()),
            "axis_max": float(x.max()),
            "labels": labels,
        },
    )


def stiffness_destabilises(ds: xr.Dataset, settings: ClaimSettings | None = None) -> Claim:
    """Claim 3: σ_max rises with the bedding stiffness k_by (dataset: the bedding sweep).

    Numbers: ``sigma_max_first``, ``sigma_max_last``, ``change`` (1/s); ``relative_change``
    (abs(change) over abs(σ_max) at the reference point) against ``significant_change``;
    per mode ``mode_change`` (σ at the end minus σ at the start, 1/s) and
    ``mode_relative_change``; ``least_stable_label`` (at the reference point);
    ``unstable_points``, ``points``; ``axis_name``, ``axis_first``, ``axis_last``; ``labels``;
    validity (:func:`_point_validity` at the reference point, ``unstable_valid_points``,
    ``unstable_invalid_points``, ``valid_points``). Where the sweep becomes unstable only at points
    outside the valid domain the verdict is capped at :data:`PARTLY`.
    """
    s = settings or ClaimSettings()
    ds, axis = _ascending(ds)
    x = np.asarray(ds[axis].values, float)
    sigma = np.asarray(ds["growth_rate"].transpose(axis, "mode").values, float)
    tol = _tolerance(ds)
    labels = _labels(ds)
    ref = _reference(ds, axis)
    smax = sigma.max(axis=1)
    tmax = np.take_along_axis(tol, sigma.argmax(axis=1)[:, None], axis=1)[:, 0]
    change = float(smax[-1] - smax[0])
    noise = float(tmax[0] + tmax[-1])
    rises = change > noise
    monotone = bool(np.all(np.diff(smax) >= -(tmax[1:] + tmax[:-1])))
    scale = abs(float(smax[ref])) or 1.0
    relative = abs(change) / scale
    significant = bool(relative >= s.significant_change)
    unstable, _ = _stability_counts(smax, tmax)
    becomes_unstable = bool(unstable > 0 and smax[0] <= tmax[0])
    mode_change = sigma[-1] - sigma[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        mode_rel = np.abs(mode_change) / np.where(sigma[ref] != 0, np.abs(sigma[ref]), 1.0)
    mode_rises_significantly = [bool(mode_change[j] > 0 and mode_rel[j] >= s.significant_change) for j in range(len(labels))]
    least = int(np.argmax(sigma[ref]))
    if rises and monotone and (significant or becomes_unstable):
        verdict = REPRODUCED
    elif rises or any(mode_rises_significantly):
        verdict = PARTLY
    else:
        verdict = NOT_REPRODUCED
    reasons = [
        "sigma_max_rises" if rises else "sigma_max_falls" if change < -noise else "sigma_max_unchanged",
        "monotone" if monotone else "not_monotone",
        "significant" if significant else "negligible",
    ]
    if becomes_unstable:
        reasons.append("becomes_unstable")
    if any(mode_rises_significantly):
        reasons.append("some_mode_rises_significantly")
    split = _unstable_split(sigma, tol, ds, (axis, "mode"))
    where = _point_validity(ds, _reference_index(ds, axis))
    if becomes_unstable and split["unstable_valid_points"] == 0:
        # every unstable mode breaks a premise: the verdict may not rest on that instability
        verdict = _cap(verdict, reasons)
    _note(reasons, where)
    return Claim(
        number=3,
        verdict=verdict,
        reasons=tuple(reasons),
        numbers={
            **where,
            **split,
            "sigma_max_first": float(smax[0]),
            "sigma_max_last": float(smax[-1]),
            "change": change,
            "relative_change": float(relative),
            "significant_change": s.significant_change,
            "mode_change": [float(c) for c in mode_change],
            "mode_relative_change": [float(r) for r in mode_rel],
            "least_stable_label": labels[least],
            "unstable_points": unstable,
            "points": len(x),
            "axis_name": _axis_name(ds, axis),
            "axis_first": float(x[0]),
            "axis_last": float(x[-1]),
            "labels": labels,
        },
    )


def _bearing_decay_rates(nominal: xr.Dataset) -> dict[str, float]:
    """``-d/(2m)`` of each bearing from the nominal dataset's ``parameters`` attribute (empty if absent)."""
    p = nominal.calstudy.get("parameters", {})
    out = {}
    for dof in [str(d) for d in nominal["dof"].values] if "dof" in nominal.coords else []:
        axis, roller = dof[0], dof[1:]
        m, d = p.get(f"m{roller}"), p.get(f"d{roller}{axis}")
        if m and d is not None:
            out[f"{dof} bearing"] = -float(d) / (2.0 * float(m))
    return out


def _in_band(f: float, band: tuple[float, float]) -> bool:
    return band[0] <= f <= band[1]


def unstable_mode_near_30hz(
    nominal: xr.Dataset, settings: ClaimSettings | None = None, sweeps: Mapping[str, xr.Dataset] | None = None
) -> Claim:
    """Claim 4: at the nominal point an unstable mode exists, near 30 Hz.

    ``sweeps`` (optional, by name) adds whether any of their grid points is unstable.

    Numbers: per mode ``growth_rate`` (1/s), ``frequency_hz``; ``unstable_modes``
    (positions), ``least_stable_mode``; ``band`` (Hz) and ``least_stable_in_band``;
    ``bearing_decay_rates`` (``-d/(2m)`` by bearing, 1/s); ``sweeps``: by name
    ``unstable_points``, ``points``, ``sigma_max`` and its round-off bound
    ``sigma_max_tolerance``, ``unstable_valid_points``, ``unstable_invalid_points``,
    ``valid_points`` and ``sigma_max_valid`` (largest σ inside the valid domain, NaN if no
    point is valid); ``model``; ``labels``; validity of the nominal point
    (:func:`_point_validity`), ``mode_valid`` per mode and ``unstable_valid_modes``. An unstable
    mode outside the valid domain is not "reproduced".
    """
    s = settings or ClaimSettings()
    sigma = np.asarray(nominal["growth_rate"].values, float)
    f = np.asarray(nominal["frequency"].values, float)
    tol = _tolerance(nominal)
    labels = _labels(nominal)
    unstable = [j for j in range(len(sigma)) if sigma[j] > tol[j]]
    least = int(np.argmax(sigma))
    band = s.unstable_mode_band_hz
    if unstable:
        worst = max(unstable, key=lambda j: sigma[j])
        in_band = _in_band(f[worst], band)
        verdict = REPRODUCED if in_band else PARTLY
        reason = "unstable_mode_in_band" if in_band else "unstable_mode_outside_band"
    else:
        # nothing self-excites: the claim's substance is not there, whichever band the least
        # stable mode lies in (the evidence says where it lies)
        in_band = _in_band(f[least], band)
        verdict = NOT_REPRODUCED
        reason = "least_stable_in_band" if in_band else "least_stable_outside_band"
    reasons = [reason]
    where = _point_validity(nominal)
    modes_ok = _mode_valid(nominal, ("mode",))
    unstable_valid = [j for j in unstable if modes_ok is None or modes_ok[j]]
    if unstable and not unstable_valid:
        verdict = _cap(verdict, reasons)
    elif unstable and verdict == REPRODUCED and not _in_band(f[max(unstable_valid, key=lambda j: sigma[j])], band):
        verdict = _cap(verdict, reasons)  # the valid instability lies outside the band
    _note(reasons, where)
    sweep_numbers = {}
    for name, ds in (sweeps or {}).items():
        sig = np.asarray(ds["growth_rate"].values, float)
        tl = _tolerance(ds)
        k = np.unravel_index(int(np.nanargmax(sig)), sig.shape)
        dims = tuple(ds["growth_rate"].dims)
        ok = _mode_valid(ds, dims)
        sweep_numbers[name] = {
            "unstable_points": int(np.sum(np.any(sig > tl, axis=-1))),
            "points": int(np.prod(sig.shape[:-1])),
            "sigma_max": float(sig[k]),
            "sigma_max_tolerance": float(tl[k]),
            **_unstable_split(sig, tl, ds, dims),
            "sigma_max_valid": None if ok is None else float(np.max(sig[ok])) if np.any(ok) else math.nan,
        }
    return Claim(
        number=4,
        verdict=verdict,
        reasons=tuple(reasons),
        numbers={
            **where,
            "unstable_valid_modes": unstable_valid,
            "mode_valid": None if modes_ok is None else [bool(v) for v in modes_ok],
            "growth_rate": [float(v) for v in sigma],
            "frequency_hz": [float(v) for v in f],
            "unstable_modes": unstable,
            "least_stable_mode": least,
            "least_stable_in_band": _in_band(f[least], band),
            "band": band,
            "bearing_decay_rates": _bearing_decay_rates(nominal),
            "sweeps": sweep_numbers,
            "model": str(nominal.attrs.get("model", "")),
            "labels": labels,
        },
    )


def high_pair_stable(
    nominal: xr.Dataset, settings: ClaimSettings | None = None, sweeps: Mapping[str, xr.Dataset] | None = None
) -> Claim:
    """Claim 5: a further pair in the range of 200 Hz has a negative real part (at the nominal point).

    Numbers: ``modes_in_band`` (positions) with their ``frequency_hz`` and ``growth_rate``;
    ``band`` (Hz); ``all_frequency_hz`` (every mode); ``labels``; ``sweeps``: one entry per
    one-axis sweep and mode in the band at its reference point, with ``sweep``,
    ``mode`` (position), ``sigma_min``, ``sigma_max`` (1/s), ``negative_points``, ``points``;
    validity of the nominal point (:func:`_point_validity`) and ``mode_valid`` of the modes in the band.
    """
    s = settings or ClaimSettings()
    band = s.high_pair_band_hz
    sigma = np.asarray(nominal["growth_rate"].values, float)
    f = np.asarray(nominal["frequency"].values, float)
    tol = _tolerance(nominal)
    inside = [j for j in range(len(f)) if _in_band(f[j], band)]
    stable = [j for j in inside if sigma[j] < -tol[j]]
    if not inside:
        verdict, reason = NOT_REPRODUCED, "no_mode_in_band"
    elif len(stable) == len(inside):
        verdict, reason = REPRODUCED, "every_mode_in_band_stable"
    else:
        verdict, reason = NOT_REPRODUCED, "a_mode_in_band_not_stable"
    reasons = [reason]
    where = _point_validity(nominal)
    _note(reasons, where)
    modes_ok = _mode_valid(nominal, ("mode",))
    in_sweeps = []
    for name, ds in (sweeps or {}).items():
        if len(ds["growth_rate"].dims) != 2:
            continue
        axis = _axis(ds)
        ref = _reference(ds, axis)
        fr = np.asarray(ds["frequency"].transpose(axis, "mode").values, float)
        sig = np.asarray(ds["growth_rate"].transpose(axis, "mode").values, float)
        tl = _tolerance(ds)
        for j in range(fr.shape[1]):
            if _in_band(fr[ref, j], band):
                in_sweeps.append(
                    {
                        "sweep": name,
                        "mode": j,
                        "sigma_min": float(sig[:, j].min()),
                        "sigma_max": float(sig[:, j].max()),
                        "negative_points": int(np.sum(sig[:, j] < -tl[:, j])),
                        "points": len(sig),
                    }
                )
    return Claim(
        number=5,
        verdict=verdict,
        reasons=tuple(reasons),
        numbers={
            **where,
            "modes_in_band": inside,
            "mode_valid": None if modes_ok is None else [bool(modes_ok[j]) for j in inside],
            "frequency_hz": [float(f[j]) for j in inside],
            "growth_rate": [float(sigma[j]) for j in inside],
            "band": band,
            "all_frequency_hz": [float(v) for v in f],
            "labels": _labels(nominal),
            "sweeps": in_sweeps,
        },
    )


def evaluate_claims(
    damping: xr.Dataset,
    bedding: xr.Dataset,
    nominal: xr.Dataset,
    settings: ClaimSettings | Mapping[str, Any] | None = None,
) -> list[Claim]:
    """All five claims: ``damping`` (Figures 6/7 sweep), ``bedding`` (Figure 8 sweep), ``nominal`` (two-roller)."""
    s = settings if isinstance(settings, ClaimSettings) else ClaimSettings.from_mapping(settings)
    sweeps = {
        damping.attrs.get("sweep", "damping"): _ascending(damping)[0],
        bedding.attrs.get("sweep", "bedding"): _ascending(bedding)[0],
    }
    return [
        damping_stabilises(damping, s),
        damping_barely_moves_frequencies(damping, s),
        stiffness_destabilises(bedding, s),
        unstable_mode_near_30hz(nominal, s, sweeps),
        high_pair_stable(nominal, s, sweeps),
    ]
