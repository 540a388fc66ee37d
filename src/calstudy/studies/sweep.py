"""Declared parameter sweeps: grids, vectorised eigenanalysis, tracked modes, critical values.

A sweep is declared (in ``config/*.yaml``), not coded: a model, base
parameters, and one or two axes, each setting one or several parameter keys
(absolute values, or factors on the base values). The pipeline's stages map
onto these functions:

* :func:`sweep_spec_from_config` — parse and validate a config entry (every
  grid point's parameters are checked; errors name ``sweeps.<name>...``).
* :func:`grid_dataset` — the parameter grid as a Dataset.
* :func:`linear_chunk` — eigenanalysis of one chunk of the flattened grid
  (chunks make a large sweep spread over cluster jobs).
* :func:`assemble_linear` — merge the chunks, follow the modes through the
  sweep (:mod:`calstudy.numerics.tracking`), and locate where growth rates cross zero
  by root-finding on the linearised model (STUDY §5), not by reading the grid.
* :func:`nominal_dataset` — the eigenvalues of one parameter point.

Every linear and nominal dataset says where the model can be believed (issue 8): the
model's premises (:mod:`calstudy.physics.premises`) at the steady state of every point,
``premise_margin`` (dims ``(*axes, premise)``, > 0: holds) and ``valid`` (1: every premise
holds), the quasi-stationary premise judged for each point's least stable mode (the mode that
decides the point's stability, :func:`calstudy.numerics.eigen.least_stable_frequency_hz`);
``mode_valid`` (dims ``(*axes, mode)``)
judges each mode on its own: every other premise holds and the mode's own period satisfies
the quasi-stationary premise (Sec. 2 argues per mode; at Table 1 the ~185 Hz nip mode sits at
the paper's ratio of ten, see ``docs/premises.md``). A one-axis sweep also stores
``critical_min_margin``, the smallest margin at each root-found critical value, the premises
re-evaluated at the root (not at the nearest grid point), the quasi-stationary one with the
crossing mode's frequency.

Examples
--------
>>> entry = {"model": "two-roller", "axes": [
...     {"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.5, "stop": 2.0, "num": 4}]}
>>> spec = sweep_spec_from_config("bedding", entry)
>>> grid = grid_dataset(spec)
>>> lin = assemble_linear(grid, [linear_chunk(grid, 0, 2), linear_chunk(grid, 1, 2)])
>>> lin["growth_rate"].dims
('kby_scale', 'mode')
"""

from __future__ import annotations

import contextlib
import itertools
import math
import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import brentq

import calstudy.data  # noqa: F401  (registers the ds.calstudy accessor)
from calstudy.data.netcdf import open_dataset
from calstudy.data.schema import (
    Axis,
    SweepSpec,
    axis_variable,
    boundary_variable,
    build_dataset,
    critical_value_variable,
    parameter_variable,
)
from calstudy.numerics.eigen import eigenanalysis, least_stable_frequency_hz, roundoff_tolerance
from calstudy.numerics.linearization import linearize
from calstudy.numerics.tracking import SHAPE_WEIGHT, track_modes
from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import ParameterError, Parameters
from calstudy.physics.premises import applicable_premises, premises, quasi_stationary_margin

__all__ = [
    "COORDINATES",
    "Axis",
    "SweepSpec",
    "assemble_linear",
    "grid_dataset",
    "linear_chunk",
    "mode_validity",
    "nominal_dataset",
    "premise_margins",
    "spec_from_grid",
    "sweep_spec_from_config",
]

COORDINATES = (
    "x along the paper's travel; y of each roller measured away from the paper "
    "(upper roller up, lower roller down); displacements from the prestressed steady state"
)
#: Grid points linearised at once (bounds the memory of the vectorised stage).
BLOCK = 2048
#: Grid points evaluated at once by :func:`grid_dataset` (bounds the memory of the check of every point).
GRID_BLOCK = 2**16
#: Grid points of a stability map whose mode shapes a chunk holds at once (rows tracked together).
ROW_BLOCK_POINTS = 2**18
#: Modes up to which the row tracking tries every assignment at once (n! of them) instead of one
#: :func:`scipy.optimize.linear_sum_assignment` per step.
ALL_ASSIGNMENTS_MAX_MODES = 6


def _where(name: str, i: int | None, field: str) -> str:
    return f"sweeps.{name}" + (f".axes[{i}]" if i is not None else "") + (f".{field}" if field else "")


