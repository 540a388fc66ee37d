"""Random stability scans: does the model self-excite anywhere in a wide parameter box?

The paper reports an unstable mode near 30 Hz at Table 1 values; the faithful
two-roller model is stable there (see ``docs/model.md``). This module asks the
broader question with a reproducible random scan over the design parameters
(log-uniform where a parameter spans decades) and classifies every sample as
stable, marginal (σ = 0 within round-off), *flutter* (a growing oscillation,
Im λ ≠ 0) or *divergence* (a growing real eigenvalue).

The bearing dampings are sampled too (issue 10): zero damping is *not* the
most unstable case of a circulatory system (Ziegler's destabilisation paradox,
:mod:`calstudy.studies.damping_paradox`). Each damping is log-uniform in
``[damping_low, damping_high] · d0`` (Table 1's d0) and zero with probability
``damping_zero_fraction``; ``damping_high = 0`` restores the undamped scan.
Every sample is re-evaluated with its dampings set to zero
(``max_growth_rate_undamped``); ``damping_only_unstable`` marks the samples that
grow only because of the damping. The premises of the model
(:mod:`calstudy.physics.premises`) are evaluated at every sample
(``premise_margin``, ``valid``; ``valid = -1`` where that module is not installed).

Examples
--------
>>> ds = random_stability_scan("two-roller", samples=50, seed=1, damping_high=0.0)
>>> int(ds["flutter"].sum()), int(ds["damping_only_unstable"].sum())
(0, 0)
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from calstudy.data.axes import Axis
from calstudy.data.schema import build_dataset, parameter_variable
from calstudy.numerics.eigen import Eigenanalysis, eigenanalysis, least_stable_frequency_hz
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import Parameters
from calstudy.studies.damping_paradox import TABLE1_DAMPING, premise_check

__all__ = [
    "DAMPING_HIGH",
    "DAMPING_LOW",
    "DAMPING_ZERO_FRACTION",
    "SCAN_BOX",
    "SCAN_CLASSES",
    "random_stability_scan",
    "scan_classes",
]


def _range(key: str, low: float, high: float, log: bool) -> Axis:
    """One key's scanned range (absolute values; uniform in the logarithm where ``log``)."""
    return Axis.between(key, (key,), low, high, spacing="log" if log else "linear")


#: Scanned ranges, one key each (sampled uniformly on the axis: log-uniform on a log axis).
#: Slips get a random sign (driven or driving).
SCAN_BOX: dict[str, Axis] = {
    a.name: a
    for a in (
        _range("omega1", 2 * np.pi * 5.0, 2 * np.pi * 60.0, False),
        _range("omega2", 2 * np.pi * 5.0, 2 * np.pi * 60.0, False),
        _range("m2", 2000.0, 40000.0, True),
        _range("kby", 8.5e8, 8.5e12, True),
        _range("mu", 0.0, 0.9, False),
        _range("slip1", 1e-3, 1e-1, True),
        _range("slip2", 1e-3, 1e-1, True),
    )
}
_DAMPING_KEYS = ("d1x", "d1y", "d2x", "d2y", "dx", "dy")
#: The exclusive classes of a scan sample (:func:`scan_classes`), least to most unstable.
SCAN_CLASSES = ("stable", "marginal", "divergence", "flutter", "flutter and divergence")


#: Default damping sampling: log-uniform in [low, high] · d0, zero with this probability.
DAMPING_LOW = 1e-4
DAMPING_HIGH = 4.0
DAMPING_ZERO_FRACTION = 0.2


def _growth(model: NipModel, p: Parameters) -> tuple[Eigenanalysis, np.ndarray, np.ndarray]:
    eig = eigenanalysis(linearize(model, p))
    n = len(model.dofs)
    return eig, eig.eigenvalues[:, :n], eig.growth_rate_tolerance[:, :n]


