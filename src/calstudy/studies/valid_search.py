"""Search a parameter box for an instability inside the model's valid domain.

Issue 8 judges every instability against the model's premises
(:mod:`calstudy.physics.premises`). This study asks the converse: is there, in a stated box
around each model's base point (Table 1), a design where the linearised model is unstable
*and* every premise holds? It reports the least stable valid design found — its parameters,
growth rate, frequency and margins, and its distance from Table 1 as factors per parameter —
or that no valid sample grows (max σ over the valid samples within round-off of zero or below).

Method: a seeded, space-filling scan (scrambled Sobol' points, :class:`scipy.stats.qmc.Sobol`)
of the box, followed by ``refine_rounds`` rounds of local random sampling in boxes shrunk by
``refine_shrink`` per round around the best valid samples (clipped to the box). Why not a
gradient optimiser: max σ is not smooth (modes cross and coalesce; the one flutter window the
study knows is under 1 % wide in ω1), and the valid domain has hard edges where a premise's
margin changes sign; a local optimiser started at Table 1 stalls on the first plateau, while
a dense scan is reproducible, finds every window wider than its spacing, and its refinement
sharpens the best value found. The search is a lower bound on the box's max σ: a window
narrower than the scan's spacing can be missed, and the text says so.

Each box dimension is a parameter axis (:class:`calstudy.data.axes.Axis`, parsed by
:func:`calstudy.data.axes.box_from_config`): it sets one or several keys together, as a factor on
the base value (``relative: true``, sampled log-uniformly when ``spacing: log``) or as an absolute value.
Points the model refuses (e.g. a sticking point exactly at the nip exit) are recorded as
refused, not as stable.

Examples
--------
>>> box = {"a": Axis.between("a", ("a",), 0.0, 1.0)}
>>> def toy(values):  # objective peaks at a = 0.9, valid only for a < 0.5
...     a = values["a"]
...     return {"sigma": -((a - 0.9) ** 2), "tolerance": np.zeros_like(a), "margin": 0.5 - a}
>>> found = search_box(toy, box, samples=64, seed=1, refine_rounds=2, refine_samples=32)
>>> bool(found.values["a"][found.best] < 0.5)
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from scipy.stats import qmc

from calstudy.data.axes import Axis, box_from_config
from calstudy.data.schema import build_dataset
from calstudy.numerics.eigen import eigenanalysis, least_stable_frequency_hz
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import ParameterError

__all__ = [
    "SearchResult",
    "evaluate_points",
    "search_box",
    "valid_search",
]

METHOD = (
    "scrambled Sobol' scan of the box (seeded), then rounds of uniform sampling in boxes shrunk "
    "around the best valid samples; constraint: every premise holds (calstudy.physics.premises)"
)


@dataclass
class SearchResult:
    """All samples of a search and the index of the least stable valid one.

    Attributes
    ----------
    values
        Dimension name -> value of every sample.
    sigma, tolerance, margin
        Max growth rate, its round-off bound and the smallest premise margin per sample
        (NaN: the model refused the point).
    stage
        0 for the scan, ``k`` for refinement round ``k``.
    extra
        Further per-sample arrays the evaluator returned (e.g. the frequency of the least stable mode).
    best
        Index of the valid sample with the largest ``sigma`` (-1: no valid sample).
    best_any
        Index of the sample with the largest ``sigma`` whatever its validity (-1: none evaluated).
    """

    values: dict[str, np.ndarray]
    sigma: np.ndarray
    tolerance: np.ndarray
    margin: np.ndarray
    stage: np.ndarray
    extra: dict[str, np.ndarray]
    best: int
    best_any: int

    @property
    def valid(self) -> np.ndarray:
        """Samples where every premise holds."""
        return np.nan_to_num(self.margin, nan=-1.0) > 0

    @property
    def unstable(self) -> np.ndarray:
        """Samples whose max σ exceeds its round-off bound."""
        return np.nan_to_num(self.sigma - self.tolerance, nan=-1.0) > 0


Evaluator = Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]]


def _pick(sigma: np.ndarray, mask: np.ndarray) -> int:
    if not np.any(mask):
        return -1
    s = np.where(mask, sigma, -np.inf)
    return int(np.argmax(s))


def search_box(
    evaluate: Evaluator,
    box: Mapping[str, Axis],
    *,
    samples: int,
    seed: int,
    refine_rounds: int = 3,
    refine_samples: int = 200,
    refine_shrink: float = 0.25,
    refine_seeds: int = 3,
) -> SearchResult:
    """Maximise ``sigma`` over the box subject to ``margin > 0`` (scan, then shrinking local refinement).

    Parameters
    ----------
    evaluate
        Maps ``{dimension: values}`` (1-D arrays of one length) to a mapping with at least
        ``sigma``, ``tolerance`` and ``margin`` (same length; NaN where the point is refused),
        and optionally further per-sample arrays.
    box
        The dimensions.
    samples
        Scan points (rounded up to a power of two for the Sobol' sequence's balance).
    seed
        Seed of the scrambling and of the refinement's random numbers.
    refine_rounds, refine_samples, refine_shrink, refine_seeds
        Rounds of refinement; points per round; the local box's half width per round, as a
        fraction of the previous one (starting from ``refine_shrink`` of the full box); how
        many of the best valid samples each round samples around.
    """
    names = list(box)
    dims = [box[n] for n in names]
    rng = np.random.default_rng(seed)
    m = max(1, math.ceil(math.log2(max(samples, 1))))
    u = qmc.Sobol(len(dims), scramble=True, seed=rng).random_base2(m)
    units = [u]
    stages = [np.zeros(len(u), int)]

    def run(unit: np.ndarray) -> dict[str, np.ndarray]:
        vals = {n: d.from_unit(unit[:, i]) for i, (n, d) in enumerate(zip(names, dims, strict=True))}
        return {k: np.asarray(v, float) for k, v in evaluate(vals).items()}

    results = [run(u)]
    width = refine_shrink
    for k in range(1, refine_rounds + 1):
        sigma = np.concatenate([r["sigma"] for r in results])
        margin = np.concatenate([r["margin"] for r in results])
        allu = np.concatenate(units)
        valid = np.nan_to_num(margin, nan=-1.0) > 0
        if not np.any(valid):
            break
        order = np.argsort(np.where(valid, sigma, -np.inf))[::-1][:refine_seeds]
        order = order[valid[order]]
        per = max(1, refine_samples // len(order))
        local = []
        for i in order:
            centre = allu[i]
            local.append(np.clip(centre + width * rng.uniform(-1.0, 1.0, (per, len(dims))), 0.0, 1.0))
        unit = np.concatenate(local)
        units.append(unit)
        stages.append(np.full(len(unit), k))
        results.append(run(unit))
        width *= refine_shrink
    allu = np.concatenate(units)
    merged = {key: np.concatenate([r[key] for r in results]) for key in results[0]}
    sigma, tol, margin = merged.pop("sigma"), merged.pop("tolerance"), merged.pop("margin")
    values = {n: d.from_unit(allu[:, i]) for i, (n, d) in enumerate(zip(names, dims, strict=True))}
    finite = np.isfinite(sigma)
    valid = np.nan_to_num(margin, nan=-1.0) > 0
    return SearchResult(
        values=values,
        sigma=sigma,
        tolerance=tol,
        margin=margin,
        stage=np.concatenate(stages),
        extra=merged,
        best=_pick(sigma, valid & finite),
        best_any=_pick(sigma, finite),
    )


def _overrides(model: NipModel, base: Mapping[str, float], box: Mapping[str, Axis], values: Mapping[str, np.ndarray]):
    p0 = model.parameters(dict(base))
    out: dict[str, Any] = dict(base)
    for name, dim in box.items():
        out.update(dim.overrides(p0, values[name]))
    return out


def evaluate_points(
    model_name: str, base: Mapping[str, float], box: Mapping[str, Axis], values: Mapping[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """Max σ, its round-off bound, the premises and the least stable mode's frequency at each sample.

    Points the model refuses (:class:`ParameterError`) come back as NaN: a batch that fails
    is split in halves until the refused points are isolated.
    """
    from calstudy.physics.premises import applicable_premises, premises, validity

    model = get_model(model_name)
    names = applicable_premises(model)
    n = len(next(iter(values.values())))
    nd = len(model.dofs)
    out = {
        "sigma": np.full(n, np.nan),
        "tolerance": np.full(n, np.nan),
        "margin": np.full(n, np.nan),
        "frequency": np.full(n, np.nan),
        "premise_margin": np.full((n, len(names)), np.nan),
        "growth_rate": np.full((n, nd), np.nan),
        "mode_frequency": np.full((n, nd), np.nan),
    }

    def block(idx: np.ndarray) -> None:
        if idx.size == 0:
            return
        try:
            p = model.parameters(_overrides(model, base, box, {k: v[idx] for k, v in values.items()}))
            eig = eigenanalysis(linearize(model, p))
        except ParameterError:
            if idx.size == 1:
                return
            half = idx.size // 2
            block(idx[:half])
            block(idx[half:])
            return
        lam = eig.eigenvalues[..., :nd]
        tol = eig.growth_rate_tolerance[..., :nd]
        freq = np.abs(lam.imag) / (2 * np.pi)
        checks = premises(model, p, frequencies_hz=least_stable_frequency_hz(lam)[..., None])
        _, min_margin = validity(checks)
        worst = np.argmax(lam.real, axis=-1)
        rows = np.arange(idx.size)
        out["sigma"][idx] = lam.real[rows, worst]
        out["tolerance"][idx] = tol[rows, worst]
        out["frequency"][idx] = freq[rows, worst]
        out["margin"][idx] = np.broadcast_to(np.asarray(min_margin, float), idx.shape)
        out["premise_margin"][idx] = np.stack(
            [np.broadcast_to(np.asarray(checks[c].margin, float), idx.shape) for c in names], axis=-1
        )
        out["growth_rate"][idx] = lam.real
        out["mode_frequency"][idx] = freq

    size = 1024
    for start in range(0, n, size):
        block(np.arange(start, min(n, start + size)))
    return out


def valid_search(
    model_name: str,
    box: Mapping[str, Mapping[str, Any]] | Mapping[str, Axis],
    *,
    base: Mapping[str, float] | None = None,
    samples: int = 4096,
    seed: int = 0,
    refine_rounds: int = 3,
    refine_samples: int = 300,
    refine_shrink: float = 0.25,
) -> xr.Dataset:
    """The least stable valid design of ``model_name`` in ``box``, and every sample of the search.

    Returns
    -------
    xarray.Dataset
        Kind ``valid_search``: per sample (``sample``) the box values (``box_value``, sample ×
        dimension), ``max_growth_rate``, ``growth_rate_tolerance``, ``frequency_of_max``,
        ``min_margin``, ``premise_margin`` (sample × premise), ``valid``, ``stage``; for the
        least stable valid design (``best_*``): its box values and factor on Table 1 per key
        (``best_parameter``, ``best_ratio``, ``base_value``), growth rates and frequencies per
        mode, premise margins; the same for the least stable sample whatever its validity
        (``any_*``). Attributes: counts, ``valid_instability_found`` (a valid sample grows
        beyond round-off), the box, seed and method.
    """
    from calstudy.physics.premises import applicable_premises

    model = get_model(model_name)
    base = dict(base or {})
    dims = dict(box) if all(isinstance(d, Axis) for d in box.values()) else box_from_config(model_name, box)
    result = search_box(
        lambda v: evaluate_points(model_name, base, dims, v),
        dims,
        samples=samples,
        seed=seed,
        refine_rounds=refine_rounds,
        refine_samples=refine_samples,
        refine_shrink=refine_shrink,
    )
    names = list(dims)
    premise_names = list(applicable_premises(model))
    p0 = model.parameters(base)
    keys = [k for d in dims.values() for k in d.keys]
    base_values = np.array([float(p0[k]) for k in keys])

    def point(i: int) -> tuple[np.ndarray, np.ndarray]:
        if i < 0:
            return np.full(len(keys), np.nan), np.full(len(keys), np.nan)
        over = _overrides(model, base, dims, {n: result.values[n][i : i + 1] for n in names})
        vals = np.array([float(np.asarray(over[k]).ravel()[0]) for k in keys])
        with np.errstate(divide="ignore", invalid="ignore"):
            return vals, vals / base_values

    def per(i: int, key: str, width: int) -> np.ndarray:
        return result.extra[key][i] if i >= 0 else np.full(width, np.nan)

    best_vals, best_ratio = point(result.best)
    any_vals, any_ratio = point(result.best_any)
    nd = len(model.dofs)
    found = bool(result.best >= 0 and result.unstable[result.best])

    def scalar(arr: np.ndarray, i: int) -> float:
        return float(arr[i]) if i >= 0 else float("nan")

    return build_dataset(
        "valid_search",
        {
            "box_value": np.stack([result.values[n] for n in names], axis=-1),
            "max_growth_rate": result.sigma,
            "growth_rate_tolerance": result.tolerance,
            "frequency_of_max": result.extra["frequency"],
            "min_margin": result.margin,
            "premise_margin": result.extra["premise_margin"],
            "valid": result.valid.astype(np.int8),
            "stage": result.stage.astype(np.int32),
            "base_value": base_values,
            "best_parameter": best_vals,
            "best_ratio": best_ratio,
            "best_growth_rate": per(result.best, "growth_rate", nd),
            "best_frequency": per(result.best, "mode_frequency", nd),
            "best_premise_margin": per(result.best, "premise_margin", len(premise_names)),
            "any_parameter": any_vals,
            "any_ratio": any_ratio,
            "any_premise_margin": per(result.best_any, "premise_margin", len(premise_names)),
        },
        {
            "sample": np.arange(result.sigma.size),
            "dimension": np.array(names, dtype=object),
            "key": np.array(keys, dtype=object),
            "premise": np.array(premise_names, dtype=object),
            "mode": np.arange(nd),
        },
        {
            "model": model.name,
            "seed": seed,
            "method": METHOD,
            "search_box": {n: d.range_dict() for n, d in dims.items()},
            "parameters": p0.as_floats(),
            "valid_instability_found": found,
            "best_sample": int(result.best),
            "any_sample": int(result.best_any),
            "best_max_growth_rate": scalar(result.sigma, result.best),
            "best_frequency_hz": scalar(result.extra["frequency"], result.best),
            "any_max_growth_rate": scalar(result.sigma, result.best_any),
            "any_frequency_hz": scalar(result.extra["frequency"], result.best_any),
            "sample_count": int(result.sigma.size),
            "refused_count": int(np.sum(~np.isfinite(result.sigma))),
            "valid_count": int(np.sum(result.valid)),
            "unstable_count": int(np.sum(result.unstable)),
            "unstable_valid_count": int(np.sum(result.unstable & result.valid)),
        },
    )