def sweep_spec_from_config(
    name: str, entry: Mapping[str, Any], base: Mapping[str, float] | None = None, *, check_points: bool = True
) -> SweepSpec:
    """Parse a sweep entry of the config and check every grid point's parameters.

    Parameters
    ----------
    name
        The sweep's key under ``sweeps:``.
    entry
        ``{"model", "parameters" (optional), "axes": [{"name", "keys", "relative", "start", "stop",
        "num", "spacing" (linear|log), "long_name", "units"}]}``.
    base
        The model's base overrides (``models.<model>`` of the config); ``entry["parameters"]``
        is merged over them.
    check_points
        False: check the corners' keys only, not every grid point (for a caller that checks them
        itself while it evaluates them, as :func:`grid_dataset` does).

    Raises
    ------
    ValueError
        With the config location (``sweeps.<name>.axes[i].<field>``), the value and what is allowed.
    """
    model_name = entry.get("model")
    try:
        model = get_model(str(model_name))
    except ParameterError as exc:
        raise ValueError(f"{_where(name, None, 'model')}: {exc}") from None
    merged = {**dict(base or {}), **dict(entry.get("parameters") or {})}
    try:
        model.parameters(merged)
    except ParameterError as exc:
        raise ValueError(f"{_where(name, None, 'parameters')}: {exc}") from None
    raw_axes = entry.get("axes") or []
    if not 1 <= len(raw_axes) <= 2:
        raise ValueError(f"{_where(name, None, 'axes')} = {len(raw_axes)} axes is not allowed: one or two axes")
    known = {s.key for s in model.specs}
    axes = []
    for i, ax in enumerate(raw_axes):
        keys = tuple(ax.get("keys") or [])
        if not keys:
            raise ValueError(f"{_where(name, i, 'keys')} = [] is not allowed: at least one parameter key")
        for key in keys:
            if key not in known:
                raise ValueError(
                    f"{_where(name, i, 'keys')} = {key!r} is not allowed: unknown key for model {model.name!r}; "
                    f"known keys: {', '.join(sorted(known))}"
                )
        spacing = ax.get("spacing", "linear")
        num = int(ax.get("num", 2))
        start, stop = float(ax["start"]), float(ax["stop"])
        if num < 1:
            raise ValueError(f"{_where(name, i, 'num')} = {num} is not allowed: num must be >= 1")
        if spacing == "log":
            for field, val in (("start", start), ("stop", stop)):
                if not val > 0:
                    raise ValueError(f"{_where(name, i, field)} = {val} is not allowed: log spacing needs values > 0")
            values = np.geomspace(start, stop, num)
        elif spacing == "linear":
            values = np.linspace(start, stop, num)
        else:
            raise ValueError(f"{_where(name, i, 'spacing')} = {spacing!r} is not allowed: 'linear' or 'log'")
        axis_name = str(ax.get("name") or "_".join(keys))
        if not axis_name.isidentifier():
            raise ValueError(f"{_where(name, i, 'name')} = {axis_name!r} is not allowed: must be an identifier")
        if axis_name in known:
            raise ValueError(
                f"{_where(name, i, 'name')} = {axis_name!r} is not allowed: axis names must differ from parameter keys "
                f"(the grid stores every parameter as a variable); e.g. {axis_name + '_value'!r}"
            )
        relative = bool(ax.get("relative", False))
        default_unit = "1" if relative else next(s.unit for s in model.specs if s.key == keys[0])
        axes.append(
            Axis(
                name=axis_name,
                keys=keys,
                values=values,
                relative=relative,
                long_name=str(ax.get("long_name") or (f"{'/'.join(keys)} relative to base" if relative else "/".join(keys))),
                units=str(ax.get("units") or default_unit),
                spacing=spacing,
            )
        )
    if len(axes) == 2 and axes[0].name == axes[1].name:
        raise ValueError(f"{_where(name, 1, 'name')} = {axes[1].name!r} is not allowed: axis names must differ")
    spec = SweepSpec(name=name, model=model.name, base=merged, axes=tuple(axes))
    if not check_points:
        return spec
    # check every point of the grid (ends suffice for monotone single-key checks, but keys interact)
    mesh = np.meshgrid(*[a.values for a in spec.axes], indexing="ij")
    try:
        spec.parameters_at([m.ravel() for m in mesh])
    except ParameterError as exc:
        i = next((j for j, a in enumerate(spec.axes) if exc.key in a.keys), None)
        field = "start/stop" if i is not None else "parameters"
        raise ValueError(f"{_where(name, i, field)}: {exc}") from None
    return spec


def spec_from_grid(grid: xr.Dataset) -> SweepSpec:
    """The :class:`SweepSpec` stored in a grid (or linear) dataset's ``sweep_spec`` attribute.

    Raises
    ------
    calstudy.data.schema.DatasetFormatError
        If the attribute is missing or malformed (naming it and the file).
    """
    return grid.calstudy.sweep_spec


def grid_dataset(spec: SweepSpec) -> xr.Dataset:
    """The parameter grid: axis coordinates and every model parameter on the grid.

    The points are evaluated (and so checked: :meth:`calstudy.physics.models.NipModel.parameters`)
    in blocks of :data:`GRID_BLOCK`, which bounds the memory of the check's steady states.

    Raises
    ------
    calstudy.physics.parameters.ParameterError
        A point the model refuses.
    """
    model = get_model(spec.model)
    dims = tuple(a.name for a in spec.axes)
    data = {s.key: np.empty(spec.shape) for s in model.specs}
    flat = {key: values.reshape(-1) for key, values in data.items()}
    for sl, p in _grid_blocks(spec, GRID_BLOCK):
        for key, values in flat.items():
            values[sl] = np.asarray(p[key], float)
    return build_dataset(
        "grid",
        data,
        {a.name: a.values for a in spec.axes},
        {"model": spec.model, "sweep": spec.name, "sweep_spec": spec, "coordinates_convention": COORDINATES},
        axes=dims,
        variables=[*(axis_variable(a) for a in spec.axes), *(parameter_variable(s) for s in model.specs)],
    )


def premise_margins(
    model: NipModel,
    p: Parameters,
    q: np.ndarray | None = None,
    qdot: np.ndarray | None = None,
    *,
    frequencies_hz: np.ndarray | None = None,
) -> tuple[tuple[str, ...], np.ndarray]:
    """The model's premises and their margins, stacked on a last axis (one entry per premise).

    Parameters
    ----------
    model, p
        The model and a parameter point or batch (shape ``B``).
    q, qdot
        States (leading axes ``S``, last axis the dofs); default the steady state.
    frequencies_hz
        Modal frequencies ``(..., modes)`` for the quasi-stationary premise
        (:func:`calstudy.physics.premises.premises`).

    Returns
    -------
    names, margins
        :func:`calstudy.physics.premises.applicable_premises` of the model, and the margins
        (dimensionless, > 0: holds) with shape ``(*broadcast(B, S), len(names))``.
    """
    names = applicable_premises(model)
    checks = premises(model, p, q, qdot, frequencies_hz=frequencies_hz)
    arrays = [np.asarray(checks[name].margin, float) for name in names]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    return tuple(names), np.stack([np.broadcast_to(a, shape) for a in arrays], axis=-1)


def mode_validity(
    model: NipModel, p: Parameters, names: Sequence[str], margin: np.ndarray, frequencies_hz: np.ndarray
) -> np.ndarray:
    """Per mode: every premise but the quasi-stationary one holds (``margin``, from
    :func:`premise_margins`) and the mode's own period satisfies the quasi-stationary premise.

    ``frequencies_hz`` has ``p``'s batch shape plus a trailing mode axis; returns int8 of that shape.
    """
    others = [i for i, name in enumerate(names) if name != "quasi_stationary_nip"]
    rest = np.all(margin[..., others] > 0, axis=-1)
    if "quasi_stationary_nip" not in names:
        return np.broadcast_to(rest[..., None], np.shape(frequencies_hz)).astype(np.int8)
    own = quasi_stationary_margin(model, p, np.asarray(frequencies_hz, float))
    return (rest[..., None] & (own > 0)).astype(np.int8)