def random_stability_scan(
    model_name: str,
    samples: int = 3000,
    seed: int = 0,
    *,
    damping_low: float = DAMPING_LOW,
    damping_high: float = DAMPING_HIGH,
    damping_zero_fraction: float = DAMPING_ZERO_FRACTION,
) -> xr.Dataset:
    """Classify ``samples`` random parameter points of ``model_name``, bearing dampings sampled too.

    Parameters
    ----------
    model_name, samples, seed
        Model, number of samples, random seed.
    damping_low, damping_high
        Range of each bearing damping relative to Table 1's d0 (log-uniform); ``damping_high = 0``:
        every damping zero (the undamped scan).
    damping_zero_fraction
        Probability that a damping is exactly zero.

    Raises
    ------
    ValueError
        A damping setting out of range, naming the key and the value.
    """
    if damping_high < 0 or (damping_high > 0 and not 0 < damping_low < damping_high):
        raise ValueError(
            f"damping_low = {damping_low}, damping_high = {damping_high} are not allowed: "
            "need damping_high = 0 or 0 < damping_low < damping_high"
        )
    if not 0.0 <= damping_zero_fraction <= 1.0:
        raise ValueError(f"damping_zero_fraction = {damping_zero_fraction} is not allowed: it must be in [0, 1]")
    model = get_model(model_name)
    keys = {s.key for s in model.specs} - set(model.premise_keys)  # premise-only keys (e.g. the sticking models' mu) not sampled
    rng = np.random.default_rng(seed)
    overrides: dict[str, np.ndarray] = {}
    for key, axis in SCAN_BOX.items():
        if key not in keys:
            continue
        vals = axis.from_unit(rng.random(samples))  # rng.uniform(start, stop) draws start + (stop - start) u, the same
        if key.startswith("slip"):
            vals = vals * rng.choice([-1.0, 1.0], samples)
        overrides[key] = vals
    damping_keys = [key for key in _DAMPING_KEYS if key in keys]
    # the damping draws come after the box's, so the box samples are those of the undamped scan
    for key in damping_keys:
        if damping_high > 0:
            axis = Axis.between(key, (key,), damping_low, damping_high, spacing="log", relative=True)
            d = axis.overrides({key: TABLE1_DAMPING}, axis.from_unit(rng.random(samples)))[key]
            d[rng.uniform(size=samples) < damping_zero_fraction] = 0.0
        else:
            d = np.zeros(samples)
        overrides[key] = d
    p = model.parameters(overrides)
    eig, lam, tol = _growth(model, p)
    growing = lam.real > tol
    flutter = np.any(growing & (lam.imag != 0.0), axis=-1)
    divergence = np.any(growing & (lam.imag == 0.0), axis=-1)
    marginal = ~(flutter | divergence) & np.any(np.abs(lam.real) <= tol, axis=-1)
    unstable = flutter | divergence
    undamped = lam.real.max(axis=-1)
    only = np.zeros(samples, dtype=bool)
    if damping_keys and np.any(unstable):
        idx = np.flatnonzero(unstable)
        sub = {k: np.asarray(v)[idx] for k, v in overrides.items()}
        sub.update({k: np.zeros(idx.size) for k in damping_keys})
        _, lam0, tol0 = _growth(model, model.parameters(sub))
        undamped[idx] = lam0.real.max(axis=-1)
        only[idx] = ~np.any(lam0.real > tol0, axis=-1)
    # a sample's validity judges its least stable mode (docs/premises.md)
    names, margins = premise_check(model, p, least_stable_frequency_hz(eig.eigenvalues[:, : len(model.dofs)])[:, None])
    valid = np.all(margins > 0, axis=-1).astype(np.int8) if names else np.full(samples, -1, np.int8)
    specs = {s.key: s for s in model.specs}
    data = {key: np.asarray(p[key], float) for key in overrides}
    data.update(
        max_growth_rate=lam.real.max(axis=-1),
        flutter=flutter.astype(np.int8),
        divergence=divergence.astype(np.int8),
        marginal=marginal.astype(np.int8),
        max_growth_rate_undamped=undamped,
        damping_only_unstable=only.astype(np.int8),
        premise_margin=margins,
        valid=valid,
    )
    box = {key: (a.start, a.stop, a.log) for key, a in SCAN_BOX.items()}
    if damping_high > 0:
        box.update({key: (damping_low * TABLE1_DAMPING, damping_high * TABLE1_DAMPING, True) for key in damping_keys})
    note = (
        f"bearing dampings log-uniform in [{damping_low:g}, {damping_high:g}] x d0 = {TABLE1_DAMPING:g} N s/m, "
        f"zero with probability {damping_zero_fraction:g}; other parameters at their defaults"
        if damping_high > 0
        else "bearing damping set to zero; other parameters at their defaults"
    )
    return build_dataset(
        "scan",
        data,
        {"sample": np.arange(samples), "premise": np.array(names, dtype=str)},
        {
            "model": model.name,
            "seed": seed,
            "box": box,
            "note": note,
            "flutter_count": int(flutter.sum()),
            "divergence_count": int(divergence.sum()),
            "damping_only_count": int(only.sum()),
            "damping_low": float(damping_low),
            "damping_high": float(damping_high),
            "damping_zero_fraction": float(damping_zero_fraction),
        },
        variables=[parameter_variable(specs[key], ("sample",)) for key in overrides],
    )


def scan_classes(ds: xr.Dataset) -> np.ndarray:
    """Exclusive class (:data:`SCAN_CLASSES`) of every sample of a scan, from its flags.

    Parameters
    ----------
    ds
        A scan dataset (:func:`random_stability_scan`) with the int flags ``flutter``,
        ``divergence`` and ``marginal``.

    Returns
    -------
    numpy.ndarray
        Object array of class names, one per sample: a sample with both kinds of growth is
        ``"flutter and divergence"``; growth outranks ``"marginal"``, which outranks ``"stable"``.

    Examples
    --------
    >>> flags = {"flutter": [1, 1, 0, 0, 0], "divergence": [0, 1, 1, 0, 0], "marginal": [0, 0, 0, 1, 0]}
    >>> ds = xr.Dataset({k: ("sample", np.array(v, np.int8)) for k, v in flags.items()})
    >>> list(scan_classes(ds))
    ['flutter', 'flutter and divergence', 'divergence', 'marginal', 'stable']
    """
    flutter = np.asarray(ds["flutter"].values).astype(int).astype(bool)
    divergence = np.asarray(ds["divergence"].values).astype(int).astype(bool)
    marginal = np.asarray(ds["marginal"].values).astype(int).astype(bool)
    out = np.full(flutter.shape, "stable", dtype=object)
    out[marginal] = "marginal"
    out[divergence] = "divergence"
    out[flutter] = "flutter"
    out[flutter & divergence] = "flutter and divergence"
    return out