def _eigen_block(model: NipModel, p: Parameters, batch_points: int | None = None) -> dict[str, np.ndarray]:
    """Eigenvalues, condition numbers and mode shapes of the modes at ``p``: one block of ``batch_points`` in all."""
    eig = eigenanalysis(linearize(model, p), batch_points=batch_points)
    n = len(model.dofs)
    lam = eig.eigenvalues[..., :n]
    shapes = eig.mode_shapes[..., :n]  # (..., ndof, n)
    return {
        "lam": lam,
        "cond": eig.condition[..., :n],
        "shapes": np.swapaxes(shapes, -1, -2),  # (..., mode, dof)
    }


def _chunk_parameters(grid: xr.Dataset, model: NipModel, start: int, stop: int) -> dict[str, np.ndarray]:
    """Every model parameter at the flat (C-order) grid points ``start <= point < stop``, flat.

    Reads only the rows of the grid that hold them (a lazily opened grid is read in part).
    """
    dims = grid[model.specs[0].key].dims
    inner = int(np.prod([grid.sizes[d] for d in dims[1:]]))
    r0, r1 = start // inner, -(-stop // inner)
    out = {}
    for s in model.specs:
        rows = np.asarray(grid[s.key].isel({dims[0]: slice(r0, r1)}).values, float).reshape(-1)
        out[s.key] = rows[start - r0 * inner : stop - r0 * inner]
    return out


def linear_chunk(grid: xr.Dataset, index: int = 0, count: int = 1) -> xr.Dataset:
    """Eigenanalysis of chunk ``index`` of ``count`` of the flattened grid.

    Returns a Dataset with dims ``(point, mode, dof, premise)``; ``point`` is the flat
    (C-order) grid index. ``premise_margin`` holds the model's premises at each point's
    steady state, the quasi-stationary one judged with the point's least stable mode.

    One axis: the points are split into ``count`` nearly equal parts; each point's eigenvalues
    in LAPACK order (:func:`calstudy.numerics.eigen.eigenanalysis`) with their mode shapes
    (the merge tracks the modes along the whole axis with them).

    Two axes (a stability map): the rows (first axis) are split; the modes are tracked along
    the second axis within each row here (:func:`track_rows`, the row's first point in LAPACK
    order), so the chunk stores no mode shape per point: ``mode_valid`` per point and mode, and
    the mode shapes at the *anchors* only (``anchor_shape_*``, dim ``anchor``: the first point
    of each row, from which the merge tracks the rows along the first axis, and the reference
    point, which labels the modes).
    """
    if not 0 <= index < count:
        raise ValueError(f"chunk index = {index} is not allowed: 0 <= index < count = {count}")
    model = get_model(grid.calstudy.model)
    spec = spec_from_grid(grid)
    if len(spec.axes) == 2:
        return _map_chunk(grid, spec, model, index, count)
    size = int(np.prod(spec.shape))
    flat = np.array_split(np.arange(size), count)[index]
    n = len(model.dofs)
    lam = np.empty((len(flat), n), complex)
    cond = np.empty((len(flat), n))
    shapes = np.empty((len(flat), n, n), complex)
    names = applicable_premises(model)
    margin = np.empty((len(flat), len(names)))
    values = _chunk_parameters(grid, model, int(flat[0]), int(flat[-1]) + 1) if len(flat) else {}
    for start in range(0, len(flat), BLOCK):
        sel = slice(start, start + BLOCK)
        p = Parameters(model.name, model.specs, {k: v[sel] for k, v in values.items()})  # checked by the grid job
        out = _eigen_block(model, p, len(flat))
        m_sel = len(out["lam"])
        lam[start : start + m_sel] = out["lam"]
        cond[start : start + m_sel] = out["cond"]
        shapes[start : start + m_sel] = out["shapes"]
        _, m = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(out["lam"])[:, None])
        margin[start : start + m_sel] = np.broadcast_to(m, (m_sel, len(names)))
    return build_dataset(
        "linear_chunk",
        {
            "eigenvalue_real": lam.real,
            "eigenvalue_imag": lam.imag,
            "condition_number": cond,
            "mode_shape_real": shapes.real,
            "mode_shape_imag": shapes.imag,
            "premise_margin": margin,
        },
        {"point": flat, "mode": np.arange(n), "dof": list(model.dofs), "premise": list(names)},
        {"model": model.name, "sweep": grid.calstudy.get("sweep", ""), "chunk": f"{index}/{count}"},
    )


#: How a map chunk orders its modes (the ``mode_tracking`` attribute of its dataset).
ROW_TRACKING = "tracked along the second axis within each row from the row's first point (LAPACK order there)"


def _map_chunk(grid: xr.Dataset, spec: SweepSpec, model: NipModel, index: int, count: int) -> xr.Dataset:
    """:func:`linear_chunk` of a two-axis sweep: whole rows, modes tracked along each row, shapes at the anchors only."""
    n0, n1 = spec.shape
    rows = np.array_split(np.arange(n0), count)[index]
    r0, r1 = (int(rows[0]), int(rows[-1]) + 1) if len(rows) else (0, 0)
    n = len(model.dofs)
    names = applicable_premises(model)
    npts = (r1 - r0) * n1
    lam = np.empty((npts, n), complex)
    cond = np.empty((npts, n))
    modes_ok = np.empty((npts, n), np.int8)
    margin = np.empty((npts, len(names)))
    ref = _reference_index(spec)
    anchors = [i * n1 for i in range(r0, r1)]
    if r0 <= ref[0] < r1 and ref[1] != 0:
        anchors.append(ref[0] * n1 + ref[1])
    anchors = sorted(anchors)
    anchor_shapes = np.empty((len(anchors), n, n), complex)
    block_rows = max(1, ROW_BLOCK_POINTS // n1)
    for b0 in range(r0, r1, block_rows):
        b1 = min(b0 + block_rows, r1)
        lo, hi = (b0 - r0) * n1, (b1 - r0) * n1
        values = _chunk_parameters(grid, model, b0 * n1, b1 * n1)
        shapes = np.empty((hi - lo, n, n), complex)  # (point, mode, dof), this block only
        for start in range(0, hi - lo, BLOCK):
            sel = slice(start, start + BLOCK)
            p = Parameters(model.name, model.specs, {k: v[sel] for k, v in values.items()})  # checked by the grid job
            out = _eigen_block(model, p, npts)
            at = slice(lo + start, lo + start + len(out["lam"]))
            lam[at], cond[at], shapes[sel] = out["lam"], out["cond"], out["shapes"]
            _, m = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(out["lam"])[:, None])
            margin[at] = np.broadcast_to(m, (len(out["lam"]), len(names)))
            modes_ok[at] = mode_validity(model, p, names, margin[at], np.abs(out["lam"].imag) / (2 * math.pi))
        perm = track_rows(lam[lo:hi].reshape(b1 - b0, n1, n), np.swapaxes(shapes, -1, -2).reshape(b1 - b0, n1, n, n))
        perm = perm.reshape(hi - lo, n)
        lam[lo:hi] = np.take_along_axis(lam[lo:hi], perm, axis=-1)
        cond[lo:hi] = np.take_along_axis(cond[lo:hi], perm, axis=-1)
        modes_ok[lo:hi] = np.take_along_axis(modes_ok[lo:hi], perm, axis=-1)
        for a, flat in enumerate(anchors):
            if b0 * n1 <= flat < b1 * n1:
                k = flat - b0 * n1
                anchor_shapes[a] = shapes[k][perm[k]]
    return build_dataset(
        "linear_chunk",
        {
            "eigenvalue_real": lam.real,
            "eigenvalue_imag": lam.imag,
            "condition_number": cond,
            "mode_valid": modes_ok,
            "premise_margin": margin,
            "anchor_shape_real": anchor_shapes.real,
            "anchor_shape_imag": anchor_shapes.imag,
        },
        {
            "point": np.arange(r0 * n1, r1 * n1),
            "mode": np.arange(n),
            "dof": list(model.dofs),
            "premise": list(names),
            "anchor": np.asarray(anchors, dtype=int),
        },
        {
            "model": model.name,
            "sweep": grid.calstudy.get("sweep", ""),
            "chunk": f"{index}/{count}",
            "mode_tracking": ROW_TRACKING,
        },
    )


def _nearest_gaps(lam: np.ndarray) -> np.ndarray:
    """:func:`calstudy.numerics.tracking` 's ``_nearest_gap`` on the last axis of every row at once."""
    d = np.abs(lam[..., :, None] - lam[..., None, :])
    n = lam.shape[-1]
    d[..., np.arange(n), np.arange(n)] = np.inf
    gap = d.min(axis=-1)
    fallback = np.maximum(np.abs(lam), 1e-300)
    return np.where(np.isfinite(gap) & (gap > 0), gap, fallback)


def track_rows(eigenvalues: np.ndarray, shapes: np.ndarray, weight: float = SHAPE_WEIGHT) -> np.ndarray:
    """:func:`calstudy.numerics.tracking.track_modes` along the second axis of every row, all rows at once.

    Parameters
    ----------
    eigenvalues
        ``(rows, steps, n)``.
    shapes
        ``(rows, steps, ndof, n)``, mode shapes as columns.
    weight
        Weight of the MAC term.

    Returns
    -------
    numpy.ndarray
        ``perm`` ``(rows, steps, n)``: ``perm[r]`` is ``track_modes(eigenvalues[r], shapes[r])``.
        The same cost (extrapolated-eigenvalue distance over the nearest gap, plus ``weight``
        (1 - MAC)) is minimised over every one of the ``n!`` assignments at once, for up to
        :data:`ALL_ASSIGNMENTS_MAX_MODES` modes (the optimum
        :func:`scipy.optimize.linear_sum_assignment` finds, unless two assignments cost exactly
        the same); more modes: one call of :func:`track_modes` per row.
    """
    rows, steps, n = eigenvalues.shape
    if n > ALL_ASSIGNMENTS_MAX_MODES:
        perm = np.empty((rows, steps, n), dtype=int)
        for r in range(rows):
            perm[r] = track_modes(eigenvalues[r], shapes[r], weight)
        return perm
    assignments = np.array(list(itertools.permutations(range(n))), dtype=int)  # (P, n)
    picks = np.zeros((n * n, len(assignments)))  # picks[i n + j, p] = 1 where assignment p maps mode i to column j
    picks[np.arange(n)[None, :] * n + assignments, np.arange(len(assignments))[:, None]] = 1.0
    lam = np.ascontiguousarray(np.swapaxes(eigenvalues, 0, 1))  # (steps, rows, n): each step contiguous
    vec = np.ascontiguousarray(np.swapaxes(shapes, 0, 1))
    perm = np.empty((steps, rows, n), dtype=int)
    perm[0] = np.arange(n)
    for k in range(1, steps):
        prev = np.take_along_axis(lam[k - 1], perm[k - 1], axis=-1)
        pred = prev if k < 2 else 2.0 * prev - np.take_along_axis(lam[k - 2], perm[k - 2], axis=-1)
        gap = _nearest_gaps(prev)
        cur = lam[k]
        dist = (np.abs(pred[:, :, None] - cur[:, None, :]) / gap[:, :, None]) ** 2
        a = np.take_along_axis(vec[k - 1], perm[k - 1][:, None, :], axis=-1)
        b = vec[k]
        num = np.abs(np.conj(a).swapaxes(-1, -2) @ b) ** 2
        den = np.sum(np.abs(a) ** 2, axis=-2)[:, :, None] * np.sum(np.abs(b) ** 2, axis=-2)[:, None, :]
        cost = dist + weight * (1.0 - num / np.where(den > 0, den, 1.0))
        total = cost.reshape(rows, n * n) @ picks  # (rows, P): the cost of every assignment
        perm[k] = assignments[np.argmin(total, axis=-1)]
    return np.ascontiguousarray(np.swapaxes(perm, 0, 1))


def mode_label(frequency_hz: float, shape: np.ndarray, dofs: Sequence[str]) -> str:
    """Describe a mode: frequency and dominant degrees of freedom.

    For two rollers with both ``y`` large, says whether the rollers move
    together (``y1`` and ``y2`` of opposite sign, since ``y2`` points down)
    or squeeze the nip.
    """
    w = np.abs(shape) ** 2
    w = w / w.sum()
    dominant = [d for d, wi in zip(dofs, w, strict=True) if wi > 0.1] or [dofs[int(np.argmax(w))]]
    text = f"{frequency_hz:.1f} Hz, " + "+".join(dominant)
    if {"y1", "y2"} <= set(dominant):
        i1, i2 = list(dofs).index("y1"), list(dofs).index("y2")
        together = np.real(shape[i1] * np.conj(shape[i2])) < 0
        text += " (rollers moving together)" if together else " (squeezing the nip)"
    return text


def _reference_index(spec: SweepSpec) -> tuple[int, ...]:
    """Grid index nearest the base point: axis value 1 for relative axes, the base value of
    the axis's first key for absolute ones (the middle of the axis if the base lies outside)."""
    base = get_model(spec.model).parameters(spec.base)
    idx = []
    for a in spec.axes:
        target = 1.0 if a.relative else float(base[a.keys[0]])
        if a.values.min() <= target <= a.values.max():
            if a.spacing == "log" and target > 0:
                idx.append(int(np.argmin(np.abs(np.log(a.values / target)))))
            else:
                idx.append(int(np.argmin(np.abs(a.values - target))))
        else:
            idx.append(len(a.values) // 2)
    return tuple(idx)


def _tracked_sigma(spec: SweepSpec, values: Sequence[float], target: complex) -> float:
    """Growth rate at axis values, of the eigenvalue nearest ``target``."""
    model = get_model(spec.model)
    out = _eigen_block(model, spec.parameters_at([np.asarray(v) for v in values]))
    lam = out["lam"]
    return float(lam[np.argmin(np.abs(lam - target))].real)


def _crossing(
    spec: SweepSpec, lam_a: complex, lam_b: complex, a: float, b: float, log: bool, depth: int = 3
) -> tuple[float, complex]:
    """Root of the growth rate of the tracked mode between grid values ``a`` and ``b``.

    The mode's eigenvalue is ``lam_a`` at ``a`` and ``lam_b`` at ``b`` (signs of σ differ). The
    root-finder follows the eigenvalue nearest the midpoint ``(lam_a + lam_b)/2``; near a veering
    or a coalescence another eigenvalue can be nearest at one end, and the bracket is lost. Then
    the mode is continued from ``a`` to ``b`` in small steps (nearest eigenvalue to the previous
    one) and the root is sought on the step where its σ changes sign. Returns the root and the
    eigenvalue the root-finder followed there.
    """
    target = 0.5 * (lam_a + lam_b)
    f = lambda x, t=target: _tracked_sigma(spec, [x], t)  # noqa: E731
    if f(a) * f(b) < 0 or depth == 0:
        return _root(f, a, b, log), target
    xs = np.geomspace(a, b, 33) if log else np.linspace(a, b, 33)
    out = _eigen_block(get_model(spec.model), spec.parameters_at([xs]))
    path = [lam_a]
    for row in out["lam"][1:]:
        path.append(row[np.argmin(np.abs(row - path[-1]))])
    sigma = np.real(path)
    i = int(np.nonzero(sigma[:-1] * sigma[1:] <= 0)[0][0]) if np.any(sigma[:-1] * sigma[1:] <= 0) else 0
    return _crossing(spec, path[i], path[i + 1], float(xs[i]), float(xs[i + 1]), log, depth - 1)


def _max_sigma(spec: SweepSpec, values: Sequence[float]) -> float:
    model = get_model(spec.model)
    out = _eigen_block(model, spec.parameters_at([np.asarray(v) for v in values]))
    return float(out["lam"].real.max())


def _root(f, a: float, b: float, log: bool) -> float:
    if log:
        return math.exp(brentq(lambda u: f(math.exp(u)), math.log(a), math.log(b), xtol=1e-12, rtol=1e-10))
    return brentq(f, a, b, xtol=1e-14 * max(abs(a), abs(b), 1.0), rtol=1e-10)


def _signed(sigma: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """Sign of σ, 0 where it is zero within round-off (no spurious crossings)."""
    return np.where(np.abs(sigma) <= tol, 0.0, np.sign(sigma))


def _critical_values_1d(
    spec: SweepSpec, lam: np.ndarray, tol: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Critical value, frequency there, number of crossings and the smallest premise margin
    at the critical value (premises evaluated at the root itself) per mode."""
    axis = spec.axes[0]
    n = lam.shape[-1]
    crit = np.full(n, np.nan)
    freq = np.full(n, np.nan)
    min_margin = np.full(n, np.nan)
    count = np.zeros(n, dtype=int)
    sigma = _signed(lam.real, tol)
    for j in range(n):
        changes = np.nonzero(sigma[:-1, j] * sigma[1:, j] < 0)[0]
        count[j] = len(changes)
        if len(changes) == 0:
            continue
        k = changes[0]
        a, b = axis.values[k], axis.values[k + 1]
        v, target = _crossing(spec, lam[k, j], lam[k + 1, j], a, b, axis.spacing == "log" and a > 0)
        crit[j] = v
        model = get_model(spec.model)
        p_root = spec.parameters_at([np.asarray(v)])
        out = _eigen_block(model, p_root)
        freq[j] = float(out["lam"][np.argmin(np.abs(out["lam"] - target))].imag / (2 * math.pi))
        _, margin = premise_margins(model, p_root, frequencies_hz=np.array([abs(freq[j])]))
        min_margin[j] = float(np.min(margin))
    return crit, freq, count, min_margin


def brentq_many(
    f: Any, lower: Sequence[float], upper: Sequence[float], xtol: Sequence[float], rtol: float, maxiter: int = 100
) -> np.ndarray:
    """:func:`scipy.optimize.brentq` on many brackets at once, ``f`` evaluated for all of them in one batch.

    Each bracket runs the steps of SciPy's ``brentq`` (``scipy/optimize/Zeros/brentq.c``, Brent's
    method: inverse quadratic extrapolation, secant or bisection) in the same floating-point
    operations, so each root is the one ``brentq(g, a, b, xtol=..., rtol=...)`` returns for the
    same values of its function; only the calls are gathered: ``f(index, x)`` gets the indices
    of the brackets still iterating and one abscissa each and returns their function values.

    Raises
    ------
    ValueError
        ``f(a)`` and ``f(b)`` of a bracket have the same sign, or ``f`` returned NaN (as brentq).
    RuntimeError
        A bracket did not converge within ``maxiter`` iterations.
    """
    count = len(lower)
    steps = [_brent_steps(float(lower[i]), float(upper[i]), float(xtol[i]), float(rtol), maxiter) for i in range(count)]
    roots = np.full(count, np.nan)
    pending = {i: next(steps[i]) for i in range(count)}
    while pending:
        idx = np.fromiter(pending, dtype=int, count=len(pending))
        xs = [pending[i] for i in idx]
        sizes = [len(x) if isinstance(x, tuple) else 1 for x in xs]
        flat = np.array([v for x in xs for v in (x if isinstance(x, tuple) else (x,))], float)
        values = np.asarray(f(np.repeat(idx, sizes), flat), float)
        if np.isnan(values).any():
            raise ValueError(f"The function value at x={flat[np.isnan(values)][0]:f} is NaN; solver cannot continue.")
        pending = {}
        offsets = np.cumsum([0, *sizes])
        for j, i in enumerate(idx):
            v = values[offsets[j] : offsets[j + 1]]
            sent = (float(v[0]), float(v[1])) if sizes[j] == 2 else float(v[0])
            try:
                pending[int(i)] = steps[i].send(sent)
            except StopIteration as done:
                roots[i] = done.value
    return roots


def _brent_steps(xa: float, xb: float, xtol: float, rtol: float, maxiter: int) -> Iterator[Any]:
    """The steps of SciPy's C ``brentq`` for one bracket as a generator: yields abscissae, is sent their values."""
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre, fcur = yield (xpre, xcur)
    if fpre * fcur > 0:
        raise ValueError("f(a) and f(b) must have different signs")
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and (math.copysign(1.0, fpre) < 0) != (math.copysign(1.0, fcur) < 0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # good short step
                spre, scur = scur, stry
            else:  # bisect
                spre = scur = sbis
        else:  # bisect
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = yield xcur
    raise RuntimeError(f"Failed to converge after {maxiter} iterations, value is {xcur}")


def _max_sigma_many(spec: SweepSpec, values0: np.ndarray, values1: np.ndarray) -> np.ndarray:
    """Largest growth rate at each point ``(values0[i], values1[i])`` of the two axes (as :func:`_max_sigma`)."""
    model = get_model(spec.model)
    out = np.empty(len(values0))
    for start in range(0, len(values0), BLOCK):
        sel = slice(start, start + BLOCK)
        out[sel] = _eigen_block(model, spec.parameters_at([values0[sel], values1[sel]]))["lam"].real.max(axis=-1)
    return out


def _boundary_2d(spec: SweepSpec, smax: np.ndarray, tol: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Boundary points max σ = 0 by root-finding on every grid line between two grid points of opposite sign.

    First along the second axis (row by row), then along the first (column by column); each root
    as :func:`_root` finds it (brentq, in the logarithm on a log axis), all of them at once
    (:func:`brentq_many`: one batch of eigenanalyses per iteration).
    """
    a0, a1 = spec.axes
    signs = _signed(smax, tol)
    i_row, k_row = np.nonzero(signs[:, :-1] * signs[:, 1:] < 0)  # row i, between a1[k] and a1[k + 1]
    j_col, k_col = np.nonzero((signs[:-1, :] * signs[1:, :] < 0).T)  # column j, between a0[k] and a0[k + 1]
    fixed = np.concatenate([a0.values[i_row], a1.values[j_col]])
    lo = np.concatenate([a1.values[k_row], a0.values[k_col]])
    hi = np.concatenate([a1.values[k_row + 1], a0.values[k_col + 1]])
    along0 = np.r_[np.zeros(len(i_row), bool), np.ones(len(j_col), bool)]  # the root lies on axis 0
    log = np.where(along0, a0.spacing == "log", a1.spacing == "log")
    if not len(fixed):
        return np.empty(0), np.empty(0)
    lo_u = np.array([math.log(v) if lg else float(v) for v, lg in zip(lo, log, strict=True)])
    hi_u = np.array([math.log(v) if lg else float(v) for v, lg in zip(hi, log, strict=True)])
    xtol = np.array([1e-12 if lg else 1e-14 * max(abs(a), abs(b), 1.0) for a, b, lg in zip(lo, hi, log, strict=True)])

    def f(index: np.ndarray, u: np.ndarray) -> np.ndarray:
        x = np.array([math.exp(v) if lg else v for v, lg in zip(u, log[index], strict=True)])
        return _max_sigma_many(spec, np.where(along0[index], x, fixed[index]), np.where(along0[index], fixed[index], x))

    u = brentq_many(f, lo_u, hi_u, xtol, 1e-10)
    roots = np.array([math.exp(v) if lg else v for v, lg in zip(u, log, strict=True)])
    return np.where(along0, roots, fixed), np.where(along0, fixed, roots)


ChunkSource = xr.Dataset | str | os.PathLike[str]


@contextlib.contextmanager
def _opened(chunk: ChunkSource) -> Iterator[xr.Dataset]:
    """A chunk given as a dataset, or as a file opened lazily for as long as it is needed."""
    if isinstance(chunk, xr.Dataset):
        yield chunk
    else:
        with open_dataset(chunk) as ds:
            yield ds


def assemble_linear(grid: xr.Dataset, chunks: Sequence[ChunkSource]) -> xr.Dataset:
    """Merge chunks, follow modes through the sweep, locate critical values.

    ``chunks`` are :func:`linear_chunk` datasets or their files; a map's files are read one at a
    time (never all of them at once).

    Returns a Dataset with dims ``(axes..., mode, dof)``: ``growth_rate``,
    ``frequency``, ``damping_ratio``, ``condition_number``,
    ``eigenvalue_imag``, ``max_growth_rate``, ``mode_label``;
    for one axis ``mode_shape_real``/``mode_shape_imag`` and ``critical_value``/``critical_frequency``/
    ``crossing_count`` per mode; for two axes the traced boundary ``boundary_<axis0>``,
    ``boundary_<axis1>`` (a map stores no mode shape per point: they serve the tracking, done
    with them in the chunks, and the mode labels, made here from the reference point's).
    Validity: ``premise_margin`` (axes..., premise), ``valid`` (axes...), ``mode_valid``
    (axes..., mode) and, for one axis, ``critical_min_margin`` per mode (the margins at the
    critical value itself).
    """
    spec = spec_from_grid(grid)
    model = get_model(spec.model)
    n = len(model.dofs)
    if len(spec.axes) == 1:
        parts = []
        for chunk in chunks:
            with _opened(chunk) as c:
                parts.append(c.load())
        raw = xr.concat(parts, dim="point").sortby("point")
        size = int(np.prod(spec.shape))
        if raw.sizes["point"] != size or not np.array_equal(raw["point"].values, np.arange(size)):
            raise ValueError(f"chunks cover {raw.sizes['point']} of {size} grid points (missing or duplicated chunks)")
        lam = (raw["eigenvalue_real"].values + 1j * raw["eigenvalue_imag"].values).reshape((*spec.shape, n))
        cond = raw["condition_number"].values.reshape((*spec.shape, n))
        shapes = (raw["mode_shape_real"].values + 1j * raw["mode_shape_imag"].values).reshape((*spec.shape, n, n))
        perm = track_modes(lam, np.swapaxes(shapes, -1, -2))  # shapes as columns (..., dof, mode) for tracking
        lam = np.take_along_axis(lam, perm, axis=-1)
        cond = np.take_along_axis(cond, perm, axis=-1)
        shapes = np.take_along_axis(shapes, perm[..., None], axis=-2)
        # order the tracked modes by frequency at the reference point
        ref = _reference_index(spec)
        order = np.argsort(lam[ref].imag, kind="stable")
        lam, cond, shapes = lam[..., order], cond[..., order], shapes[..., order, :]
        names, margin = _assembled_premises(spec, model, raw, lam)
        modes_ok = _assembled_mode_validity(spec, model, names, margin, lam)
        ref_shapes = shapes[ref]
    else:
        lam, cond, names, margin, modes_ok, ref_shapes = _merged_map(spec, model, chunks)
        ref = _reference_index(spec)
    dims = tuple(a.name for a in spec.axes)
    labels = [mode_label(float(lam[ref][j].imag / (2 * math.pi)), ref_shapes[j], model.dofs) for j in range(n)]
    tol = roundoff_tolerance(lam, cond)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = -lam.real / np.abs(lam)
    data: dict[str, Any] = {
        "growth_rate": lam.real,
        "frequency": lam.imag / (2 * math.pi),
        "eigenvalue_imag": lam.imag,
        "damping_ratio": zeta,
        "condition_number": cond,
    }
    if len(spec.axes) == 1:
        data.update(mode_shape_real=shapes.real, mode_shape_imag=shapes.imag)
    data.update(
        {
            "growth_rate_tolerance": tol,
            "max_growth_rate": lam.real.max(axis=-1),
            "mode_label": np.array(labels, dtype=object),
            "premise_margin": margin,
            "valid": np.all(margin > 0, axis=-1).astype(np.int8),
            "mode_valid": modes_ok,
        }
    )
    coords: dict[str, Any] = {a.name: a.values for a in spec.axes}
    coords["mode"] = np.arange(n)
    coords["dof"] = list(model.dofs)
    coords["premise"] = list(names)
    variables = [axis_variable(a) for a in spec.axes]
    attrs: dict[str, Any] = {}
    if len(spec.axes) == 1:
        crit, cfreq, count, crit_margin = _critical_values_1d(spec, lam, tol)
        data.update(critical_value=crit, critical_frequency=cfreq, crossing_count=count, critical_min_margin=crit_margin)
        variables.append(critical_value_variable(spec.axes[0]))
    else:
        imax = np.argmax(lam.real, axis=-1)[..., None]
        b0, b1 = _boundary_2d(spec, data["max_growth_rate"], np.take_along_axis(tol, imax, axis=-1)[..., 0])
        found = len(b0) > 0
        if not found:
            b0, b1 = np.array([np.nan]), np.array([np.nan])
        a0, a1 = spec.axes
        data[f"boundary_{a0.name}"] = b0
        data[f"boundary_{a1.name}"] = b1
        coords["boundary_point"] = np.arange(len(b0))
        variables += [boundary_variable(a0), boundary_variable(a1)]
        attrs["boundary_found"] = found
    attrs.update(
        model=spec.model,
        sweep=spec.name,
        sweep_spec=spec,
        reference_point={a.name: float(a.values[i]) for a, i in zip(spec.axes, ref, strict=True)},
        coordinates_convention=COORDINATES,
        mode_tracking="optimal assignment on extrapolated-eigenvalue distance and MAC (calstudy.numerics.tracking)",
        critical_values="brentq root-finding on the linearised model between grid points with a sign change",
    )
    return build_dataset("linear", data, coords, attrs, axes=dims, variables=variables)


def _merged_map(
    spec: SweepSpec, model: NipModel, chunks: Sequence[ChunkSource]
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
    """The chunks of a map merged one at a time into the grid, the rows relabelled (tracked along the first axis).

    Each chunk's rows are tracked along the second axis from their first point; here the first
    column is tracked along the first axis (:func:`track_modes` with the anchors' shapes, as
    :func:`calstudy.numerics.tracking.track_modes_2d` starts each row) and every row relabelled
    by it, then the modes are ordered by frequency at the reference point.

    Returns ``lam``, ``cond`` (grid, mode), the premise names, ``premise_margin`` (grid, premise),
    ``mode_valid`` (grid, mode) and the reference point's mode shapes ``(mode, dof)``.
    """
    n0, n1 = spec.shape
    size, n = n0 * n1, len(model.dofs)
    names = tuple(applicable_premises(model))
    lam = np.empty((size, n), complex)
    cond = np.empty((size, n))
    margin = np.full((size, len(names)), np.nan)
    modes_ok = np.zeros((size, n), np.int8)
    have_margin, have_modes = True, True
    covered = np.zeros(n0, np.int64)  # chunks holding each row
    anchor_shapes: dict[int, np.ndarray] = {}
    for chunk in chunks:
        with _opened(chunk) as c:
            where = _describe_chunk(c)
            if "anchor" not in c.variables:
                raise ValueError(
                    f"{where} has no anchor_shape_*: not a chunk of a two-axis sweep by this version; run linear_chunk again"
                )
            points = np.asarray(c["point"].values, int)
            if not points.size:
                continue
            lo, hi = int(points[0]), int(points[-1]) + 1
            if lo % n1 or hi % n1 or not np.array_equal(points, np.arange(lo, hi)):
                raise ValueError(f"{where} does not hold whole rows of the {n0} x {n1} grid (points {lo}..{hi - 1})")
            covered[lo // n1 : hi // n1] += 1
            lam[lo:hi] = np.asarray(c["eigenvalue_real"].values) + 1j * np.asarray(c["eigenvalue_imag"].values)
            cond[lo:hi] = c["condition_number"].values
            if "premise_margin" in c and tuple(str(v) for v in c["premise"].values) == names:
                margin[lo:hi] = c["premise_margin"].values
            else:
                have_margin = False
            if "mode_valid" in c:
                modes_ok[lo:hi] = c["mode_valid"].values
            else:
                have_modes = False
            shapes = np.asarray(c["anchor_shape_real"].values) + 1j * np.asarray(c["anchor_shape_imag"].values)
            anchor_shapes.update(zip((int(a) for a in c["anchor"].values), shapes, strict=True))
    if np.any(covered != 1):
        held = int(np.sum(covered)) * n1
        raise ValueError(f"chunks cover {held} of {size} grid points (missing or duplicated chunks)")
    lam, cond, margin, modes_ok = (v.reshape((n0, n1, -1)) for v in (lam, cond, margin, modes_ok))
    first_shapes = np.stack([anchor_shapes[i * n1] for i in range(n0)])  # (row, mode, dof)
    first = track_modes(lam[:, 0], np.swapaxes(first_shapes, -1, -2))
    ref = _reference_index(spec)
    order = np.argsort(lam[ref][first[ref[0]]].imag, kind="stable")
    relabel = first[:, order][:, None, :]  # (row, 1, mode): raw column of each final mode
    lam = np.take_along_axis(lam, relabel, axis=-1)
    cond = np.take_along_axis(cond, relabel, axis=-1)
    ref_shapes = anchor_shapes[ref[0] * n1 + ref[1]][relabel[ref[0], 0]]
    if not have_margin:
        names, margin = _assembled_premises(spec, model, xr.Dataset(), lam)
    if have_modes:
        modes_ok = np.take_along_axis(modes_ok, relabel, axis=-1)
    else:
        modes_ok = _assembled_mode_validity(spec, model, names, margin, lam)
    return lam, cond, names, margin, modes_ok, ref_shapes


def _describe_chunk(chunk: xr.Dataset) -> str:
    """``"chunk i/count of sweep <name> (<file>)"`` for messages about a chunk."""
    source = chunk.encoding.get("source")
    text = f"chunk {chunk.attrs.get('chunk', '?')} of sweep {chunk.attrs.get('sweep', '?')!r}"
    return text + (f" ({source})" if source else "")


def _grid_blocks(spec: SweepSpec, block: int = BLOCK) -> Iterator[tuple[slice, Parameters]]:
    """``(slice, parameters)`` over the flattened grid in blocks of ``block`` points."""
    mesh = [m.ravel() for m in np.meshgrid(*[a.values for a in spec.axes], indexing="ij")]
    for start in range(0, mesh[0].size, block):
        sl = slice(start, start + block)
        yield sl, spec.parameters_at([v[sl] for v in mesh])


def _assembled_mode_validity(
    spec: SweepSpec, model: NipModel, names: Sequence[str], margin: np.ndarray, lam: np.ndarray
) -> np.ndarray:
    """:func:`mode_validity` on the grid ``(*shape, mode)`` of the tracked modes."""
    flat_margin = margin.reshape((-1, margin.shape[-1]))
    flat_f = np.abs(lam.reshape((-1, lam.shape[-1])).imag) / (2 * math.pi)
    out = np.empty(flat_f.shape, np.int8)
    for sl, p in _grid_blocks(spec):
        out[sl] = mode_validity(model, p, names, flat_margin[sl], flat_f[sl])
    return out.reshape(lam.shape)


def _assembled_premises(spec: SweepSpec, model: NipModel, raw: xr.Dataset, lam: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
    """Premise margins on the grid ``(*shape, premise)``: from the chunks, or evaluated here
    for chunks written without them (no tracking needed: the least stable mode is judged)."""
    names = applicable_premises(model)
    if "premise_margin" in raw and [str(v) for v in raw["premise"].values] == list(names):
        return tuple(names), raw["premise_margin"].values.reshape((*spec.shape, len(names)))
    flat_f = least_stable_frequency_hz(lam.reshape((-1, lam.shape[-1])))[:, None]
    margin = np.empty((flat_f.shape[0], len(names)))
    for sl, p in _grid_blocks(spec):
        _, m = premise_margins(model, p, frequencies_hz=flat_f[sl])
        margin[sl] = np.broadcast_to(m, (flat_f[sl].shape[0], len(names)))
    return tuple(names), margin.reshape((*spec.shape, len(names)))


def nominal_dataset(model_name: str, overrides: Mapping[str, float] | None = None) -> xr.Dataset:
    """Eigenvalues of one parameter point, ascending frequency (dims ``mode``, ``dof``), and the
    model's premises at its steady state (``premise_margin``, ``valid``: the quasi-stationary
    premise judged for the least stable mode; ``mode_valid``: each mode judged on its own)."""
    model = get_model(model_name)
    p = model.parameters(dict(overrides or {}))
    system = linearize(model, p)
    eig = eigenanalysis(system)
    n = len(model.dofs)
    lam = eig.eigenvalues[:n]
    shapes = eig.mode_shapes[:, :n].T  # (mode, dof)
    # how one-sided the nip coupling is (Sec. 2: "the contact forces depend exclusively on y")
    x = [i for i, d in enumerate(model.dofs) if d.startswith("x")]
    y = [i for i, d in enumerate(model.dofs) if d.startswith("y")]
    stiffness = np.asarray(system.stiffness)
    labels = [mode_label(float(lam[j].imag / (2 * math.pi)), shapes[j], model.dofs) for j in range(n)]
    freqs = np.abs(lam.imag) / (2 * math.pi)
    names, margin = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(lam)[None])
    return build_dataset(
        "nominal",
        {
            "growth_rate": lam.real,
            "frequency": lam.imag / (2 * math.pi),
            "damping_ratio": eig.damping_ratio[:n],
            "condition_number": eig.condition[:n],
            "mode_shape_real": shapes.real,
            "mode_shape_imag": shapes.imag,
            "mode_label": np.array(labels, dtype=object),
            "premise_margin": margin,
            "valid": np.int8(np.all(margin > 0)),
            "mode_valid": mode_validity(model, p, names, margin, freqs),
            "nip_coupling_y_from_x": float(np.abs(stiffness[np.ix_(y, x)]).max()),
            "nip_coupling_x_from_y": float(np.abs(stiffness[np.ix_(x, y)]).max()),
        },
        {"mode": np.arange(n), "dof": list(model.dofs), "premise": list(names)},
        {
            "model": model.name,
            "title": model.title,
            "parameters": p.as_floats(),
            "regime": model.regime(p),
            "coordinates_convention": COORDINATES,
        },
    )
